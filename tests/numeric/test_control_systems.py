"""python-control wrappers reproduce srwnn's own simulation: the paper's design and a user's."""

from __future__ import annotations

from dataclasses import replace

import control
import numpy as np
import pytest
from designs import actuator_design, rbf_approximator

from srwnn.numeric.simulate.control_systems import (
    SAMPLED_LOOP_OUTPUTS,
    controller_nlsys,
    sampled_loop_initial_state,
    sampled_loop_nlsys,
    sampled_loop_response,
    state_size,
)
from srwnn.numeric.simulate.run import simulate
from srwnn.numeric.state import state_layout
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.networks.approximator import srwnn_approximator
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import paper_scenario

PAPER = paper_design()
DESIGNS = {
    "paper": lambda: PAPER,
    "paper-recurrent": lambda: paper_design(gradient="recurrent"),
    "actuator-srwnn": lambda: actuator_design(srwnn_approximator()),
    "actuator-recurrent": lambda: actuator_design(srwnn_approximator(1, "recurrent")),
    "actuator-rbf": lambda: actuator_design(rbf_approximator()),
}


def _assert_reproduces(resp: control.TimeResponseData, own) -> None:
    y = dict(zip(SAMPLED_LOOP_OUTPUTS, resp.outputs, strict=True))
    for name in ("psi", "r", "delta", "E1", "E2", "Omega_hat", "delta_u_hat"):
        np.testing.assert_allclose(y[name], getattr(own, name), rtol=1e-12, atol=1e-14,
                                   err_msg=name)
    np.testing.assert_array_equal(y["saturated"] > 0.5, own.saturated)


@pytest.mark.parametrize("key", list(DESIGNS))
def test_sampled_loop_response_reproduces_simulate(key: str) -> None:
    design = DESIGNS[key]()
    T = design.params.T
    sc = replace(paper_scenario(True), horizon=8.0)
    sys = sampled_loop_nlsys(design, sc)
    assert sys.isdtime() and sys.dt == T
    assert sys.nstates == state_size(design) == state_layout(design).size
    t = np.arange(sc.n_samples(T)) * T
    resp = control.input_output_response(sys, t, 0, sampled_loop_initial_state(design, sc, 4))
    own = simulate(design, sc, seed=4)
    _assert_reproduces(resp, own)
    # the weight and bound states follow simulate's adaptation
    sl = state_layout(design).slices
    np.testing.assert_allclose(resp.states[sl["A"]].T, own.A_hat, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(resp.states[sl["theta_u"]].T, own.theta_u_hat, rtol=1e-12,
                               atol=1e-14)


def test_sampled_loop_response_helper_default_scenario() -> None:
    resp = sampled_loop_response(PAPER, seed=0)
    own = simulate(PAPER, seed=0)
    assert resp.outputs.shape[1] == own.t.size
    assert np.mean(resp.outputs[SAMPLED_LOOP_OUTPUTS.index("E1")] ** 2) == pytest.approx(
        own.mse, rel=1e-12)


def test_given_A0_for_a_network_without_a_draw() -> None:
    design = actuator_design(replace(rbf_approximator(), init=None))
    sc = replace(paper_scenario(True), horizon=3.0)
    A0 = np.linspace(-0.1, 0.1, 5)
    with pytest.raises(ValueError, match="A0 must be given"):
        sampled_loop_initial_state(design, sc)
    _assert_reproduces(sampled_loop_response(design, sc, A0=A0), simulate(design, sc, A0=A0))


@pytest.mark.parametrize("key", ["paper", "actuator-rbf"])
def test_controller_nlsys_driven_by_measurements_reproduces_rudder(key: str) -> None:
    design = DESIGNS[key]()
    sc = replace(paper_scenario(False), horizon=8.0)
    own = simulate(design, sc, seed=2)
    t = own.t
    u = np.vstack([
        own.psi, own.r, own.psi_d,
        0.7 * np.cos(0.7 * t) - 0.6 * np.sin(0.3 * t),
        -0.49 * np.sin(0.7 * t) - 0.18 * np.cos(0.3 * t),
    ])
    ctrl = controller_nlsys(design)
    lay = state_layout(design)
    assert ctrl.ninputs == 5 and ctrl.noutputs == 1 and ctrl.nstates == lay.size - lay.n_x
    x0 = np.concatenate([own.A0, np.zeros(lay.n_mem), np.zeros(3)])
    resp = control.input_output_response(ctrl, t, u, x0)
    np.testing.assert_allclose(np.ravel(resp.outputs), own.delta, rtol=1e-9, atol=1e-12)
    # the controller's weight states follow the simulated adaptation
    np.testing.assert_allclose(resp.states[:lay.n_A].T, own.A_hat, rtol=1e-9, atol=1e-12)


def test_controller_nlsys_refuses_a_nan_measurement() -> None:
    ctrl = controller_nlsys(PAPER)
    t = np.arange(5) * 0.1
    u = np.tile(np.array([[1.9], [0.2], [2.0], [0.6], [-0.4]]), (1, 5))
    u[0, 3] = np.nan  # psi at the fourth sample
    x0 = np.concatenate([np.full(9, 0.5), np.zeros(2), np.zeros(3)])
    with pytest.raises(ValueError, match="x must be finite, got nan"):
        control.input_output_response(ctrl, t, u, x0)


def test_sampled_loop_refuses_a_non_finite_initial_state() -> None:
    sys = sampled_loop_nlsys(PAPER, replace(paper_scenario(), horizon=1.0))
    x0 = sampled_loop_initial_state(PAPER)
    x0[3] = np.nan
    with pytest.raises(ValueError, match=r"state A_hat\[a_2\] must be finite, got nan"):
        control.input_output_response(sys, np.arange(10) * 0.1, 0, x0)


def test_sampled_loop_raises_divergence_on_a_non_finite_next_state() -> None:
    import casadi as ca

    from srwnn.symbolic.design import Design
    from srwnn.symbolic.networks.approximator import Approximator

    xin, mem, A = ca.SX.sym("x", 2), ca.SX.sym("mem", 0), ca.SX.sym("A", 1)
    y = A[0] * ca.sqrt(xin[0] - 3.0)  # NaN for psi < 3: a broken user network
    net = Approximator(ca.Function("bad", [xin, mem, A], [y, mem, ca.jacobian(y, A).T]))
    sc = replace(paper_scenario(), horizon=1.0)
    # with adaptation off the next state stays finite: the sample's own signals are checked
    for design in (Design(approximator=net), Design(approximator=net).replace(
            lambda1=0.0, lambda2=0.0)):
        x0 = sampled_loop_initial_state(design, sc, A0=[0.5])
        with pytest.raises(DivergenceError, match="delta_unsat = nan at t = 0 s"):
            control.input_output_response(sampled_loop_nlsys(design, sc), np.arange(10) * 0.1,
                                          0, x0)


def test_bad_arguments_are_value_errors() -> None:
    for bad in ("paper", None, ControllerParams()):  # only a Design is a design here
        with pytest.raises(ValueError, match="design must be a Design"):
            sampled_loop_nlsys(bad)
        with pytest.raises(ValueError, match="design must be a Design"):
            controller_nlsys(bad)
    with pytest.raises(ValueError, match="scenario must be a Scenario"):
        sampled_loop_nlsys(PAPER, "paper")
    with pytest.raises(ValueError, match="design must be a Design"):
        controller_nlsys(3)
