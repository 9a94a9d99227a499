"""`srwnn verify`: run every verification check of the design."""

from __future__ import annotations

import argparse
import sys

from srwnn.numeric.files import json_text
from srwnn.options import add_design_arguments, check_period, design_from_args

HELP = "run every verification check of the design"
DESCRIPTION = """\
Run every check that applies to the design and print one line per check: its name, verdict and
headline figure ("—" where a check has no number). The checks: the design's own graphs
(plant, nominal model, network, controller sample) finite on its operating box; the exact
sympy proof that the A_tilde and theta_tilde terms of V3_dot are exactly the robust
modification's stated terms (zero without one: the paper's cancellation), for every
modification, with the gains and settings symbolic (for the SRWNN also at N_w = 1, 2 and both
gradient modes), bounded in wall-clock time and backed by a numeric evaluation that says when
it, not the proof, established the claim; that check rejecting deliberately wrong laws; the
laws derived from V3 against eqs. (25)-(26); the network oracles (the SRWNN against a sympy
SRWNN, finite differences); the sampled update A + T A_dot at T = 0.05 and 0.2 s. For the
paper's laws (no modification): the V3_dot bound and Theorem 1 (beta = 0 holds, beta > 0 gives
uniform ultimate boundedness only), the arb interval certificates, the attribution of the
terms a real run adds and Lyapunov's V3 along trajectories of the matched teacher case (cases
a-c). For a modification: its ultimate bound (with its side conditions proved against the
identity they serve) or the counterexample to one, and its typed operator. On a plant that
wraps the heading error: the short turn across +-pi and the wrapped error in the law and the
adaptation. Checks that do not apply to the design are listed as skipped, with the reason.
A non-finite figure is a failure. Exit status 0 only when every check passes, 1 otherwise.

examples:
  srwnn verify
  srwnn verify --quick --beta 0
  srwnn verify --json
  srwnn verify --quick --modification sigma --design examples/sway_yaw.toml

JSON: {"design": {"fingerprint", "name"}, "passed": bool, "checks": [{"name", "passed",
"figure" (number or null), "detail", "source" (module:function)}, ...],
"skipped": [{"name", "reason"}, ...]}
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--quick", action="store_true",
                        help="fewer oracle points, shallower certificates, shorter trajectories")
    add_design_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Run the checks, print them; return 0 if all pass, else 1."""
    from srwnn.verification.checks import all_passed, run_checks

    design = design_from_args(args)
    check_period(design)  # the sampled checks run the paper scenario: refused before work
    results = run_checks(design, quick=args.quick)
    ok = all_passed(results)
    if args.json:
        sys.stdout.write(json_text({"design": design.identity(), "passed": ok,
                                    "checks": [r.to_dict() for r in results],
                                    "skipped": [{"name": n, "reason": why}
                                                for n, why in results.skipped]}))
        return 0 if ok else 1
    width = max((len(r.name) for r in results), default=5)
    print(f"{'check':<{width}}  verdict  figure")
    for r in results:
        print(f"{r.name:<{width}}  {'PASS' if r.passed else 'FAIL':<7}  {r.figure_text()}")
    for name, why in results.skipped:
        print(f"skipped: {name} ({why})")
    print(f"{sum(r.passed for r in results)}/{len(results)} checks passed (design "
          f"{design.name!r}, fingerprint {design.fingerprint()[:12]})")
    return 0 if ok else 1
