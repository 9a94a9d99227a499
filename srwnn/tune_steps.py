"""The steps of ``srwnn tune`` around the search: the held-out run sets, the verification of
the tuned design and the files it writes (the proved-bound constraint is an option's,
:func:`srwnn.tune_options.max_bound_constraint`)."""

from __future__ import annotations

import argparse
import dataclasses

from srwnn.numeric.files import write_json
from srwnn.numeric.tuning.files import write_design
from srwnn.symbolic.design import Design
from srwnn.tune_report import tune_table


def run_checks_quick(design: Design) -> list:
    from srwnn.verification.checks import run_checks

    return run_checks(design, quick=True)



def held_out_sets(design: Design, train: list, held: list, names: tuple, seeds: list,
                   meas: object = None) -> list:
    from srwnn.numeric.tuning.search import run_set

    sets = [("held-out seeds", run_set(design, train, seeds, names, measurement=meas))]
    starts = [dataclasses.replace(s, psi0=s.psi0 + off) for s in train for off in (0.5, -0.5)]
    labels = [f"{s.name} psi0{off:+g}" for s in train for off in (0.5, -0.5)]
    sets.append(("held-out starts (psi0 +/- 0.5 rad)",
                 run_set(design, starts, seeds, names, labels, measurement=meas)))
    if held:
        sets.append(("held-out manoeuvres", run_set(design, held, seeds, names,
                                                    measurement=meas)))
    return sets



def verify_tuned(tuned: Design, scenario: object, long_horizon: float, bound_theta_u: bool,
            summary: dict[str, object]) -> bool:
    """The checks (quick) and the long-horizon rollout of the tuned design, into ``summary``."""
    from srwnn.numeric.tuning.long_horizon import long_horizon_check

    feas = summary["feasibility"]
    if not feas["feasible_found"]:  # nothing to verify: no candidate met the constraints
        summary["verification"] = {"checks": 0, "failed_checks": [], "passed": False,
                                   "long_horizon": {"passed": False, "detail": "not run"},
                                   "detail": "no feasible candidate (constraints above)"}
        return False
    checks = run_checks_quick(tuned)
    long = long_horizon_check(tuned, scenario, long_horizon,
                                     bound_theta_u=bound_theta_u)
    failed = [c.name for c in checks if not c.passed]
    passed = not failed and bool(long["passed"])
    summary["verification"] = {"checks": len(checks), "failed_checks": failed,
                               "long_horizon": long, "passed": passed}
    return passed



def write_outputs(args: argparse.Namespace, name: str, tuned: Design, summary: dict[str, object],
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


__all__ = ["held_out_sets", "run_checks_quick", "verify_tuned",
           "write_outputs"]
