"""The checked controller step: a non-finite or wrong-length input never becomes a command."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from designs import actuator_design, rbf_approximator

from srwnn.numeric.simulate.evaluate import NonFiniteSignalError, controller_step, signals_function
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.errors import SrwnnError
from srwnn.symbolic.networks.approximator import Approximator
from srwnn.symbolic.params import ControllerParams

NAMES = ("x", "ref", "A", "mem", "theta_u")
PAPER = paper_design()
RECURRENT = paper_design(gradient="recurrent")


def _inputs(design: Design = PAPER) -> dict[str, np.ndarray]:
    net = design.approximator
    rng = np.random.default_rng(3)
    A = net.init(rng) if net.init is not None else rng.uniform(-1, 1, net.n_A)
    return {"x": np.array([1.9, 0.2]), "ref": np.array([2.0, 0.6, -0.4]), "A": A,
            "mem": np.full(net.n_mem, 0.1), "theta_u": np.array([0.05, 0.01, 0.02])}


@pytest.mark.parametrize("design", [PAPER, paper_design(n_wavelets=2),
                                    actuator_design(rbf_approximator())],
                         ids=["paper", "nw2", "rbf"])
def test_checked_step_equals_the_casadi_step_function(design) -> None:
    ins = _inputs(design)
    got = controller_step(design, **ins)
    want = [np.asarray(v, dtype=float).ravel() for v in
            controller_step_function(design)(*ins.values())]
    assert got.delta == float(want[0][0])
    for a, b in zip(got[1:4], want[1:], strict=True):
        np.testing.assert_array_equal(a, b)
    assert got.dmem_dA_next is None
    assert signals_function(design) is signals_function(design)  # cached per design


def test_checked_step_recurrent_carries_the_sensitivity() -> None:
    p = RECURRENT
    ins = _inputs()
    S = np.random.default_rng(0).uniform(-0.1, 0.1, (2, 9))
    got = controller_step(p, **ins, dmem_dA=S)
    want = controller_step_function(p)(*ins.values(), S)
    assert got.delta == float(want[0])
    np.testing.assert_array_equal(got.dmem_dA_next, np.asarray(want[4]))
    # the column-major vec is the same input
    again = controller_step(p, **ins, dmem_dA=S.ravel(order="F"))
    np.testing.assert_array_equal(again.dmem_dA_next, got.dmem_dA_next)
    with pytest.raises(ValueError, match="dmem_dA must be given"):
        controller_step(p, **ins)
    with pytest.raises(ValueError, match="dmem_dA"):
        controller_step(p, **ins, dmem_dA=S.T)  # 9 x 2 is not 2 x 9
    with pytest.raises(ValueError, match="only an input in the recurrent"):
        controller_step(PAPER, **ins, dmem_dA=S)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_non_finite_input_is_refused_not_turned_into_a_command(name: str, bad) -> None:
    ins = _inputs()
    # the fault this guards: the bare CasADi Function answers with a rudder limit
    ins[name] = ins[name].copy()
    ins[name][0] = bad
    if np.isnan(bad):
        assert float(controller_step_function(PAPER)(*ins.values())[0]) == -0.5
    with pytest.raises(ValueError, match=rf"^{name} must be finite, got {bad!r}"):
        controller_step(PAPER, **ins)


def test_non_finite_sensitivity_is_refused() -> None:
    S = np.zeros((2, 9))
    S[1, 4] = np.nan
    with pytest.raises(ValueError, match="dmem_dA must be finite, got nan"):
        controller_step(RECURRENT, **_inputs(), dmem_dA=S)


@pytest.mark.parametrize("name", NAMES)
def test_a_wrong_length_input_is_refused_not_broadcast(name: str) -> None:
    ins = _inputs()
    good = ins[name]
    for wrong in (good[:1], np.concatenate([good, good]), float(good[0]),
                  np.tile(good, (2, 1))):
        ins[name] = wrong
        with pytest.raises(ValueError, match=rf"^{name} must have {good.size} entries"):
            controller_step(PAPER, **ins)
    ins[name] = good[:, None]  # a column with the right entries is fine
    controller_step(PAPER, **ins)
    for wrong in (["a"] * good.size, [True] * good.size, [1j] * good.size, None):
        ins[name] = wrong
        with pytest.raises(ValueError, match=rf"^{name} must (be an array of numbers|have)"):
            controller_step(PAPER, **ins)


def test_length_one_x_was_broadcast_by_the_bare_function() -> None:
    """The fault behind the length check: CasADi broadcasts a scalar x silently."""
    ins = _inputs()
    ins["x"] = np.array([1.9])
    out = controller_step_function(PAPER)(*ins.values())
    assert np.isfinite(float(out[0]))
    with pytest.raises(ValueError, match="x must have 2 entries"):
        controller_step(PAPER, **ins)


def test_an_overflow_inside_the_law_raises_a_srwnn_error() -> None:
    ins = _inputs()
    ins["x"] = np.array([1e200, 0.0])  # finite, but E1 E2 overflows the weight update
    delta = float(controller_step_function(PAPER)(*ins.values())[0])
    assert np.isfinite(delta)  # the bare Function would issue a saturated command
    with pytest.raises(NonFiniteSignalError, match="non-finite A_next") as err:
        controller_step(PAPER, **ins)
    assert isinstance(err.value, SrwnnError) and err.value.signal == "A_next"


def test_a_nan_producing_design_raises_a_srwnn_error() -> None:
    """A network that returns NaN for finite inputs (sqrt of a negative): caught, named."""
    xin, mem, A = ca.SX.sym("x", 2), ca.SX.sym("mem", 0), ca.SX.sym("A", 1)
    y = A[0] * ca.sqrt(xin[0] - 3.0)
    net = Approximator(ca.Function("bad", [xin, mem, A], [y, mem, ca.jacobian(y, A).T]))
    design = Design(approximator=net)
    ins = {**_inputs(), "A": np.array([0.5]), "mem": np.zeros(0)}
    with pytest.raises(NonFiniteSignalError, match="delta_unsat"):
        controller_step(design, **ins)


def test_a_wrong_design_type_is_a_value_error() -> None:
    # not even a ControllerParams: below the public edge only a Design is a design
    for bad in ("x", None, ControllerParams()):
        with pytest.raises(ValueError, match="design must be a Design"):
            controller_step(bad, **_inputs())
