"""Bad input as a new user tries it: clear ValueErrors, no broadcast, no NaN command.

Also adaptation switched off (lambda1 = 0, lambda2 = 0) holds the estimates exactly.
"""

from __future__ import annotations

from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from srwnn.numeric.simulate.continuous import rollout
from srwnn.numeric.simulate.run import initial_state, monte_carlo, simulate
from srwnn.numeric.state import start_state, state_layout
from srwnn.symbolic.controller import controller_rates_function, controller_step_function
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.networks.approximator import Approximator
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import Scenario, paper_scenario

SHORT = replace(paper_scenario(), horizon=3.0)
PAPER = paper_design()


def _nan_design() -> Design:
    """A user network whose output is NaN once psi leaves [3, inf): sqrt of a negative."""
    xin, mem, A = ca.SX.sym("x", 2), ca.SX.sym("mem", 0), ca.SX.sym("A", 1)
    y = A[0] * ca.sqrt(xin[0] - 3.0)
    net = Approximator(ca.Function("sqrt_net", [xin, mem, A], [y, mem, ca.jacobian(y, A).T]),
                       init=lambda rng: np.array([0.5]), name="sqrt")
    return Design(approximator=net, name="nan")


# ---- non-finite inputs and signals -----------------------------------------------------

@pytest.mark.parametrize("backend", ["casadi", "c"])
@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_A0_is_refused_before_any_work(backend: str, bad: float) -> None:
    A0 = np.full(9, 0.5)
    A0[4] = bad
    with pytest.raises(ValueError, match="A0 must be 9 finite numbers"):
        simulate(PAPER, SHORT, A0=A0, backend=backend)


@pytest.mark.parametrize("backend", ["casadi", "c"])
def test_a_nan_producing_design_raises_divergence_not_a_command(backend: str) -> None:
    design = _nan_design()
    # the VM logs delta = NaN at t = 0; the C step refuses its non-finite output there
    # (status 2, rudder amidships) and the rollout stops, so the first NaN the binding
    # finds is the state after that sample, at t = T
    with pytest.raises(DivergenceError, match="delta" if backend == "casadi" else
                       "NONFINITE_OUTPUT") as err:
        simulate(design, SHORT, backend=backend)
    assert err.value.time <= 0.1 and np.isnan(err.value.value)
    with pytest.raises(DivergenceError, match="seed 0"):
        monte_carlo(design, SHORT, seeds=2, backend=backend)
    mc = monte_carlo(design, SHORT, seeds=2, skip_diverged=True, backend=backend)
    assert mc.seeds.size == 0 and [d[0] for d in mc.diverged] == [0, 1]


def test_non_finite_theta_u0_is_refused() -> None:
    with pytest.raises(ValueError, match="theta_u must be finite"):
        start_state(PAPER, SHORT, np.full(9, 0.5), theta_u=[0.0, np.nan, 0.0])


# ---- wrong lengths are refused, never broadcast ---------------------------------------

@pytest.mark.parametrize("A0", [[0.3], np.zeros(8), np.zeros(10), np.zeros((2, 9)), "abc"])
def test_wrong_length_A0_is_refused(A0) -> None:
    with pytest.raises(ValueError, match="A0 must be 9 finite numbers"):
        simulate(PAPER, SHORT, A0=A0)


@pytest.mark.parametrize(("part", "value"), [("x", [1.0]), ("x", [1.0, 2.0, 3.0]),
                                             ("A", np.zeros(1)), ("mem", [0.0]),
                                             ("theta_u", [0.0])])
def test_state_layout_pack_refuses_wrong_lengths(part: str, value) -> None:
    lay = state_layout(PAPER)
    parts = {"x": [2.0, 0.0], "A": np.zeros(9), "mem": np.zeros(2), "theta_u": np.zeros(3)}
    parts[part] = value
    n = lay.slices[part].stop - lay.slices[part].start
    with pytest.raises(ValueError, match=rf"^{part} must have {n} entries"):
        lay.pack(**parts)


# ---- wrong types are ValueErrors, not AttributeErrors ----------------------------------

@pytest.mark.parametrize("builder", [controller_step_function, controller_rates_function])
def test_a_string_design_is_a_value_error(builder) -> None:
    with pytest.raises(ValueError, match="design must be a Design"):
        builder("x")


def test_a_string_scenario_is_a_value_error() -> None:
    with pytest.raises(ValueError, match="scenario must be a Scenario, got 'paper'"):
        simulate(PAPER, scenario="paper")
    with pytest.raises(ValueError, match="scenario must be a Scenario"):
        monte_carlo(PAPER, scenario="paper", seeds=1)
    with pytest.raises(ValueError, match="design must be a Design"):
        simulate("paper")


@pytest.mark.parametrize("seeds", [True, [1.5], [], [-1], "ab", 0])
def test_bad_seed_lists_are_value_errors(seeds) -> None:
    with pytest.raises(ValueError, match="seeds"):
        monte_carlo(PAPER, SHORT, seeds=seeds)


@pytest.mark.parametrize("seed", [-1, 1.5, True, None, "3"])
def test_bad_seeds_are_value_errors(seed) -> None:
    with pytest.raises(ValueError, match="seed must be an integer >= 0"):
        simulate(PAPER, SHORT, seed=seed)


# ---- NumPy integers are integers -------------------------------------------------------

def test_numpy_integers_are_accepted_where_an_int_is() -> None:
    net = paper_design(n_wavelets=np.int64(2)).approximator
    assert net.options["n_wavelets"] == 2 and type(net.options["n_wavelets"]) is int
    assert net.n_A == paper_design(n_wavelets=2).approximator.n_A
    assert ControllerParams(delta_max=np.int64(1)).delta_max == 1.0
    assert Scenario(substeps=np.int64(3)) == Scenario(substeps=3)
    assert Scenario(psi0=np.int64(1), r0=np.float32(0.5)) == Scenario(psi0=1.0, r0=0.5)
    a = simulate(PAPER, SHORT, seed=np.int64(3))
    b = simulate(PAPER, SHORT, seed=3)
    np.testing.assert_array_equal(a.A0, b.A0)
    np.testing.assert_array_equal(a.E1, b.E1)
    assert a.seed == 3 and type(a.seed) is int
    np.testing.assert_array_equal(initial_state(PAPER, SHORT, np.int64(5))[0],
                                  initial_state(PAPER, SHORT, 5)[0])
    mc = monte_carlo(PAPER, SHORT, seeds=np.int64(4))
    np.testing.assert_array_equal(mc.seeds, np.arange(4))
    np.testing.assert_array_equal(mc.mse, monte_carlo(PAPER, SHORT, seeds=4).mse)
    np.testing.assert_array_equal(monte_carlo(PAPER, SHORT, seeds=np.array([3, 1])).seeds,
                                  [3, 1])


@pytest.mark.parametrize("value", [np.float64(2.0), np.bool_(True), 2.0])
def test_non_integers_are_not_counts(value) -> None:
    paper_design(n_wavelets=2), paper_design(n_wavelets=1)  # built (and cached) first
    with pytest.raises(ValueError, match="n_wavelets must be an integer"):
        paper_design(n_wavelets=value)
    with pytest.raises(ValueError, match="substeps must be an integer"):
        Scenario(substeps=value)


# ---- adaptation off --------------------------------------------------------------------

@pytest.mark.parametrize("backend", ["casadi", "c"])
def test_lambda1_zero_holds_the_weights_exactly(backend: str) -> None:
    design = paper_design(lambda1=0.0)
    res = simulate(design, SHORT, seed=1, backend=backend)
    assert np.array_equal(res.A_hat, np.tile(res.A0, (res.t.size, 1)))
    assert np.array_equal(res.final_state[state_layout(design).slices["A"]], res.A0)
    assert np.max(res.theta_u_hat) > 0  # the other law still adapts
    ref = simulate(paper_design(), SHORT, seed=1, backend=backend)
    assert not np.array_equal(ref.A_hat[-1], ref.A0)  # and with lambda1 > 0 A moves


@pytest.mark.parametrize("backend", ["casadi", "c"])
def test_lambda2_zero_holds_the_bound_estimate_at_zero(backend: str) -> None:
    design = paper_design(lambda2=0.0)
    res = simulate(design, SHORT, seed=1, backend=backend)
    assert np.array_equal(res.theta_u_hat, np.zeros_like(res.theta_u_hat))
    assert np.array_equal(res.final_state[state_layout(design).slices["theta_u"]],
                          np.zeros(3))
    assert not np.array_equal(res.A_hat[-1], res.A0)
    both = simulate(paper_design(lambda1=0.0, lambda2=0.0), SHORT, seed=1, backend=backend)
    assert np.array_equal(both.A_hat[-1], both.A0) and not np.any(both.theta_u_hat)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"scenario": "paper"}, "scenario must be a Scenario"),
    ({"theta_u0": [0.0]}, "theta_u0 must have 3 entries"),
    ({"theta_u0": "ab"}, "theta_u0 must be an array of numbers"),
    ({"theta_u0": [0.0, np.nan, 0.0]}, "theta_u0 must be finite"),
])
def test_continuous_rollout_refuses_bad_arguments(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        rollout(PAPER, **kwargs, h=0.01)
    with pytest.raises(ValueError, match="design must be a Design"):
        rollout("x", h=0.01)


def test_divergence_message_prints_plain_numbers() -> None:
    err = DivergenceError("A_hat[w_1]", np.float64(2.5), np.float64(np.nan), "seed 3")
    assert str(err) == "simulation diverged: A_hat[w_1] = nan at t = 2.5 s (seed 3)"
