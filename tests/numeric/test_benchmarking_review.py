"""Benchmark machinery that decides targets: the floor check bites, ratios need a valid floor."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from designs import actuator_design, rbf_approximator

from srwnn.numeric.bench import measure as benchmarking
from srwnn.numeric.bench import timing
from srwnn.numeric.bench.measure import FLOOR_RTOL
from srwnn.numeric.bench.timing import (
    FLOOR_NAME,
    csrc_file,
    fit_exponent,
    floor_agreement,
    floor_timer,
)
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.params import ControllerParams


@pytest.fixture(scope="module", autouse=True)
def _private_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    mp = pytest.MonkeyPatch()
    mp.setenv("SRWNN_CACHE_DIR", str(tmp_path_factory.mktemp("bench-cache")))
    yield
    mp.undo()


def test_the_floor_ships_with_the_package() -> None:
    # an installed copy has no checkout's benchmarks/ folder: the floor is package data
    with csrc_file(FLOOR_NAME) as src:
        assert src.is_file() and "srwnn_step(" in src.read_text()
        assert "numeric" in src.parts and "csrc" in src.parts


def test_floor_agrees_and_a_wrong_floor_is_caught(tmp_path: Path) -> None:
    p1 = paper_design(n_wavelets=1)
    assert floor_agreement(floor_timer(), p1, n=50) <= FLOOR_RTOL
    # K2 off by 3 %: the agreement check must see it (the test of the check).
    with csrc_file(FLOOR_NAME) as src:
        text = src.read_text()
    assert "#define K2 0.3\n" in text
    wrong = tmp_path / "floor_wrong.c"
    wrong.write_text(text.replace("#define K2 0.3\n", "#define K2 0.31\n"))
    assert floor_agreement(floor_timer(wrong), p1, n=50) > 1e-6
    # and the floor is not the step of another design (a Design, K2 off by 3 %)
    assert floor_agreement(floor_timer(), paper_design(k2=0.31), n=20) > 1e-6


def _result(floor_rel_error: float | None) -> dict[str, object]:
    return {"step_ns": {"1": 30.0}, "floor_ns": 25.0, "casadi_call_ns": 5e4,
            "python_control_s": 0.04, "rollout_s": 2e-4, "compile_s": {"1": 0.3},
            "monte_carlo_s": 2.0, "monte_carlo_n": 10_000, "step_exponent_large": None,
            "floor_rel_error": floor_rel_error}


def test_floor_ratio_only_for_a_floor_that_computes_the_same_step() -> None:
    good = benchmarking.decide_targets(_result(1e-15))
    assert good["ratios"]["step_over_floor"] == pytest.approx(30.0 / 25.0)
    assert good["targets"]["step_within_1.5x_floor"] is True
    for bad in (1e-3, None):
        res = benchmarking.decide_targets(_result(bad))
        assert res["ratios"]["step_over_floor"] is None
        assert res["targets"]["step_within_1.5x_floor"] is None
    slow = _result(1e-15)
    slow["step_ns"] = {"1": 40.0}
    assert benchmarking.decide_targets(slow)["targets"]["step_within_1.5x_floor"] is False


def test_fit_exponent_recovers_a_power_law() -> None:
    n = np.array([1.0, 2.0, 4.0, 8.0, 16.0])
    assert fit_exponent(n, 7.0 * n**1.3) == pytest.approx(1.3, rel=1e-12)
    with pytest.raises(ValueError, match="2 matching points"):
        fit_exponent([1.0], [2.0])
    with pytest.raises(ValueError, match="positive"):
        fit_exponent([1.0, 2.0], [1.0, 0.0])


@pytest.mark.parametrize(("kwargs", "field"), [({"monte_carlo": -1}, "monte_carlo"),
                                               ({"step_iters": 0}, "step_iters"),
                                               ({"repeats": 0}, "repeats")])
def test_run_benchmarks_refuses_bad_counts_before_any_work(kwargs: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        benchmarking.run_benchmarks((1,), design=paper_design(), **kwargs)


@pytest.mark.parametrize("design", [paper_design(), paper_design(n_wavelets=3),
                                    paper_design(gradient="recurrent"),
                                    actuator_design(rbf_approximator())],
                         ids=["paper", "nw3", "recurrent", "rbf"])
def test_typical_inputs_fit_the_design(design) -> None:
    ins = timing.typical_inputs(design)
    f = controller_step_function(design)
    assert len(ins) == f.n_in()
    for i, a in enumerate(ins):
        assert np.asarray(a).size == f.numel_in(i)
    outs = [np.asarray(v).ravel() for v in f(*ins)]
    assert np.all(np.isfinite(np.concatenate(outs)))
    np.testing.assert_array_equal(ins[2], timing.typical_inputs(design)[2])  # seeded


@pytest.mark.parametrize(("design", "match"), [
    (actuator_design(rbf_approximator()), "needs the SRWNN"),
    (paper_design(gradient="recurrent"), "truncated-gradient"),
    ("paper", "design must be a Design"),
    (ControllerParams(), "design must be a Design"),
])
def test_run_benchmarks_refuses_a_design_it_cannot_time(design, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        benchmarking.run_benchmarks((1,), design=design)


def test_step_timer_refuses_a_recurrent_design() -> None:
    with pytest.raises(ValueError, match="truncated-gradient"):
        timing.step_timer(paper_design(gradient="recurrent"))


def test_the_floor_check_compares_srwnn_steps_only() -> None:
    with pytest.raises(ValueError, match="SRWNN"):
        floor_agreement(floor_timer(), actuator_design(rbf_approximator()), n=1)


def test_with_wavelets_swaps_the_srwnn_only() -> None:
    d = benchmarking.with_wavelets(paper_design(k1=0.7), 4)
    assert d.approximator.options["n_wavelets"] == 4 and d.params.k1 == 0.7
    assert d.approximator.gradient == "truncated" and d.plant is paper_design().plant


def test_casadi_call_seconds_times_a_user_design() -> None:
    call_s, buffer_s = timing.casadi_call_seconds(actuator_design(rbf_approximator()), 1)
    assert call_s > 0 and buffer_s > 0
