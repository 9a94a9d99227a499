import numpy as np
import pytest

from srwnn.numeric.initial import initial_weights
from srwnn.numeric.rollout import LOG_FIELDS, rollout_function, state_layout
from srwnn.symbolic.controller import controller_layout, controller_step_function
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios import Scenario

from oracles import paper_reference, remus_F


def python_loop(params, scenario, A0, n):
    """Sample-by-sample loop over the controller step, plant integrated by NumPy RK4."""
    step = controller_step_function(params)
    lay = controller_layout(params)
    x = np.array([scenario.psi0, scenario.r0])
    A, mem, th = A0.copy(), np.zeros(lay.n_pairs), np.zeros(3)
    h = params.T / scenario.substeps

    def f(t, xs, delta):
        d_r = xs[1] * np.sin(5 * t) if scenario.disturbance else 0.0
        return np.array([xs[1], remus_F(xs[1]) + 1.75094 * delta + d_r])

    psi, deltas = [], []
    for i in range(n):
        t = i * params.T
        delta, A, mem, th = (np.asarray(v).ravel() for v in step(x, paper_reference(t), A, mem,
                                                                   th))
        for k in range(scenario.substeps):
            tk = t + k * h
            k1 = f(tk, x, delta[0])
            k2 = f(tk + h / 2, x + h / 2 * k1, delta[0])
            k3 = f(tk + h / 2, x + h / 2 * k2, delta[0])
            k4 = f(tk + h, x + h * k3, delta[0])
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        psi.append(x[0])
        deltas.append(delta[0])
    return np.array(psi), np.array(deltas)


@pytest.mark.parametrize("disturbance", [False, True])
def test_rollout_equals_a_sample_by_sample_loop(disturbance):
    params = ControllerParams()
    sc = Scenario(disturbance=disturbance, horizon=10.0)
    n = sc.n_samples(params.T)
    A0 = initial_weights(controller_layout(params), 5)
    z0 = state_layout(params).pack([sc.psi0, sc.r0], A0)
    Z, LOG = (np.asarray(v) for v in rollout_function(params, sc, n)(z0, np.arange(n) * 0.1))
    psi, delta = python_loop(params, sc, A0, n)
    # the oracle's plant is typed with 5-digit coefficients
    np.testing.assert_allclose(Z[0], psi, atol=5e-4)
    np.testing.assert_allclose(LOG[LOG_FIELDS.index("delta")], delta, atol=5e-3)
    sat = LOG[LOG_FIELDS.index("saturated")]
    unsat = LOG[LOG_FIELDS.index("delta_unsat")]
    np.testing.assert_array_equal(sat.astype(bool), np.abs(unsat) > 0.5)


def test_state_layout_refuses_wrong_sizes():
    sl = state_layout(ControllerParams())
    with pytest.raises(ValueError, match="A must have 9"):
        sl.pack([0, 0], np.zeros(8))
    assert state_layout(ControllerParams(gradient="recurrent")).size == sl.size + 2 * 9
