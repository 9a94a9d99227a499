"""`srwnn simulate`: simulate a scenario (single seed or Monte Carlo)."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace

from srwnn.cli_errors import CLIError
from srwnn.family_options import add_family_arguments, family_from_args
from srwnn.numeric.files import folder_lock, json_text, refuse_overwrite, write_json
from srwnn.numeric.memory import check_memory, memory_estimate
from srwnn.numeric.simulate.run import initial_state, monte_carlo, simulate
from srwnn.options import add_design_arguments, check_period, design_from_args, out_folder
from srwnn.symbolic.scenarios.catalog import SCENARIOS, get_scenario

HELP = "simulate a scenario (single seed or Monte Carlo over seeds of the initial weights)"
DESCRIPTION = """\
Simulate the sampled closed loop of the SRWNN adaptive backstepping controller (Table 1
parameters: K1 = 0.5, K2 = 0.3, lambda1 = 0.001, lambda2 = 0.01, beta = 0.7, T = 0.1 s,
rudder limit 0.5 rad) on a named scenario. The paper scenario tracks
psi_d = sin(0.7 t) + 2 cos(0.3 t) for 60 s from psi(0) = 2 rad, r(0) = 0, with the yaw
disturbance d_r = r sin(5 t) unless --no-disturbance.

examples:
  srwnn simulate --json                       one run (seed 0), figures as JSON
  srwnn simulate --delta-max 0.5deg --json    the saturation as printed (0.5 deg)
  srwnn simulate --lambda1 0.01 --beta 0 --plant-split exact   another design
  srwnn simulate --seed 7 --out runs/s7       also write runs/s7/run.csv and run.json
  srwnn simulate --seeds 200 --no-disturbance --json    Monte Carlo over seeds 0..199
  srwnn simulate --horizon 600 --json         a ten-minute run
  srwnn simulate --design examples/sway_yaw.toml    a design file (`srwnn design --help`)

--json prints one object, "design" ({"fingerprint", "name"}, as `srwnn design --show
--json`) first. A single run (--seed): mse (mean of E1^2 over the samples, the figure of
Table 1), max_abs_delta (largest rudder command, rad), saturated_fraction (share of samples
at the rudder limit), seed, disturbance, scenario, horizon, A0 (initial network weights,
eq. (9) order for the SRWNN), A_final and theta_u_final (the weights at the horizon, after
the last adaptation step), params. A Monte Carlo (--seeds N): mse, max_abs_delta,
saturated_fraction and A0 become per-seed lists aligned with seed (the list of seeds), plus
mse_median, mse_p05 and mse_p95 (5th, 50th, 95th percentiles over the seeds, linear
interpolation), n_seeds and diverged.

--out DIR writes run.csv (one row per sample) and run.json (a single run) or montecarlo.json;
existing files are refused unless --force (which needs --out). Files are written atomically.
Bad input (a period outside (0, horizon] or giving more than 10^7 samples; a horizon or
--seeds whose runs would need more than 6 GiB, estimated by numeric/memory.py: the CasADi VM
holds about 50 copies of a trajectory, so long horizons want --backend c) exits 2 naming the
option, before any work; a diverging run, or a folder that cannot be written, exits 1 with
one line.

Held-out plants (issue 17): --plant-family NAME [--family-size N --family-seed K] runs the
design on every member of a family of perturbed plants (docs/compare.md), with heading-rate
noise and one sample of delay (--sensor-noise, --sensor-delay), through the compiled tuning
kernel; --seed or --seeds give the initial weights. --json prints the family (every
member's draw and trim), the measurement, one entry per run (member, seed, RMS |E1| and
max |E1| in deg after the settling time, rudder TV in deg, saturated fraction, diverged)
and the family statistics (median, worst decile, max). A diverged run is data here, not an
error. --out DIR writes family.json.

  srwnn simulate --plant-family remus-6dof-perturbed --family-size 5 --scenario zigzag \\
      --delta-max 15deg --json
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--scenario", default="paper", metavar="{" + ",".join(SCENARIOS) + "}",
                        help="named scenario (default: paper; the manoeuvres zigzag, steps, "
                             "sweep, turn run 200 s in calm water, docs/plants.md)")
    parser.add_argument("--no-disturbance", action="store_true",
                        help="switch the design's disturbance off (the manoeuvres run without "
                             "one by default; paper has d_r = r sin(5 t))")
    parser.add_argument("--horizon", type=float, default=None, metavar="SECONDS",
                        help="simulated time (default: the scenario's, 60 s for paper)")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--seed", type=int, default=None,
                       help="seed of the initial weights for a single run (default 0)")
    group.add_argument("--seeds", type=int, default=None, metavar="N",
                       help="Monte Carlo over seeds 0..N-1")
    parser.add_argument("--backend", default="casadi", choices=("casadi", "c"),
                        help="CasADi virtual machine or the compiled C rollout")
    parser.add_argument("--out", type=out_folder, default=None, help="folder for CSV/JSON output")
    parser.add_argument("--force", action="store_true",
                        help="overwrite files in --out (only with --out)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress bar on stderr for --seeds")
    add_design_arguments(parser)
    add_family_arguments(parser)


def check_seeds(n_seeds: int, n_A: int, option: str = "--seeds") -> None:
    """Refuse ``--seeds`` whose per-seed output (figures and A0, then JSON) would not fit.

    Raises
    ------
    ValueError
        Naming ``option``, if ``n_seeds < 1`` or above the memory bound of
        :mod:`srwnn.numeric.memory`.
    """
    if n_seeds < 1:
        raise ValueError(f"{option} must be >= 1, got {n_seeds!r}")
    check_memory(f"{option} {n_seeds}: the per-seed results",
                 memory_estimate(numbers=n_seeds * (n_A + 4)))


def scenario_from_args(args: argparse.Namespace, design: object) -> object:
    """The scenario of ``--scenario``, ``--no-disturbance`` and ``--horizon``, checked against
    the design's period (before any work)."""
    scenario = get_scenario(args.scenario, disturbance=False if args.no_disturbance else None)
    if args.horizon is not None:
        try:
            scenario = replace(scenario, horizon=args.horizon)
        except ValueError as exc:
            raise ValueError(f"--horizon: {exc}") from None
    check_period(design, scenario,
                 "--period/--horizon" if args.horizon is not None else "--period",
                 seeds=args.seeds or 1, backend=args.backend)
    return scenario


def run(args: argparse.Namespace) -> int:
    """Run one simulation or a Monte Carlo and report it."""

    if args.force and args.out is None:
        raise CLIError("--force needs --out (it allows overwriting files there)")
    design = design_from_args(args)
    if args.seeds is not None:
        check_seeds(args.seeds, design.approximator.n_A)
    family, meas, design = family_from_args(args, design)
    scenario = scenario_from_args(args, design)
    if family is not None:
        return _family(args, design, family, meas, scenario)
    hint = "--force"
    if args.seeds is not None:
        if args.out is not None:
            refuse_overwrite(args.out / "montecarlo.json", args.force, hint=hint)
            args.out.mkdir(parents=True, exist_ok=True)  # an unwritable folder fails first
        mc = monte_carlo(design, scenario, args.seeds, backend=args.backend,
                         progress=not args.no_progress)
        out = {"design": design.identity(), **mc.to_dict()}
        out["seed"] = out.pop("seeds")
        out["A0"] = [initial_state(design, scenario, int(s))[1].tolist() for s in mc.seeds]
        if args.out is not None:
            with folder_lock(args.out):
                write_json(args.out / "montecarlo.json", out, overwrite=args.force, hint=hint)
        if args.json:
            sys.stdout.write(json_text(out, indent=None))
        else:
            onoff = "on" if scenario.disturbance else "off"
            print(f"scenario {scenario.name}, disturbance {onoff}, {mc.seeds.size} seeds: "
                  f"MSE(E1) median {mc.mse_median:.4g}, "
                  f"5-95 % [{mc.mse_p05:.4g}, {mc.mse_p95:.4g}]")
        return 0
    seed = 0 if args.seed is None else args.seed
    if args.out is not None:
        for name in ("run.csv", "run.json"):  # check both before any work
            refuse_overwrite(args.out / name, args.force, hint=hint)
        args.out.mkdir(parents=True, exist_ok=True)
    res = simulate(design, scenario, seed=seed, backend=args.backend)
    if args.out is not None:
        with folder_lock(args.out):  # a concurrent run writes its pair before or after ours
            for name in ("run.csv", "run.json"):  # it may have written them meanwhile
                refuse_overwrite(args.out / name, args.force, hint=hint)
            res.to_csv(args.out / "run.csv", overwrite=args.force)
            res.to_json(args.out / "run.json", overwrite=args.force)
    if args.json:
        sys.stdout.write(json_text({"design": design.identity(), **res.summary()},
                                   indent=None))
    else:
        print(f"scenario {scenario.name}, disturbance {'on' if scenario.disturbance else 'off'}"
              f", seed {seed}: MSE(E1) {res.mse:.4g}, max |delta| {res.max_abs_delta:.3g} rad, "
              f"saturated {100 * res.saturated_fraction:.1f} % of samples")
    sys.stdout.flush()
    return 0


def _family(args: argparse.Namespace, design: object, family: object, meas: object,
            scenario: object) -> int:
    """``--plant-family``: the design on every member (module help)."""
    from srwnn.numeric.compare.family import run_design, summarise

    if args.backend != "casadi":
        raise ValueError("--backend does not apply with --plant-family (the compiled tuning "
                         "kernel runs every member)")
    if args.seeds is not None:
        check_seeds(args.seeds, design.approximator.n_A)
    seeds = list(range(args.seeds)) if args.seeds is not None else [
        0 if args.seed is None else args.seed]
    if args.out is not None:
        refuse_overwrite(args.out / "family.json", args.force, hint="--force")
        args.out.mkdir(parents=True, exist_ok=True)
    runs = run_design(design, family, scenario, seeds, meas)
    entries = [{"member": i, "seed": s, "diverged": r is None, **(r or {})}
               for (i, s), r in zip([(i, s) for i in range(family.size) for s in seeds], runs,
                                    strict=True)]
    out = {"design": design.identity(), "plant_family": family.describe(),
           "measurement": meas.describe(), "scenario": scenario.name,
           "horizon": scenario.horizon, "seeds": seeds, "runs": entries,
           "summary": summarise(runs)}
    if args.out is not None:
        with folder_lock(args.out):
            write_json(args.out / "family.json", out, overwrite=args.force, hint="--force")
    if args.json:
        sys.stdout.write(json_text(out, indent=None))
    else:
        sm = out["summary"]
        print(f"{family.name} (size {family.size}, seed {family.seed}), scenario "
              f"{scenario.name}, {len(seeds)} seed(s): RMS |E1| median {sm['rms_deg']:.3g} deg"
              f", worst decile {sm['rms_deg_worst_decile']:.3g}, max {sm['rms_deg_max']:.3g}; "
              f"rudder TV median {sm['rudder_tv_deg']:.3g} deg; {sm['n_diverged']} diverged")
    sys.stdout.flush()
    return 0
