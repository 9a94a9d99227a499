"""`srwnn reproduce`: the main job."""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from srwnn.options import add_design_arguments, check_period, design_from_args

if TYPE_CHECKING:  # heavy imports stay inside the functions (srwnn --help stays fast)
    from srwnn.symbolic.design import Design

#: Marker file: a folder holding it was written by ``srwnn reproduce`` and may be refreshed.
MARKER = ".srwnn-reproduce"

HELP = "the main job: derive, verify, simulate both scenarios, Monte Carlo, figures, report"
DESCRIPTION = """\
Reproduce Section IV of the paper and write DIR/report.md: build the controller (derive),
run the exact proofs and checks (verify), simulate the paper scenario with and without the
disturbance d_r = r sin(5 t), run Table 1 as a Monte Carlo over seeds of the initial weights
(median and 5-95 % band beside the paper's 0.0071 / 0.0079), sweep lambda1, the rudder
limit's unit (0.5 rad, 0.5 deg, none) and the plant split, check Lyapunov's V3 along
trajectories of the matched case, and draw Figs. 4-7 (eight panels), delta_u_hat(t) and
V3(t). About 20 s on two free cores (the sweep is most of it).

example:
  srwnn reproduce --out results/

DIR also gets summary.json (every figure of the report; keys: table1 {with, without}:
median, p05, p95, n, diverged, seed0, paper; sweep (bands over all seeds, a diverged seed
counted as an infinite MSE); ideal (the ideal-controller floor against T); physics (peak
reference yaw rate, cross-flow drag there, rudder authority B delta_max); theorem1;
trajectory {case_a, case_b, case_c}; verification (name, passed, figure, source); failed;
timings), run_with.csv, run_without.csv, montecarlo_with.json, montecarlo_without.json and
the PNG files.

The design is the paper's unless --design FILE or the design options say otherwise; the
plant-split sweep and the REMUS diagnostics (ideal floor, rudder authority) run on the REMUS
yaw plant only.

A non-empty DIR that srwnn reproduce did not write is refused (exit 2) unless --force (which
needs an explicit --out); its own output (marked by .srwnn-reproduce) is refreshed. While it
runs, DIR holds a file INCOMPLETE, removed when everything is written: an interrupted run
leaves it (and no report.md or summary.json of an earlier run). Every file is written
atomically; summary.json is strict JSON (null for a missing or infinite figure). Exit status
1 if a check ran and failed (the report is written first and says which).
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--out", type=Path, default=None,
                        help="output folder (default results)")
    parser.add_argument("--force", action="store_true",
                        help="write into a non-empty folder not written by srwnn reproduce "
                             "(only with --out)")
    parser.add_argument("--seeds", type=int, default=100,
                        help="seeds of the Table 1 Monte Carlo (default 100)")
    parser.add_argument("--sweep-seeds", type=int, default=50,
                        help="seeds per point of the sensitivity sweep (default 50)")
    parser.add_argument("--compare-seeds", type=int, default=20, metavar="N",
                        help="seeds of the 6-DOF controller comparison (default 20)")
    parser.add_argument("--quick", action="store_true",
                        help="short verification horizons (a smoke run, not the report)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    add_design_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Run the reproduction; exit 1 if any check that ran failed."""
    from srwnn.cli import CLIError
    from srwnn.commands.simulate import check_seeds
    from srwnn.numeric.files import json_text

    if args.force and args.out is None:
        raise CLIError("--force needs an explicit --out (it allows writing into a foreign "
                       "folder)")
    out = Path("results") if args.out is None else args.out
    design = design_from_args(args)
    check_period(design)
    for opt, n in (("--seeds", args.seeds), ("--sweep-seeds", args.sweep_seeds),
                   ("--compare-seeds", args.compare_seeds)):
        try:
            check_seeds(n, design.network.n_A)
        except ValueError as exc:
            raise ValueError(str(exc).replace("--seeds", opt)) from None
    summary = reproduce(
        out, design, seeds=args.seeds, sweep_seeds=args.sweep_seeds, quick=args.quick,
        compare_seeds=args.compare_seeds, force=args.force, progress=sys.stderr.isatty(),
        log=lambda msg: print(f"srwnn reproduce: {msg}", file=sys.stderr),
    )
    t1 = summary["table1"]
    if args.json:
        sys.stdout.write(json_text({"table1": t1, "failed": summary["failed"],
                                    "report": str(out / "report.md")}, indent=None))
    else:
        for key in ("with", "without"):
            r = t1[key]
            print(f"MSE(E1) {key} disturbance: median {r['median']:.4g} "
                  f"[{r['p05']:.4g}, {r['p95']:.4g}] over {r['n']} seeds (paper {r['paper']})")
        print(f"report: {out / 'report.md'}")
    if summary["failed"]:
        print("srwnn reproduce: failed checks: " + "; ".join(summary["failed"]),
              file=sys.stderr)
        return 1
    return 0


def prepare_output(out: Path, force: bool, say: Callable[[str], None] | None = None) -> Path:
    """Create ``out`` or accept it if it is empty, ours (marker) or ``force`` is given.

    Replacing an earlier reproduction (or writing into a foreign folder with ``force``) is
    announced through ``say``, never silent. An earlier reproduction's ``report.md`` and
    ``summary.json`` are removed first, so an interrupted refresh never shows the old report
    beside new data.

    Raises
    ------
    FileExistsError
        ``out`` is a non-empty folder not written by ``srwnn reproduce`` (or a file).
    """
    from srwnn.numeric.files import prepare_folder

    out = Path(out)
    state = prepare_folder(out, MARKER, force=force, owner="srwnn reproduce",
                           hint="--force")
    if state == "ours":
        for name in ("report.md", "summary.json"):
            (out / name).unlink(missing_ok=True)
    if say is not None and state != "new":
        what = "an earlier reproduction" if state == "ours" else "other files (--force)"
        say(f"{out} holds {what}; its report, figures and data are replaced")
    return out


def _external_checks(design: Design, quick: bool) -> dict[str, object]:
    """The verification checks and the Theorem 1 verdict.

    Both modules ship with srwnn, so none is optional: one that fails to import, or that
    raises while running, is reported, never hidden: its error text lands in ``errors`` and
    counts as a failed check.
    """
    from srwnn.numeric.diagnostics import is_remus_plant

    out: dict[str, object] = {"errors": {}, "checks": [], "theorem1": None}
    # The paper's design is its params on the REMUS plant; another design is passed whole.
    target = design.params if (design.is_srwnn and is_remus_plant(design)) else design
    try:
        from srwnn.verification.checks import run_checks

        # the trajectory checks run below, at the report's own horizons
        out["checks"] = [c.to_dict() for c in run_checks(target, quick=quick,
                                                          trajectory=False)]
    except Exception as exc:  # a crash is a failure to report, not to swallow
        out["errors"]["srwnn.verification.checks.run_checks"] = _one_line(exc)
    try:
        from srwnn.verification.proofs.theorem1 import theorem1_verdict

        out["theorem1"] = theorem1_verdict(target)
    except Exception as exc:
        out["errors"]["srwnn.verification.proofs.theorem1.theorem1_verdict"] = _one_line(exc)
    return out


def _one_line(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".strip().splitlines()
    return text[0][:300] if text else type(exc).__name__


def reproduce(
    out: str | Path,
    design: Design | None = None,
    *,
    seeds: int = 100,
    sweep_seeds: int = 50,
    quick: bool = False,
    compare_seeds: int = 20,
    force: bool = False,
    progress: bool = False,
    log: Callable[[str], None] | None = None,
) -> dict[str, object]:
    """Run the whole reproduction and write ``out/report.md``, figures and ``summary.json``.

    Parameters
    ----------
    out : path
        Output folder; refused if non-empty and not ours unless ``force``.
    design : Design or ControllerParams, optional
        ``paper_design()`` by default.
    seeds : int
        Seeds of the Table 1 Monte Carlo (>= 1; the report uses 100).
    sweep_seeds : int
        Seeds per point of the sensitivity sweep.
    quick : bool
        Shorter verification horizons (for tests); the drift study of the robust
        modifications runs 600 s instead of 1 h.
    compare_seeds : int
        Seeds of the 6-DOF controller comparison (paper design only).
    progress : bool
        Progress bars on stderr.
    log : callable, optional
        Receives one line per stage.

    Returns
    -------
    dict
        The summary also written to ``summary.json``; ``"failed"`` lists checks that ran and
        failed.
    """
    from srwnn.numeric.files import (
        atomic_write_text,
        folder_lock,
        incomplete_marker,
        write_json,
    )
    from srwnn.symbolic.design import as_design

    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise ValueError(f"seeds must be an integer >= 1, got {seeds!r}")
    if isinstance(sweep_seeds, bool) or not isinstance(sweep_seeds, int) or sweep_seeds < 1:
        raise ValueError(f"sweep_seeds must be an integer >= 1, got {sweep_seeds!r}")
    design = as_design(design)
    say = log or (lambda _msg: None)
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"{out} exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    # One reproduction at a time per folder: a second one fails at once, never interleaves.
    with folder_lock(out, wait=False):
        prepare_output(out, force, say)
        with incomplete_marker(out, "srwnn reproduce"):
            summary = _run_all(out, design, seeds, sweep_seeds, quick, progress, say)
            summary["extras"] = _extras(out, design, seeds, compare_seeds, quick, progress,
                                        say, summary)
            summary["elapsed"] = time.perf_counter() - t_start
            from srwnn.reproduction.report import render_report

            atomic_write_text(out / "report.md", render_report(summary), overwrite=True)
            write_json(out / "summary.json", summary, overwrite=True)
    say(f"report: {out / 'report.md'} ({summary['elapsed']:.1f} s)")
    return summary


def _extras(out: Path, design: Design, seeds: int, compare_seeds: int, quick: bool,
            progress: bool, say: Callable[[str], None], summary: dict) -> dict[str, object]:
    """The robust-modification and 6-DOF comparison sections (the paper's design only)."""
    from srwnn.numeric.diagnostics import is_remus_plant
    from srwnn.reproduction.extras import comparison_section, robust_stage

    if not (design.is_srwnn and is_remus_plant(design)
            and design.params.modification == "none"):
        return {}
    extras: dict[str, object] = {}
    t0 = time.perf_counter()
    md, data = robust_stage(out, design.params, horizon=600.0 if quick else 3600.0,
                            seeds=min(seeds, 100), progress=progress)
    extras["robust"] = {"markdown": md, **data}
    summary["timings"]["robust modifications"] = time.perf_counter() - t0
    say(f"robust modifications: {summary['timings']['robust modifications']:.1f} s")
    t0 = time.perf_counter()
    md, data = comparison_section(out, compare_seeds, progress=progress, say=say)
    extras["compare_6dof"] = {"markdown": md, **data}
    summary["timings"]["6-DOF comparison"] = time.perf_counter() - t0
    say(f"6-DOF comparison: {summary['timings']['6-DOF comparison']:.1f} s")
    return extras


def _run_all(out: Path, design: Design, seeds: int, sweep_seeds: int, quick: bool,
             progress: bool, say: Callable[[str], None]) -> dict[str, object]:
    """Every stage of the reproduction; returns the summary (without ``elapsed``)."""
    from srwnn.numeric.diagnostics import (
        PAPER_TABLE1,
        ideal_floor,
        is_remus_plant,
        mc_band,
        rudder_authority,
        sensitivity_sweep,
        sweep_bands,
    )
    from srwnn.numeric.plots.paper import plot_section_iv, plot_sensitivity, plot_v3
    from srwnn.numeric.simulate.run import monte_carlo, simulate
    from srwnn.symbolic.controller import controller_rates_function, controller_step_function
    from srwnn.symbolic.laws.error_dynamics import vdot3_function
    from srwnn.symbolic.scenarios.catalog import paper_scenario
    from srwnn.verification.trajectory.lyapunov import (
        check_boundary_layer_bound,
        check_continuous_decrease,
        check_sampling_remainder,
        continuous_matched_run,
        flipped_adaptation_graph,
        sampled_attribution,
    )

    timings: dict[str, float] = {}
    params = design.params
    remus = is_remus_plant(design)

    def lap(name: str, t0: float) -> None:
        timings[name] = time.perf_counter() - t0
        say(f"{name}: {timings[name]:.1f} s")

    t0 = time.perf_counter()
    step = controller_step_function(design)
    rates = controller_rates_function(design)
    derived = {"step_function": step.name(), "rates_function": rates.name(),
               "n_A": int(step.size1_in(2)), "step_nodes": int(step.n_nodes())}
    derived["vdot3_function"] = int(vdot3_function(params).n_nodes())
    lap("derive", t0)

    t0 = time.perf_counter()
    ext = _external_checks(design, quick)
    lap("verify (proofs and checks)", t0)

    t0 = time.perf_counter()
    runs = {key: simulate(design, paper_scenario(key == "with"), seed=0)
            for key in ("without", "with")}
    for key, res in runs.items():
        res.to_csv(out / f"run_{key}.csv", overwrite=True)
    figures = plot_section_iv(runs["without"], runs["with"], out, overwrite=True)
    lap("simulate both scenarios and draw Figs. 4-7", t0)

    t0 = time.perf_counter()
    table1 = {}
    for key in ("with", "without"):
        mc = monte_carlo(design, paper_scenario(key == "with"), seeds, progress=progress)
        mc.to_json(out / f"montecarlo_{key}.json", overwrite=True)
        table1[key] = {**mc_band(mc), "seed0": runs[key].mse,
                       "seed0_max_abs_delta": runs[key].max_abs_delta,
                       "seed0_saturated_fraction": runs[key].saturated_fraction,
                       "paper": PAPER_TABLE1[key]}
    lap(f"Monte Carlo, {seeds} seeds x 2 scenarios", t0)

    t0 = time.perf_counter()
    sweep = sensitivity_sweep(design, sweep_seeds)
    for split in dict.fromkeys(r["plant_split"] for r in sweep):
        x, bands = sweep_bands(sweep, split)
        figures[f"sensitivity_{split}"] = plot_sensitivity(
            x, bands, f"lambda1 (plant split '{split}', with d_r)",
            out / f"sensitivity_{split}.png", paper=PAPER_TABLE1["with"], overwrite=True)
    ideal = ideal_floor() if remus else []
    physics = rudder_authority(design, paper_scenario(True)) if remus else None
    lap(f"sensitivity sweep, {sweep_seeds} seeds per point, ideal-controller floor", t0)

    t0 = time.perf_counter()
    horizon = 5.0 if quick else 20.0
    traj_checks = [check_continuous_decrease(params, horizon=horizon),
                   check_boundary_layer_bound(params, horizon=horizon),
                   check_sampling_remainder(params)]
    flipped = [check_continuous_decrease(params, horizon=horizon,
                                         design=flipped_adaptation_graph),
               check_boundary_layer_bound(params, horizon=horizon,
                                          design=flipped_adaptation_graph),
               check_sampling_remainder(params, design=flipped_adaptation_graph)]
    attribution = sampled_attribution(params)
    attribution_with_d = sampled_attribution(params, scenario=paper_scenario(True))
    a_trace = continuous_matched_run(params.replace(beta=0.0, delta_max=math.inf),
                                     horizon=60.0)
    figures["v3"] = plot_v3({
        "(a) continuous, beta = 0, no limit": (a_trace.t, a_trace.V3),
        "(c) sampled, Table 1 (beta 0.7, 0.5 rad)": (attribution.trace.t,
                                                     attribution.trace.V3),
    }, out / "v3.png", overwrite=True)
    lap("Lyapunov along trajectories", t0)

    verification: list[dict[str, object]] = []
    for c in ext["checks"]:
        verification.append({"source": "srwnn.verification.checks", **c})
    for c in traj_checks:
        verification.append({**c.to_dict(), "source": "srwnn.verification.trajectory.lyapunov"})
    for c in flipped:
        verification.append({
            "name": f"{c.name} rejects a flipped adaptation sign",
            "passed": not c.passed, "figure": c.figure, "detail": c.detail,
            "source": "srwnn.verification.trajectory.lyapunov (wrong design)",
        })
    if ext["theorem1"] is not None:
        verification.append({"name": "Theorem 1 proofs (sympy)",
                             "passed": bool(ext["theorem1"]["proved"]), "figure": math.nan,
                             "detail": ext["theorem1"]["applies"],
                             "source": "srwnn.verification.proofs.theorem1"})
    for where, err in ext["errors"].items():
        verification.append({"name": f"{where} ran", "passed": False, "figure": math.nan,
                             "detail": err, "source": where})
    failed = [v["name"] for v in verification if not v["passed"]]
    return {
        "params": params.to_dict(),
        "scenario": {"name": "paper", "horizon": runs["with"].scenario.horizon,
                     "psi0": runs["with"].scenario.psi0, "r0": runs["with"].scenario.r0,
                     "substeps": runs["with"].scenario.substeps},
        "derived": derived,
        "table1": table1,
        "seeds": seeds,
        "sweep_seeds": sweep_seeds,
        "sweep": sweep,
        "ideal": ideal,
        "physics": physics,
        "theorem1": ext["theorem1"],
        "external_errors": ext["errors"],
        "trajectory": {
            "case_a": traj_checks[0].to_dict(), "case_b": traj_checks[1].to_dict(),
            "case_c_check": traj_checks[2].to_dict(),
            "case_a_60s_largest_increase": a_trace.largest_increase,
            "case_c": attribution.to_dict(), "case_c_with_disturbance":
                attribution_with_d.to_dict(),
        },
        "verification": verification,
        "failed": failed,
        "figures": {k: Path(v).name for k, v in figures.items()},
        "timings": timings,
    }
