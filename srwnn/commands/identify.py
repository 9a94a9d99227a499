"""`srwnn identify`: a nominal yaw model from data (Nomoto K, T and a nonlinear term)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from srwnn.numeric.files import folder_lock, json_text, refuse_overwrite, write_json
from srwnn.options import add_design_arguments, design_from_args, out_folder

HELP = "fit Nomoto's K, T (and a nonlinear yaw-rate term) from a manoeuvre or a CSV"
DESCRIPTION = """\
Fit Nomoto's first-order model with a nonlinear yaw-rate term and a bias,
T r_dot + r + n(r) = K delta + c (n(r) = n3 r^3, Norrbin's, or n2 r|r|, the cross-flow
drag; --nonlinear), by least squares (SciPy): an equation-error start, then the error of
the model's --window-sample-ahead prediction of r from each window's logged start (multiple
shooting: a directionally unstable vehicle, T < 0, does not run away from the data).

The data: a simulated rudder zigzag on the design's plant (--plant; --manoeuvre zigzag:
rudder +-RUDDER deg reversed each time the heading passes +-SWITCH deg, sampled at the
design's period; the logged rudder is the command, so the actuator's lag is in the fit),
optionally with heading-rate noise (--sensor-noise), or a logged CSV (--csv FILE: header
naming time, heading, yaw_rate, rudder (or t, psi, r, delta); rad, or deg with --degrees).

Reported beside the fit: its residual (prediction and equation error, rad/s) and R^2, the
plant's own first-order Nomoto figures (K = G(0), T = -G'(0)/G(0) of the linearisation at
its start state, the first-moment match of Nomoto's second-order model) and the nominal
model the design is told now, and Omega's RMS along the zigzag reference scenario with the
old and the identified nominal model (what the network is left to observe).

--out DIR writes design.toml (the design with a [nominal] table: every subcommand loads it
with --design, `srwnn design --help`; an [identify] table records the fit, loaders ignore
it) and identify.json; existing files are refused unless --force. --json prints one
object: design, identified_design ({"fingerprint", "name"}), data, fit, model_figures,
nominal_before, omega_rms.

examples:
  srwnn identify --plant 6dof --manoeuvre zigzag --json
  srwnn identify --plant sway-yaw --nonlinear quadratic --out ident/
  srwnn identify --plant 6dof --csv log.csv --degrees --out ident/
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--manoeuvre", default="zigzag", choices=("zigzag",),
                        help="the simulated manoeuvre (default zigzag: the rudder zigzag test)")
    parser.add_argument("--csv", type=Path, default=None, metavar="FILE",
                        help="fit a logged CSV instead (time, heading, yaw_rate, rudder)")
    parser.add_argument("--degrees", action="store_true",
                        help="the CSV's angles are in degrees (default rad)")
    parser.add_argument("--rudder-deg", type=float, default=10.0, metavar="DEG",
                        help="zigzag rudder angle (default 10)")
    parser.add_argument("--switch-deg", type=float, default=10.0, metavar="DEG",
                        help="zigzag heading threshold (default 10)")
    parser.add_argument("--horizon", type=float, default=200.0, metavar="S",
                        help="zigzag duration (default 200 s)")
    parser.add_argument("--sensor-noise", type=float, default=0.0, metavar="RAD_S",
                        help="heading-rate noise on the simulated log (default 0)")
    parser.add_argument("--nonlinear", default="cubic", choices=("cubic", "quadratic", "none"),
                        help="the nonlinear yaw-rate term: n3 r^3 (default), n2 r|r| or none")
    parser.add_argument("--window", type=int, default=20, metavar="N",
                        help="samples per prediction window (default 20)")
    parser.add_argument("--out", type=out_folder, default=None, help="folder for the files")
    parser.add_argument("--force", action="store_true", help="overwrite files in --out")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    add_design_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Identify, report, write."""
    from srwnn.numeric.identify.data import read_csv, zigzag_data
    from srwnn.numeric.identify.fit import fit_nomoto, linear_nomoto, nominal_nomoto
    from srwnn.numeric.identify.residual import omega_rms
    from srwnn.numeric.simulate.measurement import Measurement
    from srwnn.numeric.tuning.files import write_design
    from srwnn.symbolic.plants.nominal import with_nominal

    design = design_from_args(args)
    try:
        meas = Measurement(noise_r=args.sensor_noise)
    except ValueError as exc:
        raise ValueError(f"--sensor-noise: {exc}") from None
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        for name in ("design.toml", "identify.json"):
            refuse_overwrite(args.out / name, args.force, hint="--force")
    if args.csv is not None:
        data = read_csv(args.csv, degrees=args.degrees)
    else:
        try:
            data = zigzag_data(design.plant, T=design.params.T, rudder_deg=args.rudder_deg,
                               switch_deg=args.switch_deg, horizon=args.horizon,
                               measurement=meas)
        except ValueError as exc:
            raise ValueError(f"--rudder-deg/--switch-deg/--horizon: {exc}") from None
    try:
        fit = fit_nomoto(data, nonlinear=args.nonlinear, window=args.window)
    except ValueError as exc:
        raise ValueError(f"--window: {exc}") from None
    out: dict[str, object] = {"design": design.identity(), "data": {
        "source": data.source, "samples": int(data.t.size), "duration_s": float(
            data.t[-1] - data.t[0])}, "fit": fit.to_dict()}
    try:
        out["model_figures"] = linear_nomoto(design.plant)
    except (ValueError, IndexError, ArithmeticError) as exc:  # a plant without a linear yaw
        out["model_figures"] = {"unavailable": str(exc)}
    out["nominal_before"] = nominal_nomoto(design.plant)
    model = fit.model
    if model is None:
        out["identified_design"] = None
        out["omega_rms"] = None
    else:
        ident = design.replace(plant=with_nominal(design.plant, model),
                               name=f"{design.name} (identified nominal)")
        out["identified_design"] = ident.identity()
        out["omega_rms"] = {"before": omega_rms(design), "identified": omega_rms(ident),
                            "scenario": "zigzag (reference), seed 0"}
    if args.out is not None:
        with folder_lock(args.out):
            if model is not None:
                write_design(args.out / "design.toml", ident,
                             {"source": data.source, **{k: v for k, v in fit.to_dict().items()
                                                        if k not in ("source", "reason")}},
                             header="srwnn design file written by `srwnn identify`",
                             overwrite=args.force, record="identify")
            write_json(args.out / "identify.json", out, overwrite=args.force)
    if args.json:
        sys.stdout.write(json_text(out, indent=None))
    else:
        f = fit
        print(f"{data.source}: {data.t.size} samples")
        print(f"fit ({f.nonlinear}): K = {f.K:.4g} 1/s, T = {f.T:.4g} s, n2 = {f.n2:.4g}, "
              f"n3 = {f.n3:.4g}, bias = {f.bias:.3g} rad/s; residual {f.residual_rms:.3g} "
              f"rad/s ({f.window}-sample prediction), R^2 = {f.r2:.4f}")
        mf = out["model_figures"]
        if "K" in mf:
            print(f"the plant's linearisation: K = {mf['K']:.4g}, T = {mf['T']:.4g} s "
                  f"({mf['unstable_poles']} unstable pole(s))")
        nb = out["nominal_before"]
        print(f"the design's nominal model: K = {nb['K']:.4g}, T = {nb['T']:.4g} s")
        if model is None:
            print(f"not written: {f.reason}")
        else:
            om = out["omega_rms"]
            print(f"Omega RMS on the zigzag reference: {om['before']:.4g} rad/s^2 with the "
                  f"design's nominal, {om['identified']:.4g} with the identified one")
    sys.stdout.flush()
    return 0
