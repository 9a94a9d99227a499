"""`srwnn simulate`: simulate a scenario (single seed or Monte Carlo)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from srwnn.commands._design import add_design_arguments, params_from_args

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

--json prints one object. A single run (--seed): mse (mean of E1^2 over the samples, the
figure of Table 1), max_abs_delta (largest rudder command, rad), saturated_fraction (share of
samples at the rudder limit), seed, disturbance, scenario, horizon, A0 (initial SRWNN weights
in the order of eq. (9)), A_final and theta_u_final (the weights at the horizon, after the
last adaptation step), params. A Monte Carlo (--seeds N): mse, max_abs_delta,
saturated_fraction and A0 become per-seed lists aligned with seed (the list of seeds), plus
mse_median, mse_p05 and mse_p95 (5th, 50th, 95th percentiles over the seeds, linear
interpolation), n_seeds and diverged.

--out DIR writes run.csv (one row per sample) and run.json (a single run) or montecarlo.json;
existing files are refused unless --force. A diverging run exits 1 naming the signal and time.
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    from srwnn.symbolic.scenarios import SCENARIOS

    parser.add_argument("--scenario", default="paper", metavar="{" + ",".join(SCENARIOS) + "}",
                        help="named scenario (default: paper; the manoeuvres zigzag, steps, "
                             "sweep, turn run 200 s in calm water, docs/plants.md)")
    parser.add_argument("--no-disturbance", action="store_true",
                        help="switch the yaw disturbance d_r = r sin(5 t) off (paper only)")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--seed", type=int, default=None,
                       help="seed of the initial weights for a single run (default 0)")
    group.add_argument("--seeds", type=int, default=None, metavar="N",
                       help="Monte Carlo over seeds 0..N-1")
    parser.add_argument("--backend", default="casadi", choices=("casadi", "c"),
                        help="CasADi virtual machine or the compiled C rollout")
    parser.add_argument("--out", type=Path, default=None, help="folder for CSV/JSON output")
    parser.add_argument("--force", action="store_true", help="overwrite files in --out")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress bar on stderr for --seeds")
    add_design_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Run one simulation or a Monte Carlo and report it."""
    from srwnn.numeric.initial import initial_weights
    from srwnn.numeric.simulate import monte_carlo, simulate
    from srwnn.symbolic.controller import controller_layout
    from srwnn.symbolic.scenarios import get_scenario

    params = params_from_args(args)
    scenario = get_scenario(args.scenario, disturbance=False if args.no_disturbance else None)
    if args.seeds is not None:
        if args.seeds < 1:
            raise ValueError(f"--seeds must be >= 1, got {args.seeds!r}")
        mc = monte_carlo(params, scenario, args.seeds, backend=args.backend,
                         progress=not args.no_progress)
        lay = controller_layout(params)
        out = mc.to_dict()
        out["seed"] = out.pop("seeds")
        out["A0"] = [[float(v) for v in initial_weights(lay, int(s))] for s in mc.seeds]
        if args.out is not None:
            args.out.mkdir(parents=True, exist_ok=True)
            target = args.out / "montecarlo.json"
            if target.exists() and not args.force:
                raise FileExistsError(f"{target} exists; pass --force to overwrite it")
            target.write_text(json.dumps(out, indent=1) + "\n")
        if args.json:
            print(json.dumps(out))
        else:
            onoff = "on" if scenario.disturbance else "off"
            print(f"scenario {scenario.name}, disturbance {onoff}, {mc.seeds.size} seeds: "
                  f"MSE(E1) median {mc.mse_median:.4g}, "
                  f"5-95 % [{mc.mse_p05:.4g}, {mc.mse_p95:.4g}]")
        return 0
    seed = 0 if args.seed is None else args.seed
    res = simulate(params, scenario, seed=seed, backend=args.backend)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        for name in ("run.csv", "run.json"):  # check both before writing either
            if (args.out / name).exists() and not args.force:
                raise FileExistsError(f"{args.out / name} exists; pass --force to overwrite it")
        res.to_csv(args.out / "run.csv", overwrite=args.force)
        res.to_json(args.out / "run.json", overwrite=args.force)
    if args.json:
        print(json.dumps(res.summary()))
    else:
        print(f"scenario {scenario.name}, disturbance {'on' if scenario.disturbance else 'off'}"
              f", seed {seed}: MSE(E1) {res.mse:.4g}, max |delta| {res.max_abs_delta:.3g} rad, "
              f"saturated {100 * res.saturated_fraction:.1f} % of samples")
    sys.stdout.flush()
    return 0
