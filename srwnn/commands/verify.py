"""`srwnn verify`: run every verification check."""

from __future__ import annotations

import argparse
import json

HELP = "run every verification check"
DESCRIPTION = """\
Run every verification of the design and print one line per check: its verdict and its
headline figure. The checks are exact sympy proofs (every A_tilde term of V3_dot cancels for
N_w = 1, 2 and both gradient modes; the V3_dot bound; Theorem 1 holds for beta = 0; for
beta > 0 its inequality fails and at most uniform ultimate boundedness is left, while
delta_u_hat stays bounded), the rejection of three deliberately wrong
designs, the adaptation laws derived from V3 against eqs. (25)-(26), the gradient oracles
(sympy SRWNN, finite differences), the arb interval certificates of the V3_dot bound and the
attribution of the terms a real run adds. Exit status 0 only when every check passes, 1
otherwise.

examples:
  srwnn verify
  srwnn verify --json --beta 0

JSON: {"passed": bool, "checks": [{"name", "passed", "figure", "detail"}, ...]}
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--beta", type=float, default=None,
                        help="boundary-layer width beta (default 0.7, Table 1)")
    parser.add_argument("--modification", default=None,
                        choices=("none", "sigma", "e", "projection", "deadzone"),
                        help="also check the robust modification's ultimate bound (the other "
                        "checks are of the laws solved from V3 it is added to)")
    parser.add_argument("--quick", action="store_true",
                        help="fewer oracle points and shallower certificates")


def run(args: argparse.Namespace) -> int:
    """Run the checks, print them; return 0 if all pass, else 1."""
    from srwnn.symbolic.params import ControllerParams
    from srwnn.verification.checks import all_passed, run_checks

    params = ControllerParams() if args.beta is None else ControllerParams(beta=args.beta)
    results = run_checks(params, quick=args.quick)
    if args.modification is not None:  # issue 9 (verification/ultimate_bound.py)
        from srwnn.verification.ultimate_bound import ultimate_bound_checks

        results += ultimate_bound_checks(params.replace(modification=args.modification),
                                         quick=args.quick)
    ok = all_passed(results)
    if args.json:
        print(json.dumps({"passed": ok, "checks": [r.to_dict() for r in results]}, indent=1))
    else:
        width = max(len(r.name) for r in results)
        print(f"{'check':<{width}}  verdict  figure")
        for r in results:
            print(f"{r.name:<{width}}  {'PASS' if r.passed else 'FAIL':<7}  {r.figure}")
        print(f"{sum(r.passed for r in results)}/{len(results)} checks passed")
    return 0 if ok else 1
