"""`srwnn tune`: design by search (CMA-ES on Dask), verified before it is written."""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time

from tqdm import tqdm

from srwnn.numeric.files import folder_lock, json_text, refuse_overwrite, write_json
from srwnn.numeric.tuning import gains
from srwnn.numeric.tuning.files import write_design
from srwnn.options import add_design_arguments, out_folder
from srwnn.symbolic.design import Design
from srwnn.tune_options import checked_options, max_bound_constraint
from srwnn.tune_report import print_summary, tune_table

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


def _run_checks(design: Design) -> list:
    from srwnn.verification.checks import run_checks

    return run_checks(design, quick=True)


def _held_out_sets(design: Design, train: list, held: list, names: tuple, seeds: list
                   ) -> list:
    from srwnn.numeric.tuning.search import run_set

    sets = [("held-out seeds", run_set(design, train, seeds, names))]
    starts = [dataclasses.replace(s, psi0=s.psi0 + off) for s in train for off in (0.5, -0.5)]
    labels = [f"{s.name} psi0{off:+g}" for s in train for off in (0.5, -0.5)]
    sets.append(("held-out starts (psi0 +/- 0.5 rad)",
                 run_set(design, starts, seeds, names, labels)))
    if held:
        sets.append(("held-out manoeuvres", run_set(design, held, seeds, names)))
    return sets


#: Files ``srwnn tune`` writes into ``--out`` (each refused if present, unless ``--force``).
OUTPUTS = ("design.toml", "rejected-design.toml", "best-so-far.toml", "tune.json")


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
    with dask_client(args.scheduler, args.workers) as client:
        n_workers = len(client.scheduler_info()["workers"])
        ev = DaskEvaluator(client, batch_size=opts["batch"])
        bar = tqdm(total=budget * len(bases), disable=args.no_progress, unit="eval",
                   desc="tune", leave=False)
        searches = []
        try:
            for k, base in enumerate(bases):  # the outer loop over N_w
                runs = tuning.run_set(base, train, range(args.train_seeds), names)
                guard = tuning.run_set(base, longs, range(min(2, args.train_seeds)), names)
                ev.warm(runs)
                ev.warm(guard)

                def progress(done: int, best: float, k: int = k) -> None:
                    bar.n = k * budget + done
                    bar.set_postfix(best=f"{best:.5g}")

                res = tuning.search(base, runs, ev, budget=budget, seed=args.seed,
                                    tv_weight=w, popsize=args.popsize, guard=guard,
                                    bound_theta_u=bound_theta_u, constraint=constraint,
                                    bounds=bounds, progress=progress)
                searches.append((base, runs, res))
                if res.interrupted:
                    break
        finally:
            bar.close()
        feasible = [x for x in searches if x[2].feasible_found]
        base, runs, res = min(feasible or searches[-1:], key=lambda x: x[2].best.cost)
        res.interrupted = searches[-1][2].interrupted
        tuned = base.replace(**res.best_gains).replace(name=f"{given.name} (tuned)")
        # the start point: the given design's gains (Table 1 for the paper's), unless
        # --bounds excluded them; after Ctrl-C no more work: the user asked to stop
        train_start = (res.start if res.interrupted
                       else tuning.evaluate_design(base, runs, ev, w))
        held_rows = []
        if not res.interrupted:
            for label, rs in _held_out_sets(base, train, held, names, hold_seeds):
                held_rows.append({"set": label, "manoeuvres": list(rs.labels),
                                  "n_runs": rs.n_runs,
                                  "tuned": tuning.evaluate_design(tuned, rs, ev, w).to_dict(),
                                  "table1": tuning.evaluate_design(base, rs, ev, w).to_dict()})
    summary: dict[str, object] = {
        "design": given.identity(), "tuned_design": tuned.identity(),
        "plant": given.plant.name, "scenarios": opts["train_names"],
        "modification": given.modification.name,
        "objective": tuning.objective_text(w), "units": "RMS(E1) rad, MSE rad^2, TV rad/s",
        "tv_weight_s": w, "seed": args.seed, "budget": budget,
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
        "feasibility": {"long_horizon_s": args.long_horizon, "seeds": list(guard.seeds),
                        "judged": ["A_hat", "theta_u_hat"] if bound_theta_u else ["A_hat"],
                        "tolerance": 0.05, "rejected_unbounded": res.rejected_unbounded,
                        "table1_feasible": res.start_feasible,
                        "feasible_found": res.feasible_found},
    }
    if res.interrupted:
        summary["status"] = "interrupted (best so far, not verified)"
        _write(args, "best-so-far.toml", tuned, summary, with_json=False)
        _print(args, summary)
        where = f"; best design so far in {args.out / 'best-so-far.toml'} (not verified)" \
            if args.out is not None else ""
        print(f"srwnn tune: interrupted{where}", file=sys.stderr)
        return 130
    passed = _verify(tuned, train[0], args.long_horizon, bound_theta_u, summary)
    summary["status"] = "verified" if passed else "failed verification"
    _write(args, "design.toml" if passed else "rejected-design.toml", tuned, summary)
    _print(args, summary)
    return 0 if passed else 1


def _print(args: argparse.Namespace, summary: dict[str, object]) -> None:
    if args.json:
        sys.stdout.write(json_text(summary, indent=None))
    else:
        print_summary(summary)


def _verify(tuned: Design, scenario: object, long_horizon: float, bound_theta_u: bool,
            summary: dict[str, object]) -> bool:
    """The checks (quick) and the long-horizon rollout of the tuned design, into ``summary``."""
    from srwnn.numeric.tuning import search as tuning

    feas = summary["feasibility"]
    if not feas["feasible_found"]:  # nothing to verify: no candidate met the constraints
        summary["verification"] = {"checks": 0, "failed_checks": [], "passed": False,
                                   "long_horizon": {"passed": False, "detail": "not run"},
                                   "detail": "no feasible candidate (constraints above)"}
        return False
    checks = _run_checks(tuned)
    long = tuning.long_horizon_check(tuned, scenario, long_horizon,
                                     bound_theta_u=bound_theta_u)
    failed = [c.name for c in checks if not c.passed]
    passed = not failed and bool(long["passed"])
    summary["verification"] = {"checks": len(checks), "failed_checks": failed,
                               "long_horizon": long, "passed": passed}
    return passed


def _write(args: argparse.Namespace, name: str, tuned: Design, summary: dict[str, object],
           *, with_json: bool = True) -> None:
    """The design file (the format of ``--design FILE``) and tune.json, into ``--out``."""
    if args.out is None:
        return
    summary["design_file"] = str(args.out / name)
    # refused up front unless --force, and the folder is locked since: overwrite is safe
    write_design(args.out / name, tuned, tune_table(summary),
                 header="srwnn design file written by `srwnn tune`", overwrite=True)
    if with_json:
        write_json(args.out / "tune.json", summary, overwrite=True)
