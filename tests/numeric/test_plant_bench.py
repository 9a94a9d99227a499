"""The plant rollout benchmark's machinery on a short case (no timing assertions)."""

import dataclasses

from srwnn.numeric.bench.plants import plant_design, rollout_speed
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.scenarios.catalog import get_scenario


def test_rollout_speed_reports_both_backends_and_their_agreement() -> None:
    sc = dataclasses.replace(get_scenario("zigzag"), horizon=2.0)
    design = plant_design(paper_design(), "sway-yaw")
    out = rollout_speed(design, sc, repeats=1)
    assert out["n_samples"] == 20 and out["max_abs_difference"] < 1e-12
    assert out["compiled_s"] > 0 and out["casadi_s"] > 0
    assert set(out["goals"]) == {"realtime_4000x", "casadi_100x"}
    assert out["design"] == design.identity()  # the row names its design
