"""`srwnn codegen`: write the generated C controller package."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from srwnn.numeric.codegen.input_range import INPUT_MAX, check_input_max
from srwnn.numeric.codegen.package import check_output_dir, check_seed, generate_c_package
from srwnn.options import (
    add_design_arguments,
    check_period,
    design_from_args,
    out_folder,
    require_finite_run,
    scenario_from_args,
)
from srwnn.symbolic.scenarios.catalog import SCENARIOS

HELP = "write the generated C controller package"
DESCRIPTION = """\
Write a self-contained C99 package of the design's adaptive backstepping controller (the
paper's SRWNN by default; --design FILE for your own), generated
by CasADi from the same graphs srwnn simulates and verifies (common subexpressions
eliminated, double precision, no malloc, no CasADi runtime):

  srwnn_controller.c/.h  srwnn_step (x, reference, A_hat, mem, theta_u_hat -> rudder delta
                         and the next A_hat, mem, theta_u_hat), srwnn_sample (controller plus
                         RK4 plant over one period), srwnn_rollout, srwnn_rollout_batch
  example_main.c         runs the scenario (--scenario, the paper's by default) and prints
                         {"mse": ...}; the same number as `srwnn simulate --json` with the
                         same --scenario and --seed
  Makefile, README.md    build rules; the C API (argument order, sizes, units, rudder sign)
  srwnn_manifest.json    what was generated (sizes, params, source hash, the serialized
                         step and sample Functions and the serialized design), the design
                         ("design": {"fingerprint", "name"}) and its certificate:
                         design.describe(), the CasADi graph hash, the rounding-error bound
                         and measured error, the checks' results, the Theorem 1 verdict and
                         the robust modification's ultimate bound (`srwnn check-package DIR`
                         re-derives all of it)

srwnn_step refuses (status 3, rudder amidships, state held) any input entry outside
|v| <= --input-max (default 1e6), and NaN or Inf (status 1); a state output outside it gives
status 4, a non-finite one 2. The header refuses -ffast-math builds (#error).

--precision single writes float C (float literals, expf/fminf..., clean under
-Wdouble-promotion); --target cortex-m4 adds `make cortex-m4`/`size`/`qemu` (arm-none-eabi-gcc
-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2, QEMU MPS2 AN386) and records size,
stack and flops in the manifest and README. The certificate costs about 20 s (the checks);
--no-certificate skips it (check-package then fails: nothing to check against).

A non-empty DIR that srwnn did not write (no srwnn_manifest.json), or one where a generated
file was edited since, is refused unless --force; srwnn's own package is regenerated.

examples:
  srwnn codegen --out c/ && make -C c && ./c/example_main
  srwnn codegen --out c4/ --wavelets 4 --k2 0.6 --delta-max 25deg
  srwnn codegen --precision single --target cortex-m4 --out m4/ && make -C m4 all cortex-m4
  srwnn codegen --k1 5 --k2 2 --lambda1 0 --lambda2 0 --certify 0.2,0.05,0.02 --out c/
  srwnn codegen --design chain.toml --scenario zigzag --out c/   a strict-feedback design

--certify P0,P1,P2 records the sampled certificate (`srwnn certify`: reference class, E1_max,
E2_max, weight set, precision, method, claim) under certificate.sampled; check-package proves
it again.

--json prints {"design": {"fingerprint", "name"}, "manifest_design" (the manifest's own
"design" object), "out": DIR, "files": [...], "source_sha256": ..., "sizes": {...},
"precision", "target", "target_figures" (size, stack, flops), "rounding_bound" and
"measured_error" (max per output)}.
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--out", required=True, metavar="DIR", type=out_folder,
                        help="target directory")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the initial weights example_main starts from (default 0)")
    parser.add_argument("--scenario", default="paper",
                        metavar="{" + ",".join(SCENARIOS) + "}",
                        help="the scenario of srwnn_sample, example_main and the closed-loop "
                             "check before writing (default paper; a strict-feedback design "
                             "takes its reference y_d from it)")
    parser.add_argument("--no-disturbance", action="store_true",
                        help="simulate without the scenario's disturbance (the paper's "
                             "d_r = r sin(5 t))")
    parser.add_argument("--force", action="store_true",
                        help="write into a non-empty directory srwnn did not write")
    parser.add_argument("--precision", choices=("double", "single"), default="double",
                        help="arithmetic of the C (default double)")
    parser.add_argument("--target", choices=("cortex-m4",), default=None,
                        help="add the Cortex-M4F build, its size/stack figures and QEMU run")
    parser.add_argument("--input-max", type=float, default=None, metavar="X",
                        help="input range of srwnn_step: every input and state entry within "
                             "+-X (default 1e6; docs/c-controller.md)")
    parser.add_argument("--no-certificate", action="store_true",
                        help="skip the rounding bound, checks and verdict in the manifest")
    parser.add_argument("--certify", default=None, metavar="P0,P1,P2",
                        help="also prove the sampled certificate (srwnn certify) over this "
                        "reference class and record it in the manifest")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    add_design_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Generate the package; print what was written."""
    # the bad-input checks of generate_c_package, before the certificate's 20 s of work
    try:
        check_seed(args.seed)
    except ValueError as exc:
        raise ValueError(f"--seed: {exc}") from None
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"--out {out}: exists and is not a folder")
    check_output_dir(out, args.force)
    try:
        input_max = check_input_max(INPUT_MAX if args.input_max is None else args.input_max,
                                    args.precision)
    except ValueError as exc:
        raise ValueError(f"--input-max: {exc}") from None
    design = design_from_args(args)
    scenario = scenario_from_args(args)
    check_period(design, scenario)
    require_finite_run(design, scenario, args.seed, "package")
    cert = None
    if not args.no_certificate:
        from srwnn.verification.certificates.package import certificate

        cert = certificate(design, args.precision, scenario, input_max=input_max)
        if args.certify is not None:
            from srwnn.verification.certificates.manifest_entry import sampled_entry

            cert["sampled"] = sampled_entry(design, args.certify, args.precision)
    elif args.certify is not None:
        raise ValueError("--certify needs the manifest's certificate (drop --no-certificate)")
    pkg = generate_c_package(
        design, args.out, scenario, seed=args.seed, force=args.force,
        precision=args.precision, target=args.target, certificate=cert, input_max=input_max,
    )
    if args.json:
        man = json.loads((pkg.directory / "srwnn_manifest.json").read_text())
        print(json.dumps({
            "design": design.identity(), "manifest_design": man.get("design"),
            "out": str(pkg.directory), "files": [p.name for p in pkg.files],
            "source_sha256": pkg.source_hash, "sizes": pkg.sizes,
            "precision": args.precision, "target": args.target,
            "target_figures": man.get("target_figures"),
            "rounding_bound": (cert or {}).get("rounding", {}).get("max_per_output"),
            "measured_error": {k: max(v, default=0.0) for k, v in
                               (cert or {}).get("measured_error", {}).items()} or None,
            "sampled_certificate": (cert or {}).get("sampled"),
        }))
    else:
        for path in pkg.files:
            print(path)
    return 0
