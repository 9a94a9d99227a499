"""The held-out comparison's machinery on small cases: the kernel's settled metrics equal the
comparison's, the baselines run on every member, the statistics and the goal test."""

import dataclasses
import math

import numpy as np
import pytest

from srwnn.numeric.compare.baselines import baseline_sample_function, baseline_start
from srwnn.numeric.compare.family import (
    family_rows,
    ratio_goal,
    run_baseline,
    run_design,
    settle_index,
    summarise,
)
from srwnn.numeric.compare.tables import run_metrics, settling_time
from srwnn.numeric.simulate.family import (
    family_measurement,
    family_plant,
    member_noise,
    on_family,
    quantile,
)
from srwnn.numeric.simulate.measurement import Measurement
from srwnn.numeric.simulate.run import simulate
from srwnn.symbolic.baselines.autopilots import ismc_baseline
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.plants.families import get_family
from srwnn.symbolic.plants.library import get_plant
from srwnn.symbolic.scenarios.catalog import get_scenario

FAMILY = get_family("sway-yaw-perturbed", 2, 0)
SC = dataclasses.replace(get_scenario("zigzag"), horizon=40.0)
DESIGN = paper_design().replace(plant=get_plant("sway-yaw"), k1=1.0, k2=1.0)
MEAS = family_measurement(FAMILY)


def test_kernel_metrics_equal_the_comparison_metrics():
    runs = run_design(DESIGN, FAMILY, SC, [3], MEAS)
    d = on_family(DESIGN, FAMILY)
    for i in range(FAMILY.size):
        res = simulate(d, SC, seed=3, measurement=MEAS, noise=member_noise(FAMILY, i),
                       x0=FAMILY.member_state(i))
        want = run_metrics(res.t, res.E1, res.delta, res.saturated, settling_time(SC))
        for k in ("rms_deg", "max_deg", "rudder_tv_deg", "saturated_fraction"):
            assert runs[i][k] == pytest.approx(want[k], rel=1e-9, abs=1e-12)


def test_baselines_run_on_every_member_with_the_nominal_rule():
    b = ismc_baseline(DESIGN)
    runs = run_baseline(b, FAMILY, SC, MEAS)
    assert len(runs) == FAMILY.size and all(r is not None for r in runs)
    # member 1 by the baseline's own loop: the same figures
    plant = family_plant(FAMILY, DESIGN.plant)
    one = dataclasses.replace(b, plant=plant)
    z0 = baseline_start(one, SC, measurement=MEAS, x0=FAMILY.member_state(1),
                        noise=member_noise(FAMILY, 1))
    n = SC.n_samples(b.T)
    _, LOG = baseline_sample_function(one, SC, MEAS).mapaccum("r", n)(
        z0, (np.arange(n) * b.T)[None, :])
    LOG = np.asarray(LOG)
    k = settle_index(SC, b.T)
    e = np.abs(np.angle(np.exp(1j * LOG[4, k:])))
    assert runs[1]["rms_deg"] == pytest.approx(math.degrees(np.sqrt(np.mean(e**2))))


def test_quantile_and_summary_count_diverged_runs_as_infinite():
    assert quantile(np.array([1.0, 2.0, 3.0, math.inf]), 50) == 2.5
    assert quantile(np.array([1.0, 2.0, math.inf, math.inf]), 90) == math.inf
    s = summarise([{"rms_deg": 1.0, "max_deg": 2.0, "rudder_tv_deg": 3.0,
                    "saturated_fraction": 0.1}, None])
    assert s["n_diverged"] == 1 and s["rms_deg_worst_decile"] == math.inf


def test_family_rows_and_goal():
    rows = family_rows(DESIGN, FAMILY, [SC], [0], MEAS, which=["srwnn", "backstepping",
                                                              "ismc"])
    keys = {(r["controller"], r["scenario"]) for r in rows}
    assert ("srwnn", "all") in keys and ("ismc", SC.name) in keys
    for r in rows:
        assert r["family_seed"] == 0 and r["family_size"] == 2 and r["n_runs"] == 2
    g = ratio_goal(rows)
    assert set(g) >= {"median_rms_ratio", "worst_decile_ratio", "rudder_tv_ratio",
                      "network_contributes", "met"}
    with pytest.raises(ValueError, match="drawn around"):
        family_rows(paper_design(), FAMILY, [SC], [0], MEAS)


def test_goal_logic_on_stated_rows():
    def row(c, rms, p90, tv, div=0):
        return {"controller": c, "scenario": "all", "rms_deg": rms,
                "rms_deg_worst_decile": p90, "rudder_tv_deg": tv, "n_diverged": div}
    good = [row("srwnn", 0.7, 1.0, 140), row("ismc", 1.0, 1.0, 100),
            row("backstepping", 0.9, 2, 100)]
    assert ratio_goal(good)["met"]
    assert not ratio_goal([*good[:1], row("ismc", 1.0, 0.9, 100), good[2]])["met"]
    assert not ratio_goal([row("srwnn", 0.7, 1.0, 151), *good[1:]])["met"]
    assert not ratio_goal([good[0], good[1], row("backstepping", 0.6, 2, 100)])["met"]
    # worse by a hair (0.1 %) is not a contribution
    hair = ratio_goal([good[0], good[1], row("backstepping", 0.7007, 2, 100)])
    assert hair["ablation_worse"] and not hair["network_contributes"] and not hair["met"]
    assert not ratio_goal([row("srwnn", 0.7, 1.0, 140, 1), *good[1:]])["met"]


def test_exact_measurement_is_accepted():
    runs = run_design(DESIGN, None, SC, [0], Measurement())
    assert len(runs) == 1 and runs[0]["rms_deg"] > 0
