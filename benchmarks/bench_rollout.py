"""Time the compiled paper-scenario rollout, python-control on the same loop, and a Monte Carlo.

Usage: python benchmarks/bench_rollout.py [--quick] [--monte-carlo N]

Keys: design (the paper design's identity), rollout_s (600 samples, 10 RK4 substeps each),
python_control_s (control.input_output_response on
srwnn.numeric.simulate.control_systems.sampled_loop_nlsys), monte_carlo_s for monte_carlo_n
rollouts on monte_carlo_threads (2) threads, ratios, targets.
"""

from __future__ import annotations

import argparse
import sys

from srwnn.numeric.bench.measure import run_benchmarks
from srwnn.numeric.files import json_text
from srwnn.symbolic.design import paper_design


def main() -> int:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 repeats, 200 Monte Carlo rollouts")
    ap.add_argument("--monte-carlo", type=int, default=None, metavar="N",
                    help="rollouts of the Monte Carlo timing (default 10000)")
    args = ap.parse_args()
    mc = args.monte_carlo if args.monte_carlo is not None else (200 if args.quick else 10_000)
    res = run_benchmarks((1,), design=paper_design(), repeats=3 if args.quick else 5,
                         step_iters=10_000,
                         monte_carlo=mc, log=lambda m: print(m, file=sys.stderr))
    out = {k: res[k] for k in ("design", "rollout_s", "python_control_s", "monte_carlo_s",
                               "monte_carlo_n", "monte_carlo_threads")}
    out["ratios"] = {"python_control_over_rollout": res["ratios"]["python_control_over_rollout"]}
    out["targets"] = {k: res["targets"][k] for k in ("rollout_200x_python_control",
                                                      "monte_carlo_10k_within_10s")}
    sys.stdout.write(json_text(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
