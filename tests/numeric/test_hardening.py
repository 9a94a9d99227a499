"""Bad input as a new user tries it: clear ValueErrors, no broadcast, no NaN command.

Also adaptation switched off (lambda1 = 0, lambda2 = 0) holds the estimates exactly.
"""

from __future__ import annotations

import math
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


# ---- item 8, second pass: one memory guard, capped values, user callables named -----------

def test_the_memory_estimate_refuses_before_any_work() -> None:
    from srwnn.numeric.memory import MAX_BYTES, check_memory, memory_estimate, rollout_copies
    from srwnn.numeric.simulate.run import check_run_memory

    assert memory_estimate(floats=10, copies=2, numbers=1, processes=0) == 8 * 20 + 64
    assert check_memory("x", MAX_BYTES) == MAX_BYTES
    for bad in (MAX_BYTES + 1, float("inf"), float("nan"), memory_estimate(numbers=10**300)):
        with pytest.raises(ValueError, match="^seeds 7 would need about"):
            check_memory("seeds 7", bad)
    assert rollout_copies("casadi", 25) > rollout_copies("casadi") > rollout_copies("c")
    # 10^6 samples in the VM (7 GB measured) are refused, the compiled rollout holds them
    with pytest.raises(ValueError, match="1000000 samples"):
        check_run_memory(PAPER, 10**6)
    check_run_memory(PAPER, 10**6, backend="c")
    with pytest.raises(ValueError, match="would need"):
        simulate(PAPER, replace(SHORT, horizon=1e5))
    with pytest.raises(ValueError, match="would need"):
        monte_carlo(PAPER, replace(SHORT, horizon=2e4), seeds=25)


def test_comparison_and_bench_counts_are_guarded() -> None:
    from srwnn.numeric.bench.measure import MAX_REPEATS, check_counts
    from srwnn.numeric.compare.tables import compare_rows

    with pytest.raises(ValueError, match="seeds 100000000"):
        compare_rows(PAPER, "paper", 10**8)
    with pytest.raises(ValueError, match=f"repeats must be at most {MAX_REPEATS}"):
        check_counts(PAPER, MAX_REPEATS + 1, 0, 3)
    with pytest.raises(ValueError, match="monte_carlo 100000000"):
        check_counts(PAPER, 3, 10**8, 3)
    check_counts(PAPER, 5, 10_000, 7)  # the defaults pass


@pytest.mark.parametrize("modification", ["sigma", "projection"])
def test_no_accepted_value_gives_proved_with_a_null_bound(modification, monkeypatch) -> None:
    """Every extreme accepted value (0, the smallest double, 1e-300, 1, MAX_GAIN) of each
    gain, setting and stated bound: "proved" only with c > 0 and finite b, E1_max; never
    a traceback (1e308 was one; ``--sigma1 1e308`` is refused by the settings' cap)."""
    from srwnn.symbolic.params import MAX_GAIN
    from srwnn.verification.proofs import ultimate_bound as ub
    from srwnn.verification.proofs.bound_forms import BoundAssumptions

    monkeypatch.setattr(ub, "proof_steps", lambda design, variants: ())  # the closed forms
    extremes = (0.0, 5e-324, 1e-300, 1.0, MAX_GAIN)
    base = paper_design(modification=modification)
    names = ["k1", "k2", "lambda1", "lambda2", "beta", *base.modification.settings()]
    seen = 0
    for name in names:
        for value in extremes:
            try:
                d = base.replace(**{name: value})
            except ValueError:
                continue  # refused: not an accepted value
            for bounds in (BoundAssumptions(), BoundAssumptions(MAX_GAIN, MAX_GAIN, MAX_GAIN,
                                                                 MAX_GAIN)):
                res = ub.ultimate_bound(d, bounds)
                seen += 1
                if res["proved"]:
                    assert res["c"] > 0 and math.isfinite(res["b"]), (name, value, res)
                    assert math.isfinite(res["E1_max"]), (name, value)
                else:
                    assert not all(res["conditions"].values()) or res["c"] is None
    assert seen > 20
    with pytest.raises(ValueError, match="A_star_max must be at most"):
        BoundAssumptions(A_star_max=1e308)
    with pytest.raises(ValueError, match="sigma1 must be at most"):
        paper_design(modification="sigma", sigma1=1e308)


def test_tune_bounds_lie_in_the_gains_valid_ranges() -> None:
    from srwnn.numeric.tuning.gains import BOUNDS, MIN_BOUND, parse_bounds

    assert parse_bounds(None, PAPER) == BOUNDS and all(lo >= MIN_BOUND for lo, _ in
                                                       BOUNDS.values())
    for text in ("k1=1e-300:1e308", "k1=1e-300:1", "k1=0.1:1e308", "beta=1e-7:1"):
        with pytest.raises(ValueError, match="^--bounds: .* must lie in"):
            parse_bounds(text, PAPER, "--bounds")
    with pytest.raises(ValueError, match="sigma1 is not a gain of this design"):
        parse_bounds("sigma1=0.1:1", PAPER)
    assert parse_bounds("sigma1=0.01:0.5", paper_design(modification="sigma"))["sigma1"] == (
        0.01, 0.5)


def _net(**kw) -> Approximator:
    xin, mem, A = ca.SX.sym("x", 2), ca.SX.sym("mem", 0), ca.SX.sym("A", 1)
    f = ca.Function("lin", [xin, mem, A], [A[0] * xin[1], mem, xin[1]])
    return Approximator(f, **{"init": lambda rng: np.array([0.1]), **kw})


@pytest.mark.parametrize(("part", "value", "match"), [
    ("disturbance", lambda t, x: "a string", "disturbance must return one number"),
    ("disturbance", lambda t, x: None, "disturbance must return one number"),
    ("disturbance", lambda t, x: np.ones(3), "disturbance must return a scalar"),
    ("disturbance", lambda t: 0.0, "disturbance: calling it raised TypeError"),
    ("lyapunov", lambda *a, **k: "V", "lyapunov must return one number"),
    ("lyapunov", lambda E1, E2: E1, "lyapunov: calling it raised TypeError"),
    ("approximator", _net(init=lambda rng: "abc"), "its init .* must return 1 numbers"),
    ("approximator", _net(init=lambda rng: [1.0, 2.0]), "its init .* must return 1 finite"),
    ("approximator", _net(init=lambda rng: [np.nan]), "its init .* must return 1 finite"),
])
def test_a_user_part_of_the_wrong_kind_is_one_line_naming_it(part, value, match) -> None:
    design = Design(**{part: value}, name="user")
    with pytest.raises(ValueError, match=match) as err:
        design.fingerprint()
        simulate(design, SHORT)
    assert "\n" not in str(err.value)


def test_an_input_map_that_raises_is_one_line() -> None:
    with pytest.raises(ValueError, match="^inputs must map") as err:
        _net(inputs=lambda h, r: "ab")
    assert "\n" not in str(err.value)


def test_unknown_keywords_and_named_scenarios_are_value_errors(tmp_path) -> None:
    from srwnn.numeric.codegen.package import generate_c_package

    with pytest.raises(ValueError, match="bogus is neither a ControllerParams field"):
        paper_design(bogus=1)
    with pytest.raises(ValueError, match="bogus is neither"):
        PAPER.replace(bogus=1)
    with pytest.raises(ValueError, match="scenario must be a Scenario, got 'paper'"):
        generate_c_package(PAPER, tmp_path / "c", scenario="paper")
    assert not (tmp_path / "c").exists()
