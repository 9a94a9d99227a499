"""The continuous mode and the hooked sampled mode."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from srwnn.numeric.simulate.continuous import continuous_step_function, rollout
from srwnn.numeric.simulate.run import simulate
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import controller_rates_function
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import paper_scenario

PAPER = paper_design()


def test_sampled_mode_without_hooks_is_simulate() -> None:
    sc = replace(paper_scenario(True), horizon=5.0)
    tr = rollout(PAPER, sc, mode="sampled", seed=2)
    own = simulate(PAPER, sc, seed=2)
    np.testing.assert_allclose(tr.log("E1"), own.E1, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(tr.part("A")[:, :-1].T, own.A_hat, rtol=1e-13, atol=1e-15)


def test_continuous_rates_match_the_core_rates_function() -> None:
    """One tiny RK4 step moves the state along controller_rates_function and the plant."""
    design = paper_design(delta_max=math.inf)
    sc = paper_scenario(False)
    h = 1e-6
    step = continuous_step_function(design, sc, h=h)
    sl = state_layout(design)
    rng = np.random.default_rng(1)
    A = rng.uniform(-1, 1, 9)
    A[4:6] = [0.5, 0.7]
    z = sl.pack([1.9, 0.2], A, mem=[0.1, -0.2], theta_u=[0.1, 0.2, 0.3])
    t = 0.4
    z1 = np.asarray(step(z, t)[0]).ravel()
    ref = [math.sin(0.7 * t) + 2 * math.cos(0.3 * t),
           0.7 * math.cos(0.7 * t) - 0.6 * math.sin(0.3 * t),
           -0.49 * math.sin(0.7 * t) - 0.18 * math.cos(0.3 * t)]
    s = sl.slices
    delta, A_dot, th_dot, _ = (np.asarray(v).ravel() for v in controller_rates_function(design)(
        z[s["x"]], ref, z[s["A"]], z[s["mem"]], z[s["theta_u"]]))
    r = z[1]
    r_dot = -2.0 * 1.54 / 8.33 * r - 94.0 / 8.33 * r * abs(r) + 6.15 * 1.54**2 / 8.33 * delta
    np.testing.assert_allclose((z1[s["x"]] - z[s["x"]]) / h, [r, r_dot[0]], rtol=1e-4)
    np.testing.assert_allclose((z1[s["A"]] - z[s["A"]]) / h, A_dot, rtol=1e-4, atol=1e-9)
    np.testing.assert_allclose((z1[s["theta_u"]] - z[s["theta_u"]]) / h, th_dot, rtol=1e-4)


def test_continuous_mode_converges_as_the_step_halves() -> None:
    sc = replace(paper_scenario(True), horizon=2.0)
    design = paper_design(delta_max=math.inf)
    ends = [rollout(design, sc, seed=0, h=h, substeps=k).Z[:, -1]
            for h, k in ((4e-3, 1), (2e-3, 2), (1e-3, 4))]
    d1, d2 = np.linalg.norm(ends[0] - ends[1]), np.linalg.norm(ends[1] - ends[2])
    assert d2 < d1 / 1.8  # at least first order (the memory is a unit delay per step)


def test_continuous_close_to_a_fast_sampled_controller() -> None:
    sc = replace(paper_scenario(True), horizon=3.0, substeps=1)
    cont = rollout(PAPER, sc, seed=1, h=1e-3)
    fast = simulate(PAPER.replace(T=1e-3), sc, seed=1)
    assert np.max(np.abs(cont.log("E1") - fast.E1)) < 1e-3


def test_rollout_bad_mode_and_divergence() -> None:
    with pytest.raises(ValueError, match="mode"):
        rollout(PAPER, mode="euler")
    with pytest.raises(ValueError, match="h"):
        rollout(PAPER, h=-1.0)
    with pytest.raises(ValueError, match="design must be a Design"):
        rollout(ControllerParams())
    design = paper_design(k1=50.0, k2=50.0, delta_max=math.inf)
    with pytest.raises(DivergenceError):
        rollout(design, paper_scenario(True), mode="sampled")


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [({"seed": -1}, "seed"), ({"A0": [math.nan] * 9}, "A0"), ({"A0": [0.1] * 8}, "A0"),
     ({"theta_u0": [0.0, math.inf, 0.0]}, "theta_u0"), ({"theta_u0": [0.0]}, "theta_u")],
)
def test_rollout_refuses_a_bad_seed_or_A0(kwargs: dict, field: str) -> None:
    sc = replace(paper_scenario(False), horizon=0.2)
    with pytest.raises(ValueError, match=field):
        rollout(PAPER, sc, mode="sampled", **kwargs)
