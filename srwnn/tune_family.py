"""``srwnn tune`` on held-out plants and with a trade-off front (issue 17, items 1 and 5).

- **Training plant**: the nominal plant by default, or a training family
  (``--train-family-size S --train-family-seed K``, the same family as ``--plant-family``
  with another seed: the held-out family is never seen).
- **Held out**: the tuned design and the start design on the held-out family
  (``--plant-family NAME --family-size N --family-seed K``) over ``--family-scenarios``
  (the four manoeuvres by default) and ``--family-seeds`` seeds of the initial weights, with
  the comparison's metrics (:mod:`srwnn.numeric.compare.family`); the tuned design's own
  no-network ablation, PID and ISMC (their rules at the tuned design's gains) beside it, and
  the issue's goal test. The training-vs-held-out table states both in the same metrics.
- **Trade-off** (``--pareto [W,...]``): one search per rudder-travel weight, the front of
  every feasible candidate, the design chosen by the stated rule
  (:mod:`srwnn.numeric.tuning.pareto`), a figure and a table.
"""

from __future__ import annotations

import argparse
import dataclasses
from collections.abc import Sequence

from srwnn.numeric.compare.family import family_rows, ratio_goal, run_design, summarise
from srwnn.numeric.simulate.measurement import Measurement
from srwnn.numeric.tuning.pareto import RULE, knee, non_dominated, write_pareto_figure
from srwnn.symbolic.design import Design
from srwnn.symbolic.plants.families import PlantFamily, get_family
from srwnn.symbolic.scenarios.catalog import Scenario, get_scenario

#: The manoeuvres of the held-out family by default (the issue's four).
FAMILY_SCENARIOS = ("zigzag", "steps", "sweep", "turn")

#: Seeds of the initial weights per member on the held-out family by default.
FAMILY_SEEDS = 4


def add_tune_family_arguments(parser: argparse.ArgumentParser) -> None:
    """The training family, the held-out family's manoeuvres and seeds, the robust objective
    and ``--pareto``."""
    g = parser.add_argument_group("training family, robust objective and trade-off front "
                                  "(issue 17)")
    g.add_argument("--train-family-size", type=int, default=None, metavar="S",
                   help="train on S members of --plant-family drawn with --train-family-seed "
                   "(default: the nominal plant)")
    g.add_argument("--train-family-seed", type=int, default=None, metavar="K",
                   help="seed of the training family (must differ from --family-seed)")
    g.add_argument("--family-scenarios", default=",".join(FAMILY_SCENARIOS),
                   metavar="S[,S...]", help="manoeuvres of the held-out family (default "
                   + ",".join(FAMILY_SCENARIOS) + ")")
    g.add_argument("--family-seeds", type=int, default=FAMILY_SEEDS, metavar="N",
                   help=f"seeds of the initial weights per held-out member (default "
                   f"{FAMILY_SEEDS})")
    g.add_argument("--baseline-nominal", default="design", choices=("design", "plant"),
                   help="the nominal model PID's and ISMC's rules read on the held-out family: "
                   "the design's (default) or the plant's own")
    g.add_argument("--decile-weight", type=float, default=0.0, metavar="RHO",
                   help="objective (1 - RHO) median + RHO worst decile of the runs' cost, "
                   "RHO in [0, 1] (default 0: the median)")
    g.add_argument("--pareto", nargs="?", const="", default=None, metavar="W[,W...]",
                   help="one search per rudder-travel weight W (default 0,0.03,0.1,0.3,1); "
                   "report the RMS vs rudder-travel front (pareto.png, a table) and choose the "
                   "knee (stated rule)")


def checked_family(args: argparse.Namespace, held: PlantFamily | None
                   ) -> tuple[PlantFamily | None, list[Scenario], int]:
    """The training family, the held-out family's manoeuvres and its seed count, checked.

    Raises
    ------
    ValueError
        Naming the option.
    """
    if not 0.0 <= args.decile_weight <= 1.0:
        raise ValueError(f"--decile-weight must lie in [0, 1], got {args.decile_weight!r}")
    if args.family_seeds < 1:
        raise ValueError(f"--family-seeds must be >= 1, got {args.family_seeds!r}")
    train = None
    if args.train_family_size is not None or args.train_family_seed is not None:
        if held is None:
            raise ValueError("--train-family-size/--train-family-seed need --plant-family")
        seed = 1 if args.train_family_seed is None else args.train_family_seed
        if seed == held.seed:
            raise ValueError(f"--train-family-seed must differ from --family-seed ({seed}): "
                             "the held-out family is never trained on")
        try:
            train = get_family(held.name, 10 if args.train_family_size is None
                               else args.train_family_size, seed)
        except ValueError as exc:
            raise ValueError(f"--train-family-size/--train-family-seed: {exc}") from None
    names = [s.strip() for s in args.family_scenarios.split(",") if s.strip()]
    if not names:
        raise ValueError("--family-scenarios must name at least one manoeuvre")
    try:
        scenarios = [get_scenario(n) for n in names]
    except ValueError as exc:
        raise ValueError(f"--family-scenarios: {exc}") from None
    if getattr(args, "horizon", None) is not None:  # --horizon shortens these too
        scenarios = [dataclasses.replace(s, horizon=args.horizon) for s in scenarios]
    return train, scenarios, args.family_seeds


def _pooled(design: Design, family: PlantFamily | None, scenarios: Sequence[Scenario],
            seeds: Sequence[int], meas: Measurement) -> dict[str, object]:
    runs: list = []
    for sc in scenarios:
        runs += run_design(design, family, sc, seeds, meas)
    return summarise(runs)


def held_out_family(tuned: Design, start: Design, *, family: PlantFamily,
                    train_family: PlantFamily | None, train: Sequence[Scenario],
                    train_seeds: Sequence[int], scenarios: Sequence[Scenario],
                    seeds: Sequence[int], meas: Measurement,
                    baseline_nominal: str = "design") -> dict[str, object]:
    """The held-out family's rows, the goal test and the training-vs-held-out table."""
    base = tuned.replace(plant=family.nominal) if baseline_nominal == "plant" else None
    rows = family_rows(tuned, family, scenarios, seeds, meas,
                       which=("srwnn", "backstepping", "pid", "ismc"),
                       extra={"start": start}, baseline_design=base)
    where = "training family" if train_family is not None else "nominal plant"
    table = []
    for label, design in (("tuned", tuned), ("start", start)):
        table.append({"design": label, "set": f"training ({where}, training manoeuvres)",
                      **_pooled(design, train_family, train, train_seeds, meas)})
    pooled = {r["controller"]: r for r in rows if r["scenario"] == "all"}
    for label, key in (("tuned", "srwnn"), ("start", "start")):
        table.append({"design": label, "set": "held-out family, its manoeuvres",
                      **{k: v for k, v in pooled[key].items()
                         if k not in ("controller", "label", "scenario")}})
    return {"family": family.describe(), "training_family": (None if train_family is None
                                                              else train_family.describe()),
            "measurement": meas.describe(), "scenarios": [s.name for s in scenarios],
            "seeds": list(seeds), "baseline_nominal": baseline_nominal, "rows": rows,
            "goal": ratio_goal(rows),
            "training_vs_held_out": table}


def pareto_choice(points: list[tuple[Design, object, dict, object]]) -> tuple[int, dict]:
    """The front of every feasible candidate and the chosen one (:data:`RULE`).

    ``points`` holds ``(base design, run set, gains, score)``; returns the chosen index and
    the report (front table, rule).

    Raises
    ------
    ValueError
        If no candidate was feasible.
    """
    if not points:
        raise ValueError("--pareto: no feasible candidate, no front")
    rms = [p[3].rms_median for p in points]
    tv = [p[3].tv_rate_median for p in points]
    front = non_dominated(rms, tv)
    chosen = knee(rms, tv, front)
    table = [{"gains": points[i][2], "rms_median_rad": rms[i], "tv_rate_median_rad_s": tv[i],
              "cost": points[i][3].cost, "chosen": i == chosen,
              "n_wavelets": points[i][0].approximator.options.get("n_wavelets")}
             for i in front]
    return chosen, {"rule": RULE, "n_candidates": len(points), "front": table,
                    "chosen": table[front.index(chosen)], "rms": rms, "tv": tv,
                    "front_index": front, "chosen_index": chosen}


def write_pareto(report: dict, path: object, title: str, overwrite: bool) -> None:
    """``pareto.png`` of :func:`pareto_choice`'s report."""
    write_pareto_figure(report["rms"], report["tv"], report["front_index"],
                        report["chosen_index"], path, title, overwrite=overwrite)


def strip_points(report: dict) -> dict:
    """The report without the per-candidate lists (for JSON)."""
    return {k: v for k, v in report.items() if k not in ("rms", "tv", "front_index",
                                                         "chosen_index")}


__all__ = ["FAMILY_SCENARIOS", "FAMILY_SEEDS", "add_tune_family_arguments",
           "checked_family", "held_out_family", "pareto_choice", "strip_points",
           "write_pareto"]
