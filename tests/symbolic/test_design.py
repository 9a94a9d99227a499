"""The Design object: validation naming the field, paper_design, replace, as_design."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design, as_design, paper_design
from srwnn.symbolic.networks.approximator import Approximator, srwnn_approximator
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.disturbance import PAPER_DISTURBANCE
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.remus_yaw import remus_yaw_plant


def _yaw_functions(n: int = 2):
    x, d, t = ca.SX.sym("x", n), ca.SX.sym("delta"), ca.SX.sym("t")
    y = ca.SX.sym("y", 2)
    rhs = ca.Function("rhs", [x, d, t], [ca.vertcat(x[1], -x[1] + d, *([0] * (n - 2)))])
    heading = ca.Function("h", [x], [x[:2]])
    F = ca.Function("F", [y], [-y[1]])
    B = ca.Function("B", [y], [ca.SX(1.0)])
    return rhs, heading, F, B


def test_plant_model_accepts_any_state_size() -> None:
    rhs, heading, F, B = _yaw_functions(3)
    plant = PlantModel(rhs, heading, F, B, x0=(0.0, 0.0, 1.0))
    assert plant.n_states == 3
    assert plant.disturbance_gain().tolist() == [0.0, 1.0, 0.0]


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"x0": (0.0,)}, "x0"),
        ({"x0": (0.0, float("nan"))}, "x0"),
        ({"rhs": "not a function"}, "rhs"),
        ({"heading": "scalar"}, "heading"),
        ({"nominal_B": "three"}, "nominal_B"),
        ({"heading_index": (0, 5)}, "heading_index"),
        ({"name": ""}, "name"),
        ({"disturbance_input": (1.0,)}, "disturbance_input"),
    ],
)
def test_plant_model_refuses_bad_fields_naming_them(change, field) -> None:
    rhs, heading, F, B = _yaw_functions()
    kw = {"rhs": rhs, "heading": heading, "nominal_F": F, "nominal_B": B, "x0": (0.0, 0.0)}
    kw.update(change)
    z = ca.SX.sym("z", 2)
    if kw["heading"] == "scalar":
        kw["heading"] = ca.Function("h", [z], [z[0]])
    if kw["nominal_B"] == "three":
        w = ca.SX.sym("w", 3)
        kw["nominal_B"] = ca.Function("B", [w], [w[0]])
    with pytest.raises(ValueError, match=field):
        PlantModel(**kw)


def test_disturbance_needs_a_place_to_act() -> None:
    x, d, t = ca.SX.sym("x", 3), ca.SX.sym("delta"), ca.SX.sym("t")
    y = ca.SX.sym("y", 2)
    rhs = ca.Function("rhs", [x, d, t], [ca.vertcat(x[1], x[2], -x[2] + d)])
    # the yaw rate is a combination of states: no default disturbance column
    heading = ca.Function("h", [x], [ca.vertcat(x[0], x[1] + x[2])])
    F = ca.Function("F", [y], [-y[1]])
    B = ca.Function("B", [y], [ca.SX(1.0)])
    plant = PlantModel(rhs, heading, F, B, x0=(0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="disturbance_input"):
        Design(plant=plant)
    Design(plant=plant, disturbance=None)  # without a disturbance it is fine


def test_paper_design_is_its_parts() -> None:
    rng = np.random.default_rng(0)
    args = [rng.normal(size=2), rng.normal(size=3), rng.uniform(0.2, 1, 9), rng.normal(size=2),
            rng.uniform(0, 1, 3)]
    for split in ("linear", "exact", "zero"):
        parts = Design(params=ControllerParams(), plant=remus_yaw_plant(split),
                       approximator=srwnn_approximator(1, "truncated"), name="parts")
        a = controller_step_function(parts)(*args)
        b = controller_step_function(paper_design(split))(*args)
        for u, v in zip(a, b, strict=True):
            assert np.array_equal(np.asarray(u), np.asarray(v))
        assert parts.fingerprint() == paper_design(split).fingerprint()  # the name is a label


def test_replace_takes_params_fields_and_validates() -> None:
    d = paper_design()
    e = d.replace(k1=2.0, disturbance=None)
    assert e.params.k1 == 2.0 and e.disturbance is None and d.params.k1 == 0.5
    with pytest.raises(ValueError, match="k1"):
        d.replace(k1=-1.0)
    with pytest.raises(ValueError, match="plant"):
        d.replace(plant="remus")


def test_as_design_reads_params_and_refuses_other_types() -> None:
    assert as_design(None).params == ControllerParams()
    assert as_design(ControllerParams(k2=1.0)).params.k2 == 1.0
    assert as_design(ControllerParams()).plant is remus_yaw_plant("linear")
    with pytest.raises(ValueError, match="design"):
        as_design("paper")


def test_each_part_owns_its_options() -> None:
    d = paper_design("exact", n_wavelets=3, gradient="recurrent", modification="sigma",
                     sigma1=0.2)
    assert d.approximator is srwnn_approximator(3, "recurrent")
    assert d.approximator.n_A == 3 * 6 + 3 + 2 and d.approximator.options["n_wavelets"] == 3
    assert d.plant.options["split"] == "exact" and d.plant.kind == "remus-yaw"
    assert d.modification.name == "sigma" and d.modification.sigma1 == 0.2
    assert d.disturbance is PAPER_DISTURBANCE
    assert d.replace(k1=2.0).modification is d.modification  # a gain leaves the rest
    with pytest.raises(ValueError, match="sigma1"):
        paper_design(sigma1=0.2)  # the paper's laws have no leakage


def test_approximator_is_never_none_and_a_bare_function_is_wrapped() -> None:
    with pytest.raises(ValueError, match="approximator"):
        Design(approximator=None)
    f = srwnn_approximator(2).function
    d = Design(approximator=f)
    assert isinstance(d.approximator, Approximator) and d.approximator.n_A == f.numel_in(2)


def test_fingerprint_names_the_design() -> None:
    d = paper_design()
    assert d.fingerprint() == paper_design().fingerprint()  # stable
    assert len(d.fingerprint()) == 64 and d.identity() == {"fingerprint": d.fingerprint(),
                                                           "name": "paper"}
    others = [d.replace(k1=0.6), paper_design("exact"), paper_design(n_wavelets=2),
              paper_design(gradient="recurrent"), paper_design(modification="sigma"),
              d.replace(disturbance=None)]
    prints = {o.fingerprint() for o in others}
    assert len(prints) == len(others) and d.fingerprint() not in prints


def test_approximator_checks_signature_and_input_map() -> None:
    x, m, A = ca.SX.sym("x", 2), ca.SX.sym("m", 0), ca.SX.sym("A", 2)
    y = ca.dot(A, x)
    f = ca.Function("lin", [x, m, A], [y, m, ca.jacobian(y, A).T])
    Approximator(f)
    with pytest.raises(ValueError, match="inputs"):
        Approximator(f, inputs=lambda h, ref: ca.vertcat(h, ref))
    g = ca.Function("bad", [x, m, A], [y, m, x[0]])
    with pytest.raises(ValueError, match="dy_dA"):
        Approximator(g)
