"""The stages of ``srwnn reproduce``, each on the design it is given.

derive (the controller graphs), verify (:func:`srwnn.verification.checks.run_checks` on the
design, trajectory checks included where the registry says they apply, and the Theorem 1
verdict), simulate both paper scenarios and draw Figs. 4-7, the Table 1 Monte Carlo, the
sensitivity sweep (and, on the REMUS yaw plant, the ideal-controller floor and the rudder
authority), and the matched-case traces the report shows (V3 along case (a) over 60 s and
the attribution of case (c)). :func:`run_all` returns the summary (without ``elapsed`` and
``extras``).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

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
from srwnn.symbolic.design import Design
from srwnn.symbolic.laws.closed_loop import vdot3_function
from srwnn.symbolic.scenarios.catalog import paper_scenario
from srwnn.verification import checks
from srwnn.verification.proofs import theorem1
from srwnn.verification.trajectory import lyapunov, sampled


def one_line(exc: BaseException) -> str:
    """``Type: message`` of ``exc`` on one line (at most 300 characters)."""
    text = f"{type(exc).__name__}: {exc}".strip().splitlines()
    return text[0][:300] if text else type(exc).__name__


def design_parts(design: Design) -> dict[str, object]:
    """What the report's set-up states of the design's parts."""
    net, plant = design.approximator, design.plant
    return {"name": design.name, "plant": plant.name, "plant_kind": plant.kind,
            "plant_split": plant.options.get("split"), "network": net.name,
            "network_family": net.family, "n_A": net.n_A,
            "n_wavelets": net.options.get("n_wavelets"), "gradient": net.gradient,
            "modification": design.modification.describe(),
            "disturbance": design.disturbance is not None}


def external_checks(design: Design, quick: bool) -> dict[str, object]:
    """Every check that applies to ``design`` and its Theorem 1 verdict.

    Both modules ship with srwnn, so none is optional: one that raises while running is
    reported, never hidden: its error text lands in ``errors`` and counts as a failed check.
    """
    out: dict[str, object] = {"errors": {}, "checks": [], "skipped": [], "theorem1": None}
    try:
        results = checks.run_checks(design, quick=quick)
        out["checks"] = [c.to_dict() for c in results]
        out["skipped"] = [{"name": n, "reason": why} for n, why in results.skipped]
    except Exception as exc:  # a crash is a failure to report, not to swallow
        out["errors"]["srwnn.verification.checks.run_checks"] = one_line(exc)
    try:
        out["theorem1"] = theorem1.theorem1_verdict(design)
    except Exception as exc:
        out["errors"]["srwnn.verification.proofs.theorem1.theorem1_verdict"] = one_line(exc)
    return out


def matched_case_applies(design: Design) -> tuple[bool, str]:
    """Whether the registry runs the matched-teacher trajectory checks on ``design``, and
    its reason if not (the traces of the report follow the same rule)."""
    reasons = [c.scope.reason(design) for c in checks.registry() if c.trajectory]
    if any(not why for why in reasons):
        return True, ""
    return False, reasons[0] if reasons else "the check registry has no trajectory check"


def matched_traces(out: Path, design: Design, figures: dict[str, object]
                   ) -> dict[str, object]:
    """V3 of case (a) over 60 s (beta = 0, no limit) and the attribution of case (c), with
    and without the disturbance; draws ``v3.png``."""
    a_trace = lyapunov.continuous_matched_run(design.replace(beta=0.0, delta_max=math.inf),
                                              horizon=60.0)
    attribution = sampled.sampled_attribution(design)
    attribution_d = sampled.sampled_attribution(design, scenario=paper_scenario(True))
    figures["v3"] = plot_v3({
        "(a) continuous, beta = 0, no limit": (a_trace.t, a_trace.V3),
        "(c) sampled, the design's beta and limit": (attribution.trace.t,
                                                     attribution.trace.V3),
    }, out / "v3.png", overwrite=True)
    return {"applies": True, "case_a_60s_largest_increase": a_trace.largest_increase,
            "case_c": attribution.to_dict(),
            "case_c_with_disturbance": attribution_d.to_dict()}


def _verification(ext: dict[str, object]) -> list[dict[str, object]]:
    rows = [{"source": "srwnn.verification.checks", **c} for c in ext["checks"]]
    for where, err in ext["errors"].items():
        rows.append({"name": f"{where} ran", "passed": False, "figure": None,
                     "detail": err, "source": where})
    return rows


def run_all(out: Path, design: Design, seeds: int, sweep_seeds: int, quick: bool,
            progress: bool, say: Callable[[str], None]) -> dict[str, object]:
    """Every stage of the reproduction of ``design``; the summary (module docstring)."""
    timings: dict[str, float] = {}
    remus = is_remus_plant(design)

    def lap(name: str, t0: float) -> None:
        timings[name] = time.perf_counter() - t0
        say(f"{name}: {timings[name]:.1f} s")

    t0 = time.perf_counter()
    step = controller_step_function(design)
    rates = controller_rates_function(design)
    derived = {"step_function": step.name(), "rates_function": rates.name(),
               "n_A": int(step.size1_in(2)), "step_nodes": int(step.n_nodes()),
               "vdot3_function": int(vdot3_function(design).n_nodes())}
    lap("derive", t0)

    t0 = time.perf_counter()
    ext = external_checks(design, quick)
    lap("verify (proofs, checks, trajectories)", t0)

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
    ideal = ideal_floor(design) if remus else []
    physics = rudder_authority(design, paper_scenario(True)) if remus else None
    lap(f"sensitivity sweep, {sweep_seeds} seeds per point, ideal-controller floor", t0)

    t0 = time.perf_counter()
    applies, why = matched_case_applies(design)
    trajectory = (matched_traces(out, design, figures) if applies
                  else {"applies": False, "reason": why})
    lap("Lyapunov along trajectories (traces)", t0)

    verification = _verification(ext)
    sc = runs["with"].scenario
    return {
        "design": design.identity(),
        "parts": design_parts(design),
        "params": design.params.to_dict(),
        "scenario": {"name": "paper", "horizon": sc.horizon, "psi0": sc.psi0, "r0": sc.r0,
                     "substeps": sc.substeps},
        "derived": derived,
        "table1": table1,
        "seeds": seeds,
        "sweep_seeds": sweep_seeds,
        "sweep": sweep,
        "ideal": ideal,
        "physics": physics,
        "theorem1": ext["theorem1"],
        "external_errors": ext["errors"],
        "skipped": ext["skipped"],
        "trajectory": trajectory,
        "verification": verification,
        "failed": [v["name"] for v in verification if not v["passed"]],
        "figures": {k: Path(v).name for k, v in figures.items()},
        "timings": timings,
    }


__all__ = ["design_parts", "external_checks", "matched_case_applies", "matched_traces",
           "one_line", "run_all"]
