"""`srwnn reproduce`: the main job."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HELP = "the main job: derive, verify, simulate both scenarios, Monte Carlo, figures, report"
DESCRIPTION = """\
Reproduce Section IV of the paper and write DIR/report.md: build the controller (derive),
run the exact proofs and checks (verify), simulate the paper scenario with and without the
disturbance d_r = r sin(5 t), run Table 1 as a Monte Carlo over seeds of the initial weights
(median and 5-95 % band beside the paper's 0.0071 / 0.0079), sweep lambda1, the rudder
limit's unit (0.5 rad, 0.5 deg, none) and the plant split, check Lyapunov's V3 along
trajectories of the matched case, and draw Figs. 4-7 (eight panels), delta_u_hat(t) and
V3(t). About 20 s on two free cores (the sweep is most of it).

example:
  srwnn reproduce --out results/

DIR also gets summary.json (every figure of the report; keys: table1 {with, without}:
median, p05, p95, n, diverged, seed0, paper; sweep (bands over all seeds, a diverged seed
counted as an infinite MSE); ideal (the ideal-controller floor against T); physics (peak
reference yaw rate, cross-flow drag there, rudder authority B delta_max); theorem1;
trajectory {case_a, case_b, case_c}; verification (name, passed, figure, source); failed;
timings), run_with.csv, run_without.csv, montecarlo_with.json, montecarlo_without.json and
the PNG files.

A non-empty DIR that srwnn reproduce did not write is refused (exit 2) unless --force; its own
output (marked by .srwnn-reproduce) is refreshed. Exit status 1 if a check ran and failed
(the report is written first and says which).
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--out", type=Path, default=Path("results"), help="output folder")
    parser.add_argument("--force", action="store_true",
                        help="write into a non-empty folder not written by srwnn reproduce")
    parser.add_argument("--seeds", type=int, default=100,
                        help="seeds of the Table 1 Monte Carlo (default 100)")
    parser.add_argument("--sweep-seeds", type=int, default=50,
                        help="seeds per point of the sensitivity sweep (default 50)")
    parser.add_argument("--quick", action="store_true",
                        help="short verification horizons (a smoke run, not the report)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def run(args: argparse.Namespace) -> int:
    """Run the reproduction; exit 1 if any check that ran failed."""
    from srwnn.report import reproduce

    summary = reproduce(
        args.out, seeds=args.seeds, sweep_seeds=args.sweep_seeds, quick=args.quick,
        force=args.force, progress=sys.stderr.isatty(),
        log=lambda msg: print(f"srwnn reproduce: {msg}", file=sys.stderr),
    )
    t1 = summary["table1"]
    if args.json:
        print(json.dumps({"table1": t1, "failed": summary["failed"],
                          "report": str(Path(args.out) / "report.md")}, default=str))
    else:
        for key in ("with", "without"):
            r = t1[key]
            print(f"MSE(E1) {key} disturbance: median {r['median']:.4g} "
                  f"[{r['p05']:.4g}, {r['p95']:.4g}] over {r['n']} seeds (paper {r['paper']})")
        print(f"report: {Path(args.out) / 'report.md'}")
    if summary["failed"]:
        print("srwnn reproduce: failed checks: " + "; ".join(summary["failed"]),
              file=sys.stderr)
        return 1
    return 0
