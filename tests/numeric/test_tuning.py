"""srwnn tune's machinery: the parametric kernel, the objective, the search, the design file."""

import dataclasses
import math

import numpy as np
import pytest

from srwnn.numeric.codegen.load import build_controller
from srwnn.numeric.simulate.rollout import LOG_FIELDS
from srwnn.numeric.simulate.run import initial_state
from srwnn.numeric.tuning import gains
from srwnn.numeric.tuning import search as tuning
from srwnn.numeric.tuning.kernel import OUT_FIELDS, kernel_spec, load_kernel, load_stats
from srwnn.numeric.tuning.long_horizon import long_horizon_check
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import paper_scenario

NAMES = gains.CORE_GAINS
SIGMA_NAMES = NAMES + ("sigma1", "sigma2")
SHORT = dataclasses.replace(paper_scenario(), horizon=10.0)


def _gains(design, names=NAMES):
    return [gains.gain_value(design, n) for n in names]


@pytest.mark.parametrize("changes", [{}, {"k1": 2.0, "k2": 1.0, "lambda1": 0.01,
                                          "lambda2": 0.001, "beta": 0.2}])
def test_kernel_equals_the_product_rollout(changes):
    # the kernel keeps the gains free; at fixed gains it is the product sample, run for run
    design = paper_design(**changes)
    kern = load_kernel(kernel_spec(paper_design(), SHORT, NAMES))
    n = SHORT.n_samples(0.1)
    t = np.arange(n) * 0.1
    z0 = np.vstack([initial_state(design, SHORT, s)[0] for s in range(3)])
    out = kern.run(z0, np.tile(_gains(design), (3, 1)), t)
    ref = build_controller(design, SHORT).rollout_batch(z0, t, full=True, threads=1)
    np.testing.assert_allclose(out[:, 0] / n, ref.mse, rtol=1e-12)
    delta = ref.LOG[:, LOG_FIELDS.index("delta"), :]
    np.testing.assert_allclose(out[:, 1], np.abs(np.diff(delta, axis=1)).sum(axis=1),
                               rtol=1e-12)
    np.testing.assert_array_equal(out[:, 2], n)
    np.testing.assert_allclose(out[:, 3], np.abs(delta).max(axis=1), rtol=1e-14)
    A = ref.Z[:, 2:2 + 9, :]  # z = [psi, r, A (9 at N_w = 1), ...]
    np.testing.assert_allclose(out[:, 4], np.abs(A[:, :, : n // 2]).max(axis=(1, 2)))
    np.testing.assert_allclose(out[:, 5], np.abs(A[:, :, n // 2:]).max(axis=(1, 2)))
    assert len(OUT_FIELDS) == out.shape[1]


@pytest.mark.parametrize("mod", ["sigma", "e"])
def test_kernel_with_free_modification_settings_equals_the_product_rollout(mod):
    # sigma1, sigma2 are settings of the modification, kept free in the kernel like the gains
    base = paper_design(modification=mod)
    design = base.replace(k1=0.8, sigma1=0.05, sigma2=2.0)
    assert gains.searched_gains(base) == SIGMA_NAMES
    kern = load_kernel(kernel_spec(base, SHORT, SIGMA_NAMES))
    n = SHORT.n_samples(0.1)
    t = np.arange(n) * 0.1
    z0 = np.vstack([initial_state(design, SHORT, s)[0] for s in range(2)])
    out = kern.run(z0, np.tile(_gains(design, SIGMA_NAMES), (2, 1)), t)
    ref = build_controller(design, SHORT).rollout_batch(z0, t, threads=1)
    np.testing.assert_allclose(out[:, 0] / n, ref.mse, rtol=1e-12)
    # the settings are inputs that matter: another sigma2 gives another run
    other = kern.run(z0, np.tile(_gains(design.replace(sigma2=4.0), SIGMA_NAMES), (2, 1)), t)
    assert np.max(np.abs(other[:, 0] - out[:, 0])) > 1e-9


def test_kernel_refuses_a_name_the_design_does_not_have():
    with pytest.raises(ValueError, match="sigma1.*neither a ControllerParams field"):
        kernel_spec(paper_design(), SHORT, SIGMA_NAMES)  # the paper's laws have no leakage
    with pytest.raises(ValueError, match="design must be a Design"):
        kernel_spec(ControllerParams(), SHORT, NAMES)


def test_kernel_stops_a_run_at_divergence():
    kern = load_kernel(kernel_spec(paper_design(), SHORT, NAMES))
    n = SHORT.n_samples(0.1)
    z0 = initial_state(paper_design(), SHORT, 0)[0][None, :]
    out = kern.run(z0, np.array([_gains(paper_design())]), np.arange(n) * 0.1, bound=1.0)
    assert out[0, 2] < n  # psi(0) = 2 rad is "beyond" a bound of 1: stopped at sample 0
    with pytest.raises(ValueError, match="p must be"):
        kern.run(z0, np.zeros((1, 3)), np.arange(n) * 0.1)
    with pytest.raises(ValueError, match="finite"):
        kern.run(z0, np.full((1, 5), np.nan), np.arange(n) * 0.1)


def test_kernel_is_loaded_once_per_process():
    spec = kernel_spec(paper_design(), SHORT, NAMES)
    load_kernel(spec)
    before = load_stats()
    for _ in range(3):
        load_kernel(spec)
    after = load_stats()
    assert after["loads"] == before["loads"] and after["calls"] == before["calls"] + 3
    assert spec.digest in after["digests"]


def test_a_diverged_run_makes_the_cost_infinite_and_is_recorded():
    runs = tuning.run_set(paper_design(), [SHORT], range(3), NAMES)
    with pytest.raises(ValueError, match="design must be a Design"):
        tuning.run_set(ControllerParams(), [SHORT], range(3), NAMES)
    n = runs.n_steps[0]
    out = np.tile([0.01 * n, 0.5, n, 0.1, 1.0, 1.0, 1.0, 1.0], (3, 1))
    ok = tuning.score(runs, out, 0.1)
    assert math.isfinite(ok.cost) and ok.diverged == 0
    assert ok.cost == pytest.approx(0.1 + 0.1 * 0.5 / 10.0)
    out[1, 2] = n - 7
    bad = tuning.score(runs, out, 0.1)
    assert bad.cost == math.inf and bad.diverged == 1 and bad.n_runs == 3
    assert not tuning.bounded(runs, out)[1] and tuning.bounded(runs, out)[0]
    out[0, 5] = 1.06  # A_hat grew 6 % in the second half
    assert not tuning.bounded(runs, out)[0]


def test_unit_coordinates_round_trip_on_a_log_scale():
    g = np.array([0.5, 0.3, 0.001, 0.01, 0.7])
    np.testing.assert_allclose(gains.from_unit(NAMES, gains.to_unit(NAMES, g)), g)
    lo = gains.from_unit(NAMES, np.zeros(5))
    assert lo.tolist() == [gains.BOUNDS[n][0] for n in NAMES]
    assert gains.searched_gains(paper_design()) == NAMES


def _small_runs():
    d = paper_design()
    runs = tuning.run_set(d, [SHORT], range(4), NAMES)
    guard = tuning.run_set(d, [dataclasses.replace(SHORT, horizon=30.0)], range(1), NAMES)
    return d, runs, guard


def test_search_is_seeded_and_beats_its_start():
    d, runs, guard = _small_runs()
    a = tuning.search(d, runs, tuning.local_evaluator, budget=16, seed=5, guard=guard)
    b = tuning.search(d, runs, tuning.local_evaluator, budget=16, seed=5, guard=guard)
    c = tuning.search(d, runs, tuning.local_evaluator, budget=16, seed=6, guard=guard)
    assert a.best_gains == b.best_gains and a.history == b.history
    assert c.best_gains != a.best_gains
    assert a.evaluations == 16 and a.generations == 2
    assert a.best.cost <= a.start.cost and a.feasible_found
    for n, (lo, hi) in ((n, gains.BOUNDS[n]) for n in NAMES):
        assert lo <= a.best_gains[n] <= hi


def test_a_rejecting_constraint_leaves_no_feasible_design():
    d, runs, _ = _small_runs()
    res = tuning.search(d, runs, tuning.local_evaluator, budget=8, seed=1,
                        constraint=lambda design: False)
    assert not res.feasible_found and not res.start_feasible


def test_ctrl_c_keeps_the_best_design_so_far():
    d, runs, _ = _small_runs()
    calls = {"n": 0}

    def evaluate(rs, P):
        calls["n"] += 1
        if calls["n"] == 4:  # start point, generations 1 and 2, then Ctrl-C
            raise KeyboardInterrupt
        return tuning.local_evaluator(rs, P)

    res = tuning.search(d, runs, evaluate, budget=40, seed=2)
    full = tuning.search(d, runs, tuning.local_evaluator, budget=16, seed=2)
    assert res.interrupted and res.generations == 2
    assert res.best_gains == full.best_gains  # the same two generations


def test_long_horizon_check_can_fail():
    sc = paper_scenario()
    grows = long_horizon_check(paper_design(lambda1=0.5), sc, 200.0)
    assert not grows["passed"] and grows["growth_A"] > 0.05
    still = long_horizon_check(paper_design(lambda1=0.0), sc, 200.0)
    assert still["passed"] and still["growth_A"] == 0.0
    # eq. (26) is monotone: judged, theta_u_hat's drift fails the check
    drift = long_horizon_check(paper_design(lambda1=0.0), sc, 200.0,
                                      bound_theta_u=True)
    assert not drift["passed"] and drift["growth_theta_u"] > 0.05


def test_bounds_can_be_overridden_and_are_checked():
    b = gains.parse_bounds("k1=1:20, beta=0.1:1")
    assert b["k1"] == (1.0, 20.0) and b["beta"] == (0.1, 1.0) and b["k2"] == gains.BOUNDS["k2"]
    for bad, needle in (("kx=1:2", "unknown gain"), ("k1=2:1", "0 < low < high"),
                        ("k1=0:1", "0 < low < high"), ("k1=1", "NAME=LOW:HIGH"),
                        ("k1=1:inf", "finite")):
        with pytest.raises(ValueError, match=needle):
            gains.parse_bounds(bad)
    d, runs, _ = _small_runs()
    res = tuning.search(d, runs, tuning.local_evaluator, budget=8, seed=1, bounds=b)
    for n, (lo, hi) in b.items():
        if n in res.best_gains:
            assert lo <= res.best_gains[n] <= hi


def test_sigma_gains_join_the_search_where_the_modification_has_them():
    assert gains.searched_gains(paper_design(modification="sigma")) == SIGMA_NAMES
    assert gains.searched_gains(paper_design(modification="e")) == SIGMA_NAMES
    # the projection's radius and box and the dead-zone width are settings, not gains
    assert gains.searched_gains(paper_design(modification="projection")) == NAMES
    assert gains.searched_gains(paper_design(modification="deadzone")) == NAMES
    assert gains.searched_gains(paper_design()) == NAMES
    u = gains.to_unit(("sigma1", "sigma2"), [0.01, 0.001])
    np.testing.assert_allclose(gains.from_unit(("sigma1", "sigma2"), u), [0.01, 0.001])


def test_gain_values_come_from_the_params_or_the_modification():
    d = paper_design(modification="sigma", sigma2=0.5, k2=0.4)  # inside the search bounds
    assert gains.gain_value(d, "k2") == 0.4 and gains.gain_value(d, "sigma2") == 0.5
    with pytest.raises(ValueError, match="sigma1"):
        gains.gain_value(paper_design(), "sigma1")
    # the search starts at the design's own settings, and Design.replace writes gains back
    runs = tuning.run_set(d, [SHORT], range(2), SIGMA_NAMES)
    own = tuning.evaluate_design(d, runs, tuning.local_evaluator)
    res = tuning.search(d, runs, tuning.local_evaluator, budget=8, seed=0)
    assert res.start == own
    assert own != tuning.evaluate_design(d.replace(sigma2=0.9), runs, tuning.local_evaluator)
    tuned = d.replace(**res.best_gains)
    assert tuned.modification.sigma2 == res.best_gains["sigma2"]
    assert tuned.params.k2 == res.best_gains["k2"]


def test_the_wavelet_loop_swaps_only_the_network_size():
    base = paper_design("exact", gradient="recurrent", modification="sigma", k1=0.7)
    designs = gains.wavelet_designs(base, [1, 3])
    assert [d.approximator.options["n_wavelets"] for d in designs] == [1, 3]
    for d in designs:
        assert d.approximator.gradient == "recurrent" and d.params == base.params
        assert d.plant is base.plant and d.modification == base.modification
    assert designs[0].fingerprint() == base.fingerprint()  # N_w = 1 is the base itself
    assert designs[1].fingerprint() != base.fingerprint()
    with pytest.raises(ValueError, match="n_wavelets"):
        gains.wavelet_designs(base, [0])
