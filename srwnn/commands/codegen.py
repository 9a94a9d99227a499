"""`srwnn codegen`: write the generated C controller package."""

from __future__ import annotations

import argparse
import json

HELP = "write the generated C controller package"
DESCRIPTION = """\
Write a self-contained C99 package of the SRWNN adaptive backstepping controller, generated
by CasADi from the same graphs srwnn simulates and verifies (common subexpressions
eliminated, double precision, no malloc, no CasADi runtime):

  srwnn_controller.c/.h  srwnn_step (x, reference, A_hat, mem, theta_u_hat -> rudder delta
                         and the next A_hat, mem, theta_u_hat), srwnn_sample (controller plus
                         RK4 plant over one period), srwnn_rollout, srwnn_rollout_batch
  example_main.c         runs the paper scenario and prints {"mse": ...}; the same number
                         as `srwnn simulate --json` with the same --seed
  Makefile, README.md    build rules; the C API (argument order, sizes, units, rudder sign)
  srwnn_manifest.json    what was generated (sizes, params, source hash)

A non-empty DIR that srwnn did not write (no srwnn_manifest.json), or one where a generated
file was edited since, is refused unless --force; srwnn's own package is regenerated.

example:
  srwnn codegen --out c/ && make -C c && ./c/example_main

--json prints {"out": DIR, "files": [...], "source_sha256": ..., "sizes": {...}}.
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--out", required=True, metavar="DIR", help="target directory")
    parser.add_argument("--wavelets", type=int, default=1, metavar="N",
                        help="number of wavelets N_w (default 1, Table 1)")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the initial weights example_main starts from (default 0)")
    parser.add_argument("--gradient", choices=("truncated", "recurrent"), default="truncated",
                        help="dOmega_hat/dA_hat as the paper (truncated) or RTRL (recurrent)")
    parser.add_argument("--no-disturbance", action="store_true",
                        help="simulate without the paper's d_r = r sin(5 t)")
    parser.add_argument("--force", action="store_true",
                        help="write into a non-empty directory srwnn did not write")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def run(args: argparse.Namespace) -> int:
    """Generate the package; print what was written."""
    from srwnn.numeric.codegen import generate_c_package
    from srwnn.symbolic.params import ControllerParams
    from srwnn.symbolic.scenarios import paper_scenario

    params = ControllerParams(n_wavelets=args.wavelets, gradient=args.gradient)
    pkg = generate_c_package(
        args.out, params, paper_scenario(not args.no_disturbance), seed=args.seed,
        force=args.force,
    )
    if args.json:
        print(json.dumps({
            "out": str(pkg.directory), "files": [p.name for p in pkg.files],
            "source_sha256": pkg.source_hash, "sizes": pkg.sizes,
        }))
    else:
        for path in pkg.files:
            print(path)
    return 0
