"""`srwnn reproduce`: the main job (parse, call :func:`srwnn.reproduction.run.reproduce`,
print)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from srwnn.cli_errors import CLIError
from srwnn.commands.simulate import check_seeds
from srwnn.numeric.files import json_text
from srwnn.options import add_design_arguments, check_period, design_from_args, out_folder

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

DIR also gets summary.json (every figure of the report; keys: design {fingerprint, name}
(as `srwnn design --show --json`), parts (plant, network, modification), params, table1
{with, without}: median, p05, p95, n, diverged, seed0, paper; sweep (bands over all seeds, a
diverged seed counted as an infinite MSE); ideal (the ideal-controller floor against T);
physics (peak reference yaw rate, cross-flow drag there, rudder authority B delta_max);
theorem1; trajectory (the matched-case traces); verification (name, passed, figure, detail,
source); skipped; failed; timings), run_with.csv, run_without.csv, montecarlo_with.json,
montecarlo_without.json and the PNG files.

Everything is of the design given: the paper's unless --design FILE or the design options
say otherwise; the checks are those of `srwnn verify` that apply to it (trajectory checks
included). The plant-split sweep and the REMUS diagnostics (ideal floor, rudder authority)
run on the REMUS yaw plant only; the robust-modification and 6-DOF sections on the paper's
SRWNN on that plant without a modification (the summary says why they were skipped).

A non-empty DIR that srwnn reproduce did not write is refused (exit 2) unless --force (which
needs an explicit --out); its own output (marked by .srwnn-reproduce) is refreshed. While it
runs, DIR holds a file INCOMPLETE, removed when everything is written: an interrupted run
leaves it (and no report.md or summary.json of an earlier run). Every file is written
atomically; summary.json is strict JSON (null for a missing or infinite figure). Exit status
1 if a check ran and failed (the report is written first and says which).
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--out", type=out_folder, default=None,
                        help="output folder (default results)")
    parser.add_argument("--force", action="store_true",
                        help="write into a non-empty folder not written by srwnn reproduce "
                             "(only with --out)")
    parser.add_argument("--seeds", type=int, default=100,
                        help="seeds of the Table 1 Monte Carlo (default 100)")
    parser.add_argument("--sweep-seeds", type=int, default=50,
                        help="seeds per point of the sensitivity sweep (default 50)")
    parser.add_argument("--compare-seeds", type=int, default=20, metavar="N",
                        help="seeds of the 6-DOF controller comparison (default 20)")
    parser.add_argument("--quick", action="store_true",
                        help="short verification horizons (a smoke run, not the report)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    add_design_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Run the reproduction; exit 1 if any check that ran failed."""
    from srwnn.reproduction.run import reproduce  # matplotlib, sympy: loaded by the run only

    if args.force and args.out is None:
        raise CLIError("--force needs an explicit --out (it allows writing into a foreign "
                       "folder)")
    out = Path("results") if args.out is None else args.out
    design = design_from_args(args)
    for opt, n in (("--seeds", args.seeds), ("--sweep-seeds", args.sweep_seeds),
                   ("--compare-seeds", args.compare_seeds)):
        check_seeds(n, design.approximator.n_A, opt)
    check_period(design, option="--period/--seeds", seeds=max(args.seeds, args.sweep_seeds))
    summary = reproduce(
        out, design, seeds=args.seeds, sweep_seeds=args.sweep_seeds, quick=args.quick,
        compare_seeds=args.compare_seeds, force=args.force, progress=sys.stderr.isatty(),
        log=lambda msg: print(f"srwnn reproduce: {msg}", file=sys.stderr),
    )
    t1 = summary["table1"]
    if args.json:
        sys.stdout.write(json_text({"design": summary["design"], "table1": t1,
                                    "failed": summary["failed"],
                                    "report": str(out / "report.md")}, indent=None))
    else:
        for key in ("with", "without"):
            r = t1[key]
            print(f"MSE(E1) {key} disturbance: median {r['median']:.4g} "
                  f"[{r['p05']:.4g}, {r['p95']:.4g}] over {r['n']} seeds (paper {r['paper']})")
        print(f"report: {out / 'report.md'}")
    if summary["failed"]:
        print("srwnn reproduce: failed checks: " + "; ".join(summary["failed"]),
              file=sys.stderr)
        return 1
    return 0
