"""`srwnn tune`: design by search (CMA-ES on Dask), verified before it is written."""

from __future__ import annotations

import argparse
import sys
import time

from tqdm import tqdm

from srwnn.family_options import add_family_arguments
from srwnn.numeric.files import folder_lock, json_text, refuse_overwrite
from srwnn.numeric.tuning import gains
from srwnn.options import add_design_arguments, out_folder
from srwnn.tune_family import (
    add_tune_family_arguments,
    held_out_family,
    pareto_choice,
    strip_points,
    write_pareto,
)
from srwnn.tune_options import checked_options, max_bound_constraint
from srwnn.tune_report import print_summary
from srwnn.tune_steps import held_out_sets, verify_tuned, write_outputs

HELP = "tune the design's gains by CMA-ES, evaluated in parallel on Dask, then verify"
DESCRIPTION = """\
Search the continuous gains K1, K2, lambda1, lambda2, beta (and the modification's settings
where the robust laws provide them, e.g. sigma1, sigma2) of the design (the paper's, or the
design options and --design FILE) by CMA-ES, for its fixed network (N_w, input map), plant,
period and rudder limit. Every gain is searched on a log scale inside stated bounds
(numeric/tuning/search.py BOUNDS), starting from the design's own gains.

Objective: the median over training runs (seeds 0..S-1 of the initial weights x the
--scenarios manoeuvres) of RMS(E1) [rad] + w * rudder total variation / horizon [rad/s]
(w = --tv-weight, s). A diverged run makes the candidate's cost infinite (recorded, never
dropped). Feasible: no run diverges, and over --long-horizon s (seeds 0, 1) max |A_hat|
grows by at most 5 % from the first half to the second (theta_u_hat too with
--modification: eq. (26) alone is monotone, so its drift is reported, not judged);
--max-bound DEG: the sampled certificate of the loop as generated (`srwnn certify`) must prove
|E1| <= DEG degrees over --reference-bounds (checked on each candidate that would be the best).
Held out: seeds 10000.. on the same manoeuvres, the same manoeuvres started
0.5 rad off the reference, and any named scenario not searched on; the tuned design and
the start (keys "table1": the design's own gains) are both scored there.

Evaluation runs on Dask: a LocalCluster of --workers processes (on 127.0.0.1), or --scheduler
tcp://HOST:PORT (a running `dask scheduler` with `dask worker`s; tls://HOST:PORT with Dask's
TLS configuration), which must answer as a Dask scheduler with a worker within 20 s (else
exit 1; a malformed address exits 2). One task is a batch of
--batch-size rollouts of a compiled kernel with the gains as run-time inputs, built once per
worker. The same --seed gives the same design whatever the workers.

The result is verified: `srwnn verify`'s checks (quick) and a --long-horizon s rollout of
the product C (finite, max |A_hat| not growing by > 5 %). Only a design that passes is
written as OUT/design.toml, a design file (`srwnn design --help`: [params], [plant],
[approximator], [modification] and a [tune] table with the search's settings, which loaders
ignore), loadable by every subcommand with --design; one that fails goes to
OUT/rejected-design.toml and the exit status is 1. Ctrl-C stops the search and writes the
best design so far to OUT/best-so-far.toml (not verified), one line on stderr, exit status
130; the workers ignore the signal and are shut down with the cluster. Existing files in
OUT are refused unless --force; one run at a time per OUT (a second fails at once).

--json prints one object: "design" (the design given), "tuned_design" (the result; its
fingerprint is that of the written file), gains, training, held_out, verification, ...

Held-out plants (issue 17): --plant-family NAME [--family-size N --family-seed K] judges the
tuned design (and the start) on a family of perturbed plants it never saw, over
--family-scenarios with --family-seeds seeds, with heading-rate noise and one sample of
delay (--sensor-noise, --sensor-delay; every run of the tune reads them), beside its own
no-network ablation, PID and ISMC: "held_out_family" (rows, goal, training_vs_held_out).
Training is on the nominal plant, or on a training family (--train-family-size S
--train-family-seed K, another seed of the same family). --decile-weight RHO makes the
objective (1 - RHO) median + RHO worst decile of the runs' cost (robustness over the
training family). --pareto [W,...] runs one search per rudder-travel weight, reports the
RMS vs rudder-travel front ("pareto", OUT/pareto.png) and tunes to its knee (the stated
rule: farthest from the line through the front's ends, training figures only).

examples:
  srwnn tune --budget 300 --out tuned/            tune on the paper scenario, 2 workers
  srwnn tune --workers 1 --seed 7 --json          one worker, seed 7, JSON on stdout
  srwnn tune --design examples/sway_yaw.toml --modification sigma --out tuned/
  dask scheduler --port 8786 & dask worker tcp://127.0.0.1:8786 &
  srwnn tune --scheduler tcp://127.0.0.1:8786 --out tuned/
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--scenarios", default="paper",
                        help="training manoeuvres, comma-separated (default paper)")
    parser.add_argument("--budget", type=int, default=200,
                        help="candidate evaluations, whole generations (default 200)")
    parser.add_argument("--seed", type=int, default=0, help="seed of CMA-ES (default 0)")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="tcp://HOST:PORT of a running Dask scheduler (tls://HOST:PORT "
                        "with Dask's TLS configuration)")
    parser.add_argument("--workers", type=int, default=2,
                        help="local worker processes without --scheduler (default 2)")
    parser.add_argument("--batch-size", type=int, default=None, metavar="N",
                        help="most rollouts per Dask task (default 1024; a generation is split "
                        "into at least one task per worker)")
    parser.add_argument("--train-seeds", type=int, default=16, metavar="S",
                        help="training seeds of the initial weights (default 16)")
    parser.add_argument("--holdout-seeds", type=int, default=64, metavar="H",
                        help="held-out seeds (default 64)")
    parser.add_argument("--tv-weight", type=float, default=None, metavar="W",
                        help="weight (s) of the rudder total variation per second "
                        "(default 0.1)")
    parser.add_argument("--popsize", type=int, default=None, help="CMA-ES population")
    parser.add_argument("--bounds", default=None, metavar="NAME=LOW:HIGH,...",
                        help="override search bounds, e.g. k1=0.01:20,beta=0.1:1 (defaults: "
                        "K1, K2 [0.05, 20], lambda1, lambda2 [1e-5, 1], beta [0.01, 10]); each "
                        "within [1e-6, 1e6] and the gain's valid range")
    parser.add_argument("--wavelets", default=None, metavar="N[,N...]",
                        help="SRWNN N_w, fixed during a search (default: the design's); a "
                        "list (1,2,4) runs one search of --budget per N_w and keeps the best "
                        "training cost")
    parser.add_argument("--horizon", type=float, default=None, metavar="S",
                        help="override the manoeuvres' horizon (s), e.g. for a quick run")
    parser.add_argument("--long-horizon", type=float, default=600.0, metavar="S",
                        help="horizon of the boundedness check (default 600 s)")
    parser.add_argument("--max-bound", type=float, default=None, metavar="DEG",
                        help="require the sampled certificate's E1_max (srwnn certify) below "
                        "DEG degrees over --reference-bounds; a design it cannot prove is "
                        "infeasible")
    parser.add_argument("--reference-bounds", default="0.2,0.05,0.02", metavar="P0,P1,P2",
                        help="the reference class of --max-bound (default 0.2,0.05,0.02)")
    parser.add_argument("--out", type=out_folder, default=None, help="folder for the design file")
    parser.add_argument("--force", action="store_true", help="overwrite files in --out")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_design_arguments(parser, exclude=("--wavelets",))
    add_family_arguments(parser, held_out=True)
    add_tune_family_arguments(parser)




#: Files ``srwnn tune`` writes into ``--out`` (each refused if present, unless ``--force``).
OUTPUTS = ("design.toml", "rejected-design.toml", "best-so-far.toml", "tune.json",
           "pareto.png")


def run(args: argparse.Namespace) -> int:
    """Tune, verify, report."""
    opts = checked_options(args)
    constraint, bound_info = max_bound_constraint(args.max_bound, args.reference_bounds)
    if args.out is None:
        return _tune(args, opts, constraint, bound_info)
    args.out.mkdir(parents=True, exist_ok=True)
    # one run per folder: a second one fails at once instead of both claiming design.toml
    with folder_lock(args.out, wait=False):
        for name in OUTPUTS:
            refuse_overwrite(args.out / name, args.force, hint="--force")
        return _tune(args, opts, constraint, bound_info)


def _tune(args: argparse.Namespace, opts: dict[str, object], constraint: object,
          bound_info: dict[str, object]) -> int:
    """The search, its held-out evaluation, the verification and the files."""
    from srwnn.numeric.tuning import search as tuning
    from srwnn.numeric.tuning.cluster import dask_client
    from srwnn.numeric.tuning.distributed import DaskEvaluator

    budget, w, bases, bounds = opts["budget"], opts["w"], opts["bases"], opts["bounds"]
    train, held, longs = opts["train"], opts["held"], opts["longs"]
    given = opts["given"]
    names = gains.searched_gains(bases[0])
    bound_theta_u = given.modification.name != "none"
    hold_seeds = list(range(tuning.HOLDOUT_SEED0, tuning.HOLDOUT_SEED0 + args.holdout_seeds))
    t0 = time.perf_counter()
    fam, meas, tfam = opts["family"], opts["meas"], opts["train_family"]
    weights = opts["pareto"] or (w,)
    dw = args.decile_weight
    with dask_client(args.scheduler, args.workers) as client:
        n_workers = len(client.scheduler_info()["workers"])
        ev = DaskEvaluator(client, batch_size=opts["batch"])
        bar = tqdm(total=budget * len(bases) * len(weights), disable=args.no_progress,
                   unit="eval", desc="tune", leave=False)
        searches = []
        try:
            for k, base in enumerate(bases):  # the outer loop over N_w
                runs = tuning.run_set(base, train, range(args.train_seeds), names,
                                      family=tfam, measurement=meas)
                guard = tuning.run_set(base, longs, range(min(2, args.train_seeds)), names,
                                       measurement=meas)
                ev.warm(runs)
                ev.warm(guard)
                for j, wj in enumerate(weights):  # one search per weight with --pareto

                    def progress(done: int, best: float, k: int = k * len(weights) + j
                                 ) -> None:
                        bar.n = k * budget + done
                        bar.set_postfix(best=f"{best:.5g}")

                    res = tuning.search(base, runs, ev, budget=budget, seed=args.seed,
                                        tv_weight=wj, decile_weight=dw,
                                        popsize=args.popsize, guard=guard,
                                        bound_theta_u=bound_theta_u, constraint=constraint,
                                        bounds=bounds, progress=progress)
                    searches.append((base, runs, res))
                    if res.interrupted:
                        break
                if searches[-1][2].interrupted:
                    break
        finally:
            bar.close()
        pareto = None
        if opts["pareto"] is not None and not searches[-1][2].interrupted:
            points = [(b, rs, g, sc) for b, rs, r in searches for g, sc in r.points]
            chosen, pareto = pareto_choice(points)
            base, runs, gains_c, _ = points[chosen]
            res = next(r for b, rs, r in searches if b is base)
            # the chosen design's training score at --tv-weight, like the start's below
            res.best_gains = gains_c
            res.best = tuning.evaluate_design(base.replace(**gains_c), runs, ev, w, dw)
        else:
            feasible = [x for x in searches if x[2].feasible_found]
            base, runs, res = min(feasible or searches[-1:], key=lambda x: x[2].best.cost)
        res.interrupted = searches[-1][2].interrupted
        tuned = base.replace(**res.best_gains).replace(name=f"{given.name} (tuned)")
        # the start point: the given design's gains (Table 1 for the paper's), unless
        # --bounds excluded them; after Ctrl-C no more work: the user asked to stop
        train_start = (res.start if res.interrupted
                       else tuning.evaluate_design(base, runs, ev, w, dw))
        held_rows = []
        if not res.interrupted:
            for label, rs in held_out_sets(base, train, held, names, hold_seeds, meas):
                held_rows.append({"set": label, "manoeuvres": list(rs.labels),
                                  "n_runs": rs.n_runs,
                                  "tuned": tuning.evaluate_design(tuned, rs, ev, w,
                                                                  dw).to_dict(),
                                  "table1": tuning.evaluate_design(base, rs, ev, w,
                                                                   dw).to_dict()})
    held_family = None
    if fam is not None and not res.interrupted:
        held_family = held_out_family(
            tuned, base.replace(name=f"{given.name} (start)"), family=fam, train_family=tfam,
            train=train, train_seeds=range(args.train_seeds), scenarios=opts["family_scenarios"],
            seeds=[tuning.HOLDOUT_SEED0 + i for i in range(opts["family_seeds"])], meas=meas,
            baseline_nominal=args.baseline_nominal)
    summary: dict[str, object] = {
        "design": given.identity(), "tuned_design": tuned.identity(),
        "plant": given.plant.name, "scenarios": opts["train_names"],
        "modification": given.modification.name,
        "objective": (tuning.objective_text(w, dw) if pareto is None else
                      "per search: " + tuning.objective_text(0.0, dw).replace(
                          "0 s x", "W s x") + f"; W in {list(weights)}"),
        "units": "RMS(E1) rad, MSE rad^2, TV rad/s",
        "tv_weight_s": w, "decile_weight": dw, "seed": args.seed, "budget": budget,
        "evaluations": sum(r.evaluations for _, _, r in searches),
        "generations": sum(r.generations for _, _, r in searches),
        "workers": n_workers, "scheduler": args.scheduler or "LocalCluster",
        "batch_size": opts["batch"], "tasks": ev.tasks, "seconds": time.perf_counter() - t0,
        "train_seeds": args.train_seeds, "holdout_seeds": args.holdout_seeds,
        "holdout_seed0": tuning.HOLDOUT_SEED0,
        "searched": {n: list(bounds[n]) for n in names}, "scale": "log",
        "n_wavelets": base.approximator.options.get("n_wavelets"), "max_bound": bound_info,
        "n_wavelets_searched": [
            {"n_wavelets": b.approximator.options.get("n_wavelets"),
             "evaluations": r.evaluations, "cost_train": r.best.cost,
             "feasible": r.feasible_found, "gains": r.best_gains}
            for b, _, r in searches],
        "gains": res.best_gains,
        "at_bound": [n for n, u in zip(names, gains.to_unit(names, list(
            res.best_gains.values()), bounds), strict=True) if u < 0.01 or u > 0.99],
        "training": {"tuned": res.best.to_dict(), "table1": train_start.to_dict()},
        "held_out": held_rows, "interrupted": res.interrupted,
        "measurement": None if meas is None else meas.describe(),
        "training_family": None if tfam is None else tfam.describe(),
        "held_out_family": held_family,
        "pareto": None if pareto is None else strip_points(pareto),
        "feasibility": {"long_horizon_s": args.long_horizon, "seeds": list(guard.seeds),
                        "judged": ["A_hat", "theta_u_hat"] if bound_theta_u else ["A_hat"],
                        "tolerance": 0.05, "rejected_unbounded": res.rejected_unbounded,
                        "table1_feasible": res.start_feasible,
                        "feasible_found": res.feasible_found},
    }
    if res.interrupted:
        summary["status"] = "interrupted (best so far, not verified)"
        write_outputs(args, "best-so-far.toml", tuned, summary, with_json=False)
        _print(args, summary)
        where = f"; best design so far in {args.out / 'best-so-far.toml'} (not verified)" \
            if args.out is not None else ""
        print(f"srwnn tune: interrupted{where}", file=sys.stderr)
        return 130
    if pareto is not None and args.out is not None:
        write_pareto(pareto, args.out / "pareto.png", f"{given.name}: training front over "
                     f"{len(pareto['rms'])} feasible candidates", overwrite=True)
    passed = verify_tuned(tuned, train[0], args.long_horizon, bound_theta_u, summary)
    summary["status"] = "verified" if passed else "failed verification"
    write_outputs(args, "design.toml" if passed else "rejected-design.toml", tuned, summary)
    _print(args, summary)
    return 0 if passed else 1


def _print(args: argparse.Namespace, summary: dict[str, object]) -> None:
    if args.json:
        sys.stdout.write(json_text(summary, indent=None))
    else:
        print_summary(summary)
