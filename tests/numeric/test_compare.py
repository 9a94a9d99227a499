"""srwnn compare: metrics, aggregation, strict JSON, a tiny run, and the baselines' C export."""

import dataclasses
import json
import math

import numpy as np
import pytest

from srwnn.numeric.compare import tables as cmp
from srwnn.numeric.compare.baselines import compiled_step, generate_c_function
from srwnn.numeric.compare.report import compare_report, format_table
from srwnn.numeric.files import json_text
from srwnn.symbolic.baselines.autopilots import ismc_baseline, pid_baseline
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.compare import COMPARE_SCENARIOS

PAPER = paper_design()

TINY = dataclasses.replace(COMPARE_SCENARIOS["gentle-steps"], horizon=20.0)
FIELDS = ("controller", "plant", "scenario", "rms_deg", "max_deg", "iae", "rudder_tv_deg",
          "saturated_fraction", "n_seeds")


def _strict(text):
    def bad(name):
        raise AssertionError(f"non-strict JSON constant {name}")
    return json.loads(text, parse_constant=bad)


def test_metrics_against_a_hand_computed_run():
    t = np.arange(5) * 0.5
    E1 = np.radians([50.0, 1.0, -2.0, 2.0, 0.0]) + np.array([0, 2 * math.pi, 0, -2 * math.pi, 0])
    delta = np.radians([0.0, 1.0, -1.0, 0.0, 0.0])
    sat = np.array([True, False, True, False, False])
    m = cmp.run_metrics(t, E1, delta, sat, settle=0.5)  # drops the first sample
    assert m["rms_deg"] == pytest.approx(math.sqrt((1 + 4 + 4 + 0) / 4))
    assert m["max_deg"] == pytest.approx(2.0)
    assert m["iae"] == pytest.approx(5.0 * 0.5)
    assert m["rudder_tv_deg"] == pytest.approx(2.0 + 1.0 + 0.0)
    assert m["saturated_fraction"] == pytest.approx(0.25)
    with pytest.raises(ValueError, match="settle"):
        cmp.run_metrics(t, E1, delta, sat, settle=10.0)


def test_a_diverged_run_is_an_infinite_error_and_null_in_json():
    ok = {k: 1.0 for k in cmp.METRICS}
    agg = cmp.aggregate([ok, None, None])
    assert agg["rms_deg"] == math.inf and agg["n_diverged"] == 2
    assert agg["saturated_fraction"] == 1.0  # over the runs that completed
    row = {"controller": "x", "plant": "p", "scenario": "s", **agg, "n_seeds": 3,
           "settle_s": 10.0}
    assert _strict(json_text({"rows": [row]}))["rows"][0]["rms_deg"] is None
    assert "diverged" in format_table([row])


def test_settling_time_rule():
    assert cmp.settling_time(COMPARE_SCENARIOS["gentle-sine"]) == 10.0
    assert cmp.settling_time(TINY) == 5.0


def test_tiny_compare_has_every_controller_and_strict_json():
    traces = {}
    rows = cmp.compare_rows(PAPER, TINY, 2, traces=traces)
    assert [r["controller"] for r in rows] == list(cmp.CONTROLLERS)
    for r in rows:
        for f in FIELDS:
            assert f in r, f
        assert r["n_seeds"] == (2 if r["controller"] in cmp.RANDOM else 1)
        assert r["plant"] == PAPER.plant.name and r["scenario"] == "gentle-steps"
    report = compare_report(PAPER, rows, 2)
    back = _strict(json_text(report))
    assert len(back["rows"]) == 6 and set(traces) == set(cmp.CONTROLLERS)
    assert back["design"] == PAPER.identity()  # the report names its design at the top
    assert back["winners"] == {"gentle-steps": cmp.winner(rows)}
    assert back["params"] == PAPER.params.to_dict() and "input_maps" not in back
    assert cmp.winner(rows) in cmp.CONTROLLERS
    text = format_table(rows)
    assert "lowest RMS heading error" in text


def test_input_map_rows_cover_every_map():
    rows = cmp.input_map_rows(PAPER, TINY, [0])
    assert [r["input_map"] for r in rows] == ["psi-r", "wpsi-r", "e1-e2", "e1-r",
                                              "r-delta_prev"]  # v-r: the plant has no v
    assert all(math.isfinite(r["rms_deg"]) for r in rows)


def test_bad_seeds_and_names_are_refused():
    with pytest.raises(ValueError, match="seeds"):
        cmp.compare_rows(PAPER, TINY, 0)
    with pytest.raises(ValueError, match="scenario"):
        cmp.compare_rows(PAPER, "no-such-manoeuvre", 1)
    # a plant name or a bare ControllerParams is not a design: the front door builds one
    for bad in ("remus-yaw", ControllerParams()):
        with pytest.raises(ValueError, match="design must be a Design"):
            cmp.compare_rows(bad, TINY, 1)
        with pytest.raises(ValueError, match="design must be a Design"):
            cmp.input_map_rows(bad, TINY, 1)
        with pytest.raises(ValueError, match="design must be a Design"):
            compare_report(bad, [], 1)


@pytest.mark.parametrize("make", [pid_baseline, ismc_baseline])
def test_compiled_baseline_step_equals_the_vm(make, tmp_path):
    from srwnn.numeric.codegen.compile import compiler
    from srwnn.symbolic.errors import CompilationError

    try:
        compiler()
    except CompilationError as exc:
        pytest.skip(str(exc))
    step = make(paper_design()).step()
    c_fun = compiled_step(step, tmp_path)
    rng = np.random.default_rng(0)
    for _ in range(50):
        args = [rng.normal(size=2), rng.normal(size=3), rng.normal(size=1)]
        for got, want in zip(c_fun(*args), step(*args), strict=True):
            assert np.array_equal(np.asarray(got), np.asarray(want))


def test_generated_c_has_the_casadi_interface(tmp_path):
    c, h = generate_c_function(pid_baseline(paper_design()).step(), tmp_path)
    assert "int pid_step(const casadi_real** arg" in h.read_text()
    assert c.read_text().count("pid_step") > 1


def test_compare_on_a_wrapping_open_loop_unstable_plant():
    # a yaw plant whose nominal model is unstable (a > 0, like the sway-yaw one) and whose
    # heading wraps: the rules still place their poles, the turn passes +-pi without a jump
    from srwnn.symbolic.plants.model import yaw_plant_model
    from srwnn.symbolic.plants.remus_yaw import YawModel

    actual = YawModel(0.3, -11.28, 1.751)
    plant = yaw_plant_model(actual, YawModel(0.3, 0.0, 1.751), name="unstable-wrapped")
    plant = plant.replace(wrap_heading=True)
    turn = dataclasses.replace(COMPARE_SCENARIOS["gentle-turn"], horizon=60.0)
    rows = {r["controller"]: r for r in cmp.compare_rows(PAPER.replace(plant=plant), turn, [0])}
    assert rows["pid"]["plant"] == "unstable-wrapped"
    for key in ("backstepping", "pid", "ismc"):
        assert rows[key]["n_diverged"] == 0 and rows[key]["max_deg"] < 10.0, rows[key]


def test_every_controller_runs_on_the_design_s_plant():
    exact = paper_design("exact", k1=0.8)
    ctrls = cmp.controllers(exact, TINY)
    assert {c.plant.name for c in ctrls.values()} == {"remus-yaw (exact)"}
    assert ctrls["srwnn"].params.k1 == 0.8 and ctrls["backstepping"].params.k1 == 0.8


@pytest.mark.parametrize("make", ["no_network_design", "wnn_design"])
def test_network_baselines_run_in_the_compiled_backend(make):
    from srwnn.numeric.codegen.compile import compiler
    from srwnn.numeric.simulate.run import simulate
    from srwnn.symbolic.baselines import backstepping as baselines
    from srwnn.symbolic.errors import CompilationError

    try:
        compiler()
    except CompilationError as exc:
        pytest.skip(str(exc))
    d = getattr(baselines, make)(paper_design())
    vm = simulate(d, TINY, seed=1)
    c = simulate(d, TINY, seed=1, backend="c")
    assert np.allclose(c.E1, vm.E1, rtol=0, atol=1e-9)
    assert np.allclose(c.delta, vm.delta, rtol=0, atol=1e-9)
