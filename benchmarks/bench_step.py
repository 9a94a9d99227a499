"""Time the compiled controller step by N_w against the floor and CasADi; print JSON.

Usage: python benchmarks/bench_step.py [--quick]

Keys: design (the paper design's identity), step_ns and compile_s / codegen_s by N_w, floor_ns
(the packaged numeric/codegen/csrc/floor_step_nw1.c through the same C loop), casadi_call_ns,
casadi_buffer_ns, step_exponent(_large), floor_rel_error, ratios, targets, step_instructions
(callgrind's instructions per N_w = 1 step and per floor step: stable where the timings move).
Medians of 5 timings (3 with --quick).
"""

from __future__ import annotations

import argparse
import sys

from srwnn.numeric.bench.measure import WAVELETS, run_benchmarks
from srwnn.numeric.files import json_text
from srwnn.symbolic.design import paper_design

KEYS = ("design", "step_ns", "floor_ns", "casadi_call_ns", "casadi_buffer_ns", "compile_s",
        "codegen_s", "step_exponent", "step_exponent_large", "floor_rel_error",
        "step_instructions")


def main() -> int:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="N_w = 1, 2, 4 and 3 repeats")
    args = ap.parse_args()
    res = run_benchmarks((1, 2, 4) if args.quick else WAVELETS, design=paper_design(),
                         repeats=3 if args.quick else 5, monte_carlo=0, python_control=False,
                         log=lambda m: print(m, file=sys.stderr))
    out = {k: res[k] for k in KEYS}
    out["ratios"] = {k: res["ratios"][k] for k in ("step_over_floor", "casadi_call_over_step")}
    out["targets"] = {k: res["targets"][k] for k in (
        "step_within_1.5x_floor", "step_within_1.3x_floor", "step_1000x_casadi_call",
        "step_linear_in_nw", "compile_nw64_within_10s")}
    sys.stdout.write(json_text(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
