"""`srwnn certify`: prove an invariant set of the sampled, saturated loop as generated."""

from __future__ import annotations

import argparse
import json
import math

from srwnn.options import add_design_arguments, design_from_args

HELP = "prove |E1| <= E1_max for the sampled C loop over a reference class; falsify it"
DESCRIPTION = """\
Prove an invariant set and an ultimate bound of the sampled closed loop exactly as generated:
the design's law graph (the builder of the C step, checked equal to it) with the rudder
saturated and held over T, the plant's exact ODE enclosed over each period (a Taylor model),
the weights in an invariant set of their sampled update (projection: its ball over a stated
horizon; sigma/e: the leakage's box; lambda1 = 0: the draw), and the rounding of the C step's
command in the chosen precision. Method: cell-mapping reachability on (E1, E2) with affine
arithmetic (verification/certificates/sampled.py). Then a Monte Carlo (10^4 runs) and CMA-ES
search the compiled loop for the worst |E1| (verification/certificates/falsify.py):
tightness = E1_max / worst observed.

The claim printed: every run that starts on the reference with initial weights in the draw's
set, for every reference in the class and every disturbance within the bound, has |E1| <=
E1_max at every sample from T_s = 0 on.

examples:
  srwnn certify --k1 5 --k2 2 --lambda1 0 --lambda2 0 --reference-bounds 0.2,0.05,0.02
  srwnn certify --modification projection --precision single --json
  srwnn certify --modification sigma --quick --no-falsify

JSON: {"design": {"fingerprint", "name", ...}, "sampled", "saturation", "precision",
"reference_bounds", "proved", "E1_max_deg", "E2_max_deg_s", "weights_max", "method",
"seconds", "worst_observed_deg", "tightness", "claim", "reason", "weight_set",
"falsification", ...}. Exit 0 when proved and not falsified, 1 otherwise.
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--reference-bounds", default="0.2,0.05,0.02", metavar="P0,P1,P2",
                        help="|psi_d| <= P0 rad, |psi_d_dot| <= P1 rad/s, |psi_d_ddot| <= P2 "
                        "rad/s^2 (default 0.2,0.05,0.02)")
    parser.add_argument("--precision", choices=("double", "single"), default="double",
                        help="the C's arithmetic whose rounding is folded in")
    parser.add_argument("--horizon", type=float, default=36000.0, metavar="S",
                        help="horizon of a weight set that needs one (projection), s")
    parser.add_argument("--runs", type=int, default=None,
                        help="Monte Carlo runs of the falsifier (default 10000; quick 1200)")
    parser.add_argument("--no-falsify", action="store_true", help="prove only")
    parser.add_argument("--quick", action="store_true", help="coarse grid, short search")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    add_design_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Certify, print the claim (or JSON); 0 if proved and not violated."""
    from srwnn.verification.certificates.certify import certify

    if args.runs is not None and not 1 <= args.runs <= 10 ** 6:
        raise ValueError(f"--runs must be in [1, 1000000], got {args.runs!r}")
    if not (math.isfinite(args.horizon) and 0 < args.horizon <= 1e9):
        raise ValueError(f"--horizon must be in (0, 1e9] s, got {args.horizon!r}")
    design = design_from_args(args)
    cert = certify(design, args.reference_bounds, precision=args.precision, quick=args.quick,
                   falsify_runs=0 if args.no_falsify else args.runs, horizon=args.horizon)
    out = cert.to_dict()
    violated = bool((cert.falsification or {}).get("violated"))
    if args.json:
        if out.get("falsification"):
            out["falsification"] = {k: v for k, v in out["falsification"].items()
                                    if k not in ("worst_run_E1", "worst_run_t",
                                                 "monte_carlo_envelope")}
        print(json.dumps(out, indent=1, allow_nan=False, default=float))
    else:
        print(cert.claim())
        for key in ("E1_max_deg", "E2_max_deg_s", "weights_max", "worst_observed_deg",
                    "tightness", "seconds"):
            v = out[key]
            print(f"  {key}: {'-' if v is None else f'{v:.4g}'}")
        print(f"  method: {out['method']}")
        if violated:
            print("  VIOLATED: the falsifier exceeded the bound (the certificate is wrong)")
    return 0 if cert.proved and not violated else 1
