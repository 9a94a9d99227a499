import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.plants.remus_yaw import (
    YawModel,
    paper_disturbance,
    remus_split,
    remus_yaw_model,
    remus_yaw_plant,
    split_plant,
)
from srwnn.symbolic.scenarios.catalog import Scenario, get_scenario, paper_scenario
from srwnn.symbolic.scenarios.reference import reference_function

from oracles import REMUS_F_LIN, paper_reference, remus_F


def test_remus_yaw_model_matches_reference_file():
    m = remus_yaw_model()
    # rounded values printed in ../shared/reference/remus-prestero.md
    assert m.f_linear == pytest.approx(-0.370, abs=5e-4)
    assert m.f_quadratic == pytest.approx(-11.28, abs=5e-3)
    assert m.b == pytest.approx(1.751, abs=5e-4)
    assert m.b > 0  # Assumption 3 with delta = -dr


def test_split_defines_omega_consistently():
    """Eq. (5): F + B delta = F_bar + B_bar delta + Omega, with Omega as each split says
    (hand oracle: the REMUS drag typed from the reference sheet)."""
    x, delta, t = ca.SX.sym("x", 2), ca.SX.sym("delta"), ca.SX.sym("t")
    omega = {"linear": lambda r: remus_F(r) - REMUS_F_LIN * r, "exact": lambda r: 0.0,
             "zero": remus_F}
    for name, oracle in omega.items():
        plant = remus_yaw_plant(name)
        assert plant.kind == "remus-yaw" and plant.options["split"] == name
        left = ca.Function("d", [x, delta, t], [plant.rhs(x, delta, t)[1] - plant.nominal_F(x)
                                                - plant.nominal_B(x) * delta])
        for val in np.linspace(-2, 2, 7):
            assert float(left([0.3, val], 0.2, 0.0)) == pytest.approx(oracle(val), abs=1e-12)
        pair = remus_split(plant)  # the actual and nominal YawModels the plant was built from
        assert pair == split_plant(name) and pair.actual.b == pair.nominal.b
    with pytest.raises(ValueError, match="remus-yaw"):
        remus_split(remus_yaw_plant().replace(kind="user"))


def test_bad_plant_input_is_refused():
    with pytest.raises(ValueError, match="plant_split"):
        split_plant("quadratic")
    with pytest.raises(ValueError, match="b must be positive"):
        YawModel(-0.3, -11.0, -1.7)
    with pytest.raises(ValueError, match="u0"):
        remus_yaw_model(0.0)


def test_disturbance_and_reference_derivatives():
    t, r = ca.SX.sym("t"), ca.SX.sym("r")
    d = ca.Function("d", [t, r], [paper_disturbance(t, r)])
    assert float(d(0.3, 2.0)) == pytest.approx(2.0 * np.sin(1.5))
    ref = reference_function()
    for tv in np.linspace(0, 60, 13):
        np.testing.assert_allclose(np.asarray(ref(tv)).ravel(), paper_reference(tv), atol=1e-13)


def test_scenarios_validate_and_look_up():
    assert paper_scenario(False).disturbance is False
    assert get_scenario("paper").n_samples(0.1) == 600
    with pytest.raises(ValueError, match="scenario"):
        get_scenario("harbour")
    with pytest.raises(ValueError, match="horizon"):
        Scenario(horizon=-1.0)
    with pytest.raises(ValueError, match="psi0"):
        Scenario(psi0=float("nan"))
    with pytest.raises(ValueError, match="substeps"):
        Scenario(substeps=0)
