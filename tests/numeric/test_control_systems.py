"""python-control wrappers reproduce srwnn's own simulation."""

from __future__ import annotations

from dataclasses import replace

import control
import numpy as np
import pytest

from srwnn.numeric.control_systems import (
    CLOSED_LOOP_OUTPUTS,
    closed_loop_initial_state,
    closed_loop_nlsys,
    closed_loop_response,
    controller_nlsys,
)
from srwnn.numeric.simulate import simulate
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios import paper_scenario


@pytest.mark.parametrize("gradient", ["truncated", "recurrent"])
def test_closed_loop_response_reproduces_simulate(gradient: str) -> None:
    params = ControllerParams(gradient=gradient)
    sc = replace(paper_scenario(True), horizon=8.0)
    sys = closed_loop_nlsys(params, sc)
    assert sys.isdtime() and sys.dt == params.T
    t = np.arange(sc.n_samples(params.T)) * params.T
    resp = control.input_output_response(sys, t, 0, closed_loop_initial_state(params, sc, 4))
    own = simulate(params, sc, seed=4)
    y = dict(zip(CLOSED_LOOP_OUTPUTS, resp.outputs, strict=True))
    np.testing.assert_allclose(y["psi"], own.psi, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(y["E1"], own.E1, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(y["delta"], own.delta, rtol=1e-12, atol=1e-14)
    np.testing.assert_array_equal(y["saturated"] > 0.5, own.saturated)


def test_closed_loop_response_helper_default_scenario() -> None:
    resp = closed_loop_response(seed=0)
    own = simulate(seed=0)
    assert resp.outputs.shape[1] == own.t.size
    assert np.mean(resp.outputs[CLOSED_LOOP_OUTPUTS.index("E1")] ** 2) == pytest.approx(
        own.mse, rel=1e-12)


def test_controller_nlsys_driven_by_measurements_reproduces_rudder() -> None:
    params = ControllerParams()
    sc = replace(paper_scenario(False), horizon=8.0)
    own = simulate(params, sc, seed=2)
    t = own.t
    u = np.vstack([
        own.psi, own.r, own.psi_d,
        0.7 * np.cos(0.7 * t) - 0.6 * np.sin(0.3 * t),
        -0.49 * np.sin(0.7 * t) - 0.18 * np.cos(0.3 * t),
    ])
    ctrl = controller_nlsys(params)
    assert ctrl.ninputs == 5 and ctrl.noutputs == 1
    x0 = np.concatenate([own.A0, np.zeros(2), np.zeros(3)])
    resp = control.input_output_response(ctrl, t, u, x0)
    np.testing.assert_allclose(np.ravel(resp.outputs), own.delta, rtol=1e-9, atol=1e-12)
    # the controller's weight states follow the simulated adaptation
    np.testing.assert_allclose(resp.states[:9].T, own.A_hat, rtol=1e-9, atol=1e-12)
