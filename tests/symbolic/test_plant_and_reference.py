import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.plants.remus_yaw import (
    YawModel,
    paper_disturbance,
    remus_yaw_model,
    split_plant,
)
from srwnn.symbolic.scenarios.catalog import Scenario, get_scenario, paper_scenario
from srwnn.symbolic.scenarios.reference import reference_function

from oracles import paper_reference, remus_F


def test_remus_yaw_model_matches_reference_file():
    m = remus_yaw_model()
    # rounded values printed in ../shared/reference/remus-prestero.md
    assert m.f_linear == pytest.approx(-0.370, abs=5e-4)
    assert m.f_quadratic == pytest.approx(-11.28, abs=5e-3)
    assert m.b == pytest.approx(1.751, abs=5e-4)
    assert m.b > 0  # Assumption 3 with delta = -dr


def test_split_defines_omega_consistently():
    r = ca.SX.sym("r")
    x = ca.vertcat(ca.SX.sym("psi"), r)
    delta, d_r = ca.SX.sym("delta"), ca.SX.sym("d_r")
    for name in ("linear", "exact", "zero"):
        plant = split_plant(name)
        nominal = plant.nominal.F(r) + plant.nominal.b * delta
        # eq. (5): F + B delta + d_r = F_bar + B_bar delta + Omega
        diff = ca.Function("d", [x, delta, d_r],
                           [plant.rhs(x, delta, d_r)[1] - nominal
                            - plant.uncertainty(x, delta, d_r)])
        for val in np.linspace(-2, 2, 7):
            assert float(diff([0.3, val], 0.2, 0.1)) == pytest.approx(0.0, abs=1e-12)
    lin = split_plant("linear")
    f = ca.Function("om", [x, delta], [lin.uncertainty(x, delta)])
    assert float(f([0, 0.8], 0.3)) == pytest.approx(remus_F(0.8) - (-0.36975 * 0.8), rel=1e-4)
    assert float(ca.Function("om", [x, delta], [split_plant("exact").uncertainty(x, delta)])(
        [0, 0.8], 0.3)) == 0.0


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
