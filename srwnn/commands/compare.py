"""`srwnn compare`: every controller on the same plant, manoeuvres and seeds."""

from __future__ import annotations

import argparse
import sys

from srwnn.family_options import add_family_arguments, family_from_args
from srwnn.numeric.compare.tables import (
    CONTROLLERS,
    RANDOM,
    check_seed_memory,
    compare_rows,
    input_map_rows,
    winner,
)
from srwnn.numeric.files import json_text, refuse_overwrite, write_json
from srwnn.options import add_design_arguments, check_period, design_from_args, out_folder
from srwnn.symbolic.laws.signals import measured_names
from srwnn.symbolic.networks.inputs import INPUT_MAPS, get_input_map, with_input_map
from srwnn.symbolic.scenarios.compare import find_scenario

HELP = "compare the SRWNN design with five baselines (PID, ISMC, no network, WNN, RBF)"
DESCRIPTION = """\
Run six controllers on the same plant, manoeuvre(s) and seeds and tabulate who tracks best:

  srwnn         the design (the paper's SRWNN adaptive backstepping design, Table 1 gains,
                untuned, unless the design options or --design FILE say otherwise)
  backstepping  the same law with Omega_hat = 0 and lambda1 = 0 (no network)
  wnn           the same law with the wavelet network without self-feedback (theta = 0)
  rbf           the same law with a Gaussian RBF network (5 x 5 centres over the input box)
  pid           PID heading autopilot with anti-windup, pole placement on Nomoto
  ismc          Fossen's integral sliding-mode heading autopilot on Nomoto

Baseline gains come from stated rules on the plant's nominal model linearised at r = 0
(T_n = -1/(dF_bar/dr), K = B_bar T_n) at the backstepping design's bandwidth
omega_n = sqrt(1 + K1 K2), zeta = 1 (docs/compare.md); nothing is tuned on the comparison.
The design options below (and --design FILE, --plant) change the design compared (and
through K1, K2 the baselines' bandwidth); without them every controller uses Table 1 on
the remus-yaw plant.

Manoeuvres: those of srwnn simulate --scenario, plus gentle-sine, gentle-steps and
gentle-turn (trackable within REMUS 100's rudder; the paper reference is not).

Metrics after the settling time (10 s, or a quarter of a shorter-than-40-s horizon): RMS and
max of the wrapped heading error (deg), IAE (deg s), rudder total variation (deg), saturated
fraction. Random-weight controllers (srwnn, wnn): median [5 %, 95 %] over the seeds; the
others run once. A diverged run counts as an infinite error ("diverged"; null in JSON).

examples:
  srwnn compare --plant remus-yaw --scenario gentle-steps
  srwnn compare --plant remus-yaw --scenario paper,gentle-sine,gentle-turn --seeds 20 \\
      --out cmp/ --input-maps
  srwnn compare --plant 6dof --scenario zigzag --json

--json prints one object: design ({"fingerprint", "name"} of the design compared), rows
(one per controller and scenario: controller, label, plant, scenario, rms_deg, max_deg,
iae, rudder_tv_deg, saturated_fraction, each with _p05/_p95, n_seeds, n_diverged,
settle_s, input_map), winners (scenario -> lowest-RMS controller) and, with --input-maps,
input_maps (the design's network with each input map: psi-r, wpsi-r, e1-e2, e1-r).
--out DIR writes compare.json and one figure per manoeuvre (compare_<scenario>.png: heading
and rudder of each controller, first seed); existing files are refused unless --force.

Held-out plants (issue 17): --plant-family NAME [--family-size N --family-seed K] runs every
controller on each member of a family of perturbed plants (hydrodynamic coefficients +-20 %,
rudder effectiveness +-30 %, actuator 0.05-0.3 s, current up to 0.3 m/s, speed 1-2 m/s) with
heading-rate noise and one sample of delay (--sensor-noise, --sensor-delay). Every
controller keeps the gains its rule gives on the nominal plant. The backstepping designs run
through the compiled tuning kernel, PID and ISMC in the VM. Rows per manoeuvre and pooled
("all"): median, worst decile (90th percentile) and max of the runs' RMS |E1|, median rudder
TV, median saturated fraction, diverged count, with the family's size and seed; "goal"
holds the issue's test (srwnn against ismc). --controllers picks some. --out DIR writes
compare_family.json (with every member's draw and every run's figures, member-major) and
compare_family.png, compare_members.png (each member's median RMS against how far its rudder
gain is from the nominal's).

  srwnn compare --plant-family remus-6dof-perturbed --family-size 20 --scenario \
      zigzag,steps,sweep,turn --delta-max 15deg --json
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--scenario", default="paper",
                        help="named manoeuvre(s), comma-separated (default paper)")
    parser.add_argument("--seeds", type=int, default=10, metavar="N",
                        help="seeds 0..N-1 of the random initial weights (default 10)")
    parser.add_argument("--inputs", default=None, metavar="MAP",
                        help="network input map of the network designs: psi-r (paper), "
                        "wpsi-r, e1-e2, e1-r, r-delta_prev, v-r (default: the design's own)")
    parser.add_argument("--input-maps", action="store_true",
                        help="also tabulate the SRWNN with every input map")
    parser.add_argument("--backend", default="casadi", choices=("casadi", "c"),
                        help="rollouts of the backstepping designs: CasADi VM or compiled C")
    parser.add_argument("--out", type=out_folder, default=None, help="folder for JSON and figures")
    parser.add_argument("--force", action="store_true", help="overwrite files in --out")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--baseline-nominal", default="design", choices=("design", "plant"),
                        help="with --plant-family: the nominal model PID's and ISMC's rules "
                        "read: the design's (default) or the plant's own (when the design "
                        "was told an identified one)")
    parser.add_argument("--controllers", default=None, metavar="NAME[,NAME...]",
                        help="with --plant-family: the controllers to run (default all: "
                        + ", ".join(CONTROLLERS) + ")")
    add_design_arguments(parser)
    add_family_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Run the comparison and report it."""
    from srwnn.numeric.compare.report import (
        format_input_map_table,
        format_table,
        write_figure,
    )

    if args.seeds < 1:
        raise ValueError(f"--seeds must be >= 1, got {args.seeds!r}")
    check_seed_memory(args.seeds, len(RANDOM) + (len(INPUT_MAPS) if args.input_maps else 0))
    design = design_from_args(args)
    family, meas, design = family_from_args(args, design)
    if args.inputs is not None:
        get_input_map(args.inputs)
        missing = [m for m in measured_names(with_input_map(design, args.inputs))
                   if m not in design.plant.state_names]
        if missing:
            raise ValueError(f"--inputs {args.inputs}: the plant {design.plant.name!r} has no "
                             f"state named {missing[0]!r} to measure")
    names = [s.strip() for s in args.scenario.split(",") if s.strip()]
    if not names:
        raise ValueError(f"--scenario must name at least one manoeuvre, got {args.scenario!r}")
    scenarios = [find_scenario(n) for n in names]  # all checked before any run
    for sc in scenarios:  # one run at a time: its samples and memory
        check_period(design, sc, f"--period (scenario {sc.name})", seeds=1,
                     backend=args.backend)
    if family is not None:
        return _family(args, design, family, meas, scenarios)
    if args.controllers is not None:
        raise ValueError("--controllers needs --plant-family")
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        for name in ["compare.json", *(f"compare_{s.name}.png" for s in scenarios)]:
            refuse_overwrite(args.out / name, args.force, hint="--force")
    rows, maps, winners, text = [], [], {}, []
    for sc in scenarios:
        traces: dict = {}
        part = compare_rows(design, sc, args.seeds, input_map=args.inputs,
                            backend=args.backend, progress=not args.no_progress,
                            traces=traces)
        rows += part
        winners[sc.name] = winner(part)
        text.append(format_table(part))
        if args.input_maps:
            mrows = input_map_rows(design, sc, args.seeds, backend=args.backend)
            maps += mrows
            text.append(format_input_map_table(mrows))
        if args.out is not None:
            write_figure(traces, args.out / f"compare_{sc.name}.png",
                         f"{design.plant.name}, {sc.name}", overwrite=args.force)
    out = {"design": design.identity(), "rows": rows, "winners": winners,
           "params": design.params.to_dict(), "seeds": args.seeds}
    if args.input_maps:
        out["input_maps"] = maps
    if args.out is not None:
        write_json(args.out / "compare.json", out, overwrite=args.force)
    if args.json:
        sys.stdout.write(json_text(out, indent=None))
    else:
        sys.stdout.write("\n".join(text))
    sys.stdout.flush()
    return 0


def _family(args: argparse.Namespace, design: object, family: object, meas: object,
            scenarios: list) -> int:
    """``--plant-family``: every controller on every member (module help)."""
    from srwnn.numeric.compare.family import family_rows, ratio_goal
    from srwnn.numeric.compare.family_report import (
        format_family_table,
        write_family_figure,
        write_member_figure,
    )

    which = None
    if args.controllers is not None:
        which = [c.strip() for c in args.controllers.split(",") if c.strip()]
        bad = [c for c in which if c not in CONTROLLERS]
        if bad or not which:
            raise ValueError(f"--controllers must name some of {', '.join(CONTROLLERS)}, got "
                             f"{args.controllers!r}")
    if args.input_maps:
        raise ValueError("--input-maps does not apply with --plant-family")
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        for name in ("compare_family.json", "compare_family.png", "compare_members.png"):
            refuse_overwrite(args.out / name, args.force, hint="--force")
    per_run: dict = {}
    base = design.replace(plant=family.nominal) if args.baseline_nominal == "plant" else None
    rows = family_rows(design, family, scenarios, list(range(args.seeds)), meas,
                       input_map=args.inputs, which=which, progress=not args.no_progress,
                       per_run=per_run, baseline_design=base)
    out = {"design": design.identity(), "params": design.params.to_dict(),
           "plant_family": family.describe(), "measurement": meas.describe(),
           "scenarios": [s.name for s in scenarios], "seeds": args.seeds,
           "baseline_nominal": args.baseline_nominal, "rows": rows}
    out["per_run"] = {f"{c}/{sc}": [None if r is None else {
        k: r[k] for k in ("rms_deg", "rudder_tv_deg", "saturated_fraction")} for r in runs]
        for (c, sc), runs in per_run.items()}
    keys = {r["controller"] for r in rows}
    if {"srwnn", "ismc"} <= keys:
        out["goal"] = ratio_goal(rows)
    if args.out is not None:
        write_json(args.out / "compare_family.json", out, overwrite=args.force)
        title = f"{design.name} on {family.name} (size {family.size}, seed {family.seed})"
        write_family_figure(per_run, args.out / "compare_family.png", title,
                            overwrite=args.force)
        write_member_figure(per_run, family.draws, args.out / "compare_members.png", title,
                            overwrite=args.force)
    if args.json:
        sys.stdout.write(json_text(out, indent=None))
    else:
        sys.stdout.write(format_family_table(rows))
        if "goal" in out:
            g = out["goal"]
            sys.stdout.write(
                f"goal (srwnn vs ismc, all manoeuvres): median RMS ratio "
                f"{g['median_rms_ratio']:.3g} (<= 0.75), worst decile ratio "
                f"{g['worst_decile_ratio']:.3g} (<= 1), rudder TV ratio "
                f"{g['rudder_tv_ratio']:.3g} (<= 1.5), diverged {g['diverged']}, the network's "
                f"contribution {100 * g.get('contribution', float('nan')):.2g} % (>= 1 %): "
                f"{'met' if g['met'] else 'NOT met'}\n")
    sys.stdout.flush()
    return 0
