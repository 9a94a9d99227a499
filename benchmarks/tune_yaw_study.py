"""The tuning study of docs/tuning.md: `srwnn tune` on the yaw plant, paper scenario.

Runs the search twice with the same seed (1 and 2 local workers), checks that both give the
same design, and prints one JSON object: the tuned design's identity (as `srwnn tune` reports
it), budget, wall time and workers of each run, the training and held-out figures of the
tuned design against Table 1's.

usage: python benchmarks/tune_yaw_study.py OUT_DIR [--budget N] [--seed K]
"""

import argparse
import contextlib
import io
import json
import sys
import time
from pathlib import Path

from srwnn.cli import main as srwnn
from srwnn.numeric.files import json_text


def run(out: Path, workers: int, budget: int, seed: int) -> dict:
    args = ["tune", "--budget", str(budget), "--seed", str(seed), "--train-seeds", "32",
            "--holdout-seeds", "200", "--workers", str(workers), "--out", str(out),
            "--force", "--json", "--no-progress"]
    buf = io.StringIO()
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(buf):
        rc = srwnn(args)
    res = json.loads(buf.getvalue())
    res["exit_status"], res["wall_s"] = rc, time.perf_counter() - t0
    return res


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("out", type=Path)
    p.add_argument("--budget", type=int, default=400)
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args()
    runs = {w: run(a.out / f"workers{w}", w, a.budget, a.seed) for w in (1, 2)}
    one, two = runs[1], runs[2]
    summary = {
        "design": two.get("design"),
        "runs": [{k: r[k] for k in ("workers", "budget", "evaluations", "seconds", "wall_s",
                                    "status", "exit_status")} for r in runs.values()],
        "same_design": one["gains"] == two["gains"],
        "gains": two["gains"], "at_bound": two["at_bound"], "objective": two["objective"],
        "training": two["training"], "held_out": two["held_out"],
        "verification": two.get("verification"), "feasibility": two["feasibility"],
    }
    sys.stdout.write(json_text(summary))
    return 0 if summary["same_design"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
