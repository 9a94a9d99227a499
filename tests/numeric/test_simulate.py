"""Tests of srwnn.numeric.simulate.run against an independent Python-loop oracle."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from srwnn.numeric.simulate.divergence import first_divergence
from srwnn.numeric.simulate.results import SIGNALS
from srwnn.numeric.simulate.run import monte_carlo, simulate
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import paper_scenario

from oracles import python_loop_rollout

SHORT = 6.0  # s: long enough to saturate the rudder, short enough to be fast
PAPER = paper_design()


def _draw(design, seed):
    return design.approximator.init(np.random.default_rng(seed))


@pytest.mark.parametrize("disturbance", [False, True])
def test_simulate_matches_python_loop_oracle(disturbance: bool) -> None:
    design = PAPER
    params = design.params
    sc = replace(paper_scenario(disturbance), horizon=SHORT)
    res = simulate(design, sc, seed=3)
    ref = python_loop_rollout(design, sc, _draw(design, 3))
    np.testing.assert_allclose(res.E1, ref["E1"], rtol=1e-9, atol=1e-11)
    np.testing.assert_allclose(res.psi, ref["psi"], rtol=1e-9, atol=1e-11)
    np.testing.assert_allclose(res.delta, ref["delta"], rtol=1e-9, atol=1e-11)
    assert res.mse == pytest.approx(np.mean(ref["E1"] ** 2), rel=1e-9)
    assert res.saturated.dtype == bool
    # saturation flag agrees with the clipped command
    np.testing.assert_array_equal(res.saturated, np.abs(res.delta_unsat) > params.delta_max)
    assert res.max_abs_delta <= params.delta_max + 1e-15


def test_result_signals_are_consistent() -> None:
    sc = replace(paper_scenario(True), horizon=SHORT)
    res = simulate(PAPER, sc, seed=1)
    t = res.t
    np.testing.assert_allclose(t, np.arange(60) * 0.1)
    np.testing.assert_allclose(res.psi_d, np.sin(0.7 * t) + 2 * np.cos(0.3 * t), atol=1e-12)
    np.testing.assert_allclose(res.E1, res.psi - res.psi_d, atol=1e-12)
    # E2 = r - s with s = -K1 E1 + psi_d_dot (eq. 14)
    dpsi = 0.7 * np.cos(0.7 * t) - 0.6 * np.sin(0.3 * t)
    np.testing.assert_allclose(res.E2, res.r + 0.5 * res.E1 - dpsi, atol=1e-12)
    # Omega of the linear split is the cross-flow drag plus d_r
    omega = -94.0 / 8.33 * res.r * np.abs(res.r) + res.r * np.sin(5 * t)
    np.testing.assert_allclose(res.Omega, omega, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(res.A_hat[0], res.A0)
    lam = np.column_stack([np.ones_like(t), np.abs(res.psi), np.abs(res.r)])
    np.testing.assert_allclose(res.delta_u_hat, np.sum(res.theta_u_hat * lam, axis=1),
                               atol=1e-12)


def test_monte_carlo_matches_single_runs() -> None:
    sc = replace(paper_scenario(False), horizon=SHORT)
    mc = monte_carlo(PAPER, sc, [0, 4, 7, 30], progress=False)
    singles = [simulate(PAPER, sc, seed=s) for s in (0, 4, 7, 30)]
    np.testing.assert_allclose(mc.mse, [r.mse for r in singles], rtol=1e-12)
    np.testing.assert_allclose(mc.max_abs_delta, [r.max_abs_delta for r in singles])
    np.testing.assert_allclose(mc.saturated_fraction, [r.saturated_fraction for r in singles])
    assert mc.mse_p05 <= mc.mse_median <= mc.mse_p95
    d = mc.to_dict()
    assert d["n_seeds"] == 4 and d["seeds"] == [0, 4, 7, 30]


def test_monte_carlo_spans_chunks() -> None:
    # more seeds than one map call holds: chunk boundaries must not shuffle seeds
    sc = replace(paper_scenario(True), horizon=1.0)
    mc = monte_carlo(PAPER, sc, 27)
    assert mc.mse[26] == pytest.approx(simulate(PAPER, sc, seed=26).mse, rel=1e-12)
    assert mc.mse[0] == pytest.approx(simulate(PAPER, sc, seed=0).mse, rel=1e-12)


def test_a0_overrides_seed() -> None:
    sc = replace(paper_scenario(True), horizon=1.0)
    A0 = _draw(PAPER, 5)
    res = simulate(PAPER, sc, seed=0, A0=A0)
    assert res.seed is None
    assert res.mse == pytest.approx(simulate(PAPER, sc, seed=5).mse, rel=1e-12)


def test_divergence_names_signal_and_time() -> None:
    design = paper_design(k1=50.0, k2=50.0, delta_max=math.inf)  # k T >> 2: unstable
    sc = paper_scenario(True)
    with pytest.raises(DivergenceError) as info:
        simulate(design, sc, seed=0)
    err = info.value
    assert err.time > 0 and not (math.isfinite(err.value) and abs(err.value) < 1e8)
    assert err.signal in str(err) and "seed 0" in str(err)
    # everything before the reported time is fine
    ok = simulate(design, replace(sc, horizon=err.time - design.params.T), seed=0)
    assert np.all(np.isfinite(ok.E1))
    with pytest.raises(DivergenceError):
        monte_carlo(design, sc, [0])


def test_first_divergence_picks_earliest_sample() -> None:
    rows = np.array([[0.0, 1.0, np.inf, 1.0], [0.0, np.nan, 0.0, 0.0]])
    assert first_divergence(["a", "b"], rows, np.arange(4.0)) == ("b", 1.0, pytest.approx(
        np.nan, nan_ok=True))
    assert first_divergence(["a", "b"], np.zeros((2, 3)), np.arange(3.0)) is None
    assert first_divergence(["a"], np.array([[0.0, 2e8]]), np.arange(2.0))[:2] == ("a", 1.0)


def test_exports_refuse_overwrite(tmp_path) -> None:
    res = simulate(PAPER, replace(paper_scenario(True), horizon=1.0), seed=2)
    j = res.to_json(tmp_path / "run.json")
    data = json.loads(j.read_text())
    assert data["seed"] == 2 and len(data["signals"]["E1"]) == 10
    assert data["design"] == PAPER.identity()  # the output names its design
    np.testing.assert_allclose(data["signals"]["E1"], res.E1)
    c = res.to_csv(tmp_path / "run.csv")
    header = c.read_text().splitlines()[0].split(",")
    assert header[: len(SIGNALS)] == list(SIGNALS)
    table = np.genfromtxt(c, delimiter=",", skip_header=1)
    np.testing.assert_allclose(table[:, SIGNALS.index("E1")], res.E1)
    with pytest.raises(FileExistsError):
        res.to_json(j)
    with pytest.raises(FileExistsError):
        res.to_csv(c)
    res.to_csv(c, overwrite=True)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [({"seed": -1}, "seed"), ({"seed": 1.5}, "seed"), ({"backend": "gpu"}, "backend"),
     ({"A0": [0.0, 1.0]}, "A0")],
)
def test_bad_input_names_field(kwargs: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        simulate(PAPER, replace(paper_scenario(), horizon=0.5), **kwargs)


def test_bad_seeds_for_monte_carlo() -> None:
    with pytest.raises(ValueError, match="seeds"):
        monte_carlo(PAPER, None, 0)
    with pytest.raises(ValueError, match="seeds"):
        monte_carlo(PAPER, None, [-1, 2])


def test_only_a_design_is_simulated() -> None:
    # a bare ControllerParams is not read as the paper's design below the public edge
    for bad in (None, ControllerParams()):
        with pytest.raises(ValueError, match="design must be a Design"):
            simulate(bad, replace(paper_scenario(), horizon=0.5))
        with pytest.raises(ValueError, match="design must be a Design"):
            monte_carlo(bad, replace(paper_scenario(), horizon=0.5), 1)


def test_c_backend_when_available() -> None:
    pytest.importorskip("srwnn.numeric.codegen.load")
    sc = replace(paper_scenario(True), horizon=2.0)
    a = simulate(PAPER, sc, seed=1)
    b = simulate(PAPER, sc, seed=1, backend="c")
    np.testing.assert_allclose(b.E1, a.E1, rtol=1e-9, atol=1e-12)


def test_monte_carlo_can_skip_diverged_seeds() -> None:
    design = paper_design(k1=50.0, k2=50.0, delta_max=math.inf)
    mc = monte_carlo(design, paper_scenario(True), [0, 1], skip_diverged=True)
    assert [d[0] for d in mc.diverged] == [0, 1]
    assert mc.seeds.size == 0 and math.isnan(mc.mse_median)
    assert mc.to_dict()["diverged"][0]["seed"] == 0
    assert mc.to_dict()["design"] == design.identity()


def test_c_backend_monte_carlo_when_available() -> None:
    pytest.importorskip("srwnn.numeric.codegen.load")
    sc = replace(paper_scenario(False), horizon=3.0)
    a = monte_carlo(PAPER, sc, [0, 3, 9])
    b = monte_carlo(PAPER, sc, [0, 3, 9], backend="c")
    np.testing.assert_allclose(b.mse, a.mse, rtol=1e-9)
    np.testing.assert_allclose(b.saturated_fraction, a.saturated_fraction)


def test_final_weights_are_those_at_the_horizon() -> None:
    """A_final is what the last sample's adaptation produced: the weights the controller of a
    run one sample longer reads at t = horizon (not the last row of A_hat, read at t_{n-1})."""
    T = PAPER.params.T
    short = simulate(PAPER, replace(paper_scenario(True), horizon=2.0), seed=3)
    longer = simulate(PAPER, replace(paper_scenario(True), horizon=2.0 + T), seed=3)
    summary = short.summary()
    np.testing.assert_allclose(summary["A_final"], longer.A_hat[-1], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(summary["theta_u_final"], longer.theta_u_hat[-1], rtol=1e-12,
                               atol=1e-15)
    # the adaptation moved the weights over the last sample: the check tells them apart
    assert np.max(np.abs(short.A_hat[-1] - longer.A_hat[-1])) > 1e-9


def test_percentile_band_counts_diverged_runs_as_infinite() -> None:
    from srwnn.numeric.simulate.results import percentile_band

    rng = np.random.default_rng(5)
    big = 1e300  # oracle: a diverged run as a huge finite MSE, percentiles by NumPy
    for n_ok, n_div in ((1, 0), (7, 0), (50, 0), (45, 5), (20, 20), (3, 1), (1, 3), (0, 2)):
        vals = rng.uniform(0.1, 3.0, n_ok)
        got = percentile_band(vals, n_div)
        full = np.concatenate([vals, np.full(n_div, big)])
        for g, q in zip(got, (5, 50, 95), strict=True):
            want = float(np.percentile(full, q))
            if want > 1e200:
                assert g == math.inf, (n_ok, n_div, q)
            else:
                assert g == pytest.approx(want, rel=1e-12), (n_ok, n_div, q)
    assert all(math.isnan(v) for v in percentile_band(np.array([]), 0))
    with pytest.raises(ValueError, match="n_diverged"):
        percentile_band(np.ones(3), -1)
