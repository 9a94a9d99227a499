"""`srwnn export-fmu`: write an FMI co-simulation FMU of the controller or of the closed loop."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from srwnn.options import (
    add_design_arguments,
    check_period,
    design_from_args,
    require_finite_run,
    scenario_from_args,
)

HELP = "write an FMI 2.0/3.0 co-simulation FMU of the controller (or of the closed loop)"
DESCRIPTION = """\
Write FILE.fmu, an FMI co-simulation FMU (Simulink, Dymola, OpenModelica, FMPy) of the
generated C controller step (the same srwnn_step as `srwnn codegen`, double precision),
FMI 2.0 by default, FMI 3.0 with --fmi 3:

  inputs      psi, r, psi_d, psi_d_dot, psi_d_ddot (rad, rad/s, rad/s2) at t_n
  output      delta (rad): the rudder command of t_n, to hold over [t_n, t_n + T]; it
              depends on the inputs of the same communication point (direct feedthrough)
  parameters  k1, k2, lambda1, lambda2, beta, delta_max, T: compiled into the certified
              step, shown for reference (another value is refused with the command that
              exports it); A0[...]: the initial weights, start values drawn from --seed
  states      A_hat[...], mem[...], theta_u_hat[...] (local variables)
  step        one communication step is one sample: the step size must be T
  files       modelDescription.xml, binaries/linux64/*.so (FMI 3.0: x86_64-linux; built
              here with the system C compiler), sources/ (a source FMU: fmi2_srwnn.c or
              fmi3_srwnn.c, srwnn_fmu_core.h, srwnn_controller.c/.h, the FMI headers;
              FMI 3.0 adds buildDescription.xml), resources/srwnn_fmu.json (the design's
              fingerprint, its description, A0, source hashes and the certificate of
              `srwnn codegen`)

--closed-loop writes the sampled closed loop with the design's plant instead (srwnn_sample:
controller plus RK4 plant, the scenario's reference and disturbance): no inputs; outputs the
plant state and the sample's log (psi_d, delta, E1, E2, Omega, Omega_hat, ...); parameters
add the initial plant state (psi_0, r_0).

A non-finite input, parameter or state makes the step return fmi2Error with a logged
message naming the entry; no rudder command is given after that. The step allocates
nothing. FMI 3.0 adds the independent variable `time`; no event mode, clocks or arrays. The
certificate costs about 20 s (the checks); --no-certificate skips it.

examples:
  srwnn export-fmu --out ctrl.fmu
  srwnn export-fmu --out loop.fmu --closed-loop --seed 3
  srwnn export-fmu --out ctrl3.fmu --fmi 3
  srwnn export-fmu --out c4.fmu --wavelets 4 --k2 0.6 --no-certificate

--json prints {"out", "kind", "fmi_version", "model_identifier", "guid", "entries",
"binary", "design": {"fingerprint", "name"}, "fingerprint_method", "certified"}.
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    from srwnn.symbolic.scenarios.catalog import SCENARIOS

    parser.add_argument("--out", required=True, type=Path, metavar="FILE",
                        help="the .fmu archive to write")
    parser.add_argument("--fmi", default="2", metavar="{2,3}",
                        help="FMI version: 2 (FMI 2.0, default) or 3 (FMI 3.0)")
    parser.add_argument("--closed-loop", action="store_true",
                        help="the sampled closed loop with the design's plant, not the "
                             "controller alone")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the initial weights A0 (start values; default 0)")
    parser.add_argument("--scenario", default="paper",
                        metavar="{" + ",".join(SCENARIOS) + "}",
                        help="the closed loop's reference, disturbance and horizon, and the "
                             "certificate's scenario (default paper)")
    parser.add_argument("--no-disturbance", action="store_true",
                        help="switch the scenario's disturbance off")
    parser.add_argument("--force", action="store_true", help="replace an existing FILE")
    parser.add_argument("--no-certificate", action="store_true",
                        help="skip the rounding bound, checks and verdict in the metadata")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    add_design_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Export the FMU; print what was written."""
    from srwnn.numeric.files import refuse_overwrite
    from srwnn.numeric.fmu.build import check_exportable, check_fmi_version, export_fmu

    try:
        fmi = check_fmi_version(args.fmi)
    except ValueError as exc:
        raise ValueError(f"--{exc}") from None
    if args.out.suffix != ".fmu":
        raise ValueError(f"--out must name a .fmu file, got {str(args.out)!r}")
    refuse_overwrite(args.out, args.force, hint="--force")  # before the certificate's 20 s
    if args.seed < 0:
        raise ValueError(f"--seed must be an integer >= 0, got {args.seed}")
    design = design_from_args(args)
    check_exportable(design)  # before the run and the certificate ask what it cannot carry
    scenario = scenario_from_args(args)
    check_period(design, scenario)
    require_finite_run(design, scenario, args.seed, "FMU")
    cert = None
    if not args.no_certificate:
        from srwnn.verification.certificates.package import certificate

        cert = certificate(design, "double", scenario)
    exp = export_fmu(design, args.out, scenario, kind="closed-loop" if args.closed_loop
                     else "controller", seed=args.seed, fmi=fmi, force=args.force,
                     certificate=cert)
    if args.json:
        print(json.dumps({
            "out": str(exp.path), "kind": exp.kind, "fmi_version": f"{exp.fmi}.0",
            "model_identifier": exp.model_identifier, "guid": exp.guid,
            "entries": list(exp.entries), "binary": exp.binary,
            "design": {"fingerprint": exp.fingerprint, "name": design.name},
            "fingerprint_method": exp.metadata["fingerprint_method"],
            "certified": cert is not None,
        }))
    else:
        print(exp.path)
        for name in exp.entries:
            print(f"  {name}")
    return 0
