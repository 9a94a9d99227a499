"""The reproduction of Section IV: run everything and write ``DIR/report.md``.

:func:`reproduce` derives and verifies the design, simulates both paper scenarios, runs the
Table 1 Monte Carlo and a sensitivity sweep, checks V3 along trajectories, draws the figures
and writes the report (figures embedded, Table 1 beside the paper's numbers, the Theorem 1
finding, the verification table) plus ``summary.json``. :func:`render_report` turns the
summary into Markdown and nothing else.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # heavy imports stay inside the functions (srwnn --help stays fast)
    from srwnn.symbolic.params import ControllerParams
    from srwnn.symbolic.scenarios import Scenario

#: Marker file: a folder holding it was written by ``srwnn reproduce`` and may be refreshed.
MARKER = ".srwnn-reproduce"

#: Table 1 of the paper.
PAPER_TABLE1 = {"with": 0.0071, "without": 0.0079, "n_wavelets": 1, "T": 0.1, "beta": 0.7}

#: Sensitivity sweep axes.
SWEEP_LAMBDA1 = (1e-4, 1e-3, 1e-2, 1e-1, 1.0, 10.0)
SWEEP_SATURATION = {"0.5 rad": 0.5, "0.5 deg": math.radians(0.5), "none": math.inf}
SWEEP_SPLITS = ("linear", "exact", "zero")

#: Sampling periods of the ideal-controller diagnostic.
IDEAL_PERIODS = (0.1, 0.05, 0.01, 0.001)


def ideal_floor(periods: tuple[float, ...] = IDEAL_PERIODS) -> list[dict[str, object]]:
    """MSE(E1) of the ideal controller against the sampling period (no d_r).

    Ideal: the controller knows the plant exactly (``plant_split="exact"``, so Omega = 0), no
    rudder limit, the SRWNN starts with zero output (a = m = w = 0, d = 0.5, theta = 0) and
    adaptation is off (lambda1 = lambda2 = 1e-12). What is left is the transient of eqs.
    (12)-(24) from the chosen initial state at K1 = 0.5, K2 = 0.3, plus what the zero-order
    hold costs against the stiff cross-flow drag. One RK4 substep per 10 ms (at least one per
    sample). A diagnostic for the notes, not a tuning.
    """
    import numpy as np

    from srwnn.numeric.simulate import simulate
    from srwnn.symbolic.controller import controller_layout
    from srwnn.symbolic.params import ControllerParams
    from srwnn.symbolic.scenarios import paper_scenario

    rows = []
    for linear in (False, True):
        for T in periods:
            p = ControllerParams(plant_split="linear" if linear else "exact",
                                 delta_max=math.inf, lambda1=1e-12, lambda2=1e-12, T=T)
            lay = controller_layout(p)
            A0 = lay.pack(a=np.zeros(lay.n_inputs), m=np.zeros(lay.n_pairs),
                          d=np.full(lay.n_pairs, 0.5), theta=np.zeros(lay.n_pairs),
                          w=np.zeros(lay.n_wavelets))
            sc = replace(paper_scenario(False), substeps=max(1, int(round(T / 0.01))))
            rows.append({"plant_split": p.plant_split, "T": T,
                         "mse": simulate(p, sc, A0=A0).mse})
    return rows


def prepare_output(out: Path, force: bool, say: Callable[[str], None] | None = None) -> Path:
    """Create ``out`` or accept it if it is empty, ours (marker) or ``force`` is given.

    Replacing an earlier reproduction (or writing into a foreign folder with ``force``) is
    announced through ``say``, never silent.

    Raises
    ------
    FileExistsError
        ``out`` is a non-empty folder not written by ``srwnn reproduce`` (or a file).
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"--out {out} exists and is not a folder")
    if out.is_dir() and any(out.iterdir()) and not (out / MARKER).exists() and not force:
        raise FileExistsError(
            f"--out {out} is a non-empty folder not written by srwnn reproduce; "
            "pass --force to write into it"
        )
    if say is not None and out.is_dir() and any(out.iterdir()):
        what = "an earlier reproduction" if (out / MARKER).exists() else "other files (--force)"
        say(f"{out} holds {what}; its report, figures and data are replaced")
    out.mkdir(parents=True, exist_ok=True)
    (out / MARKER).write_text("written by srwnn reproduce\n")
    return out


def _band(mc) -> dict[str, object]:
    """MSE band over all seeds of a Monte Carlo, a diverged seed counted as an infinite MSE.

    Over the survivors alone, a cell where most seeds diverge would show the small median of
    the few that did not (and could be picked as the sweep's best).
    """
    from srwnn.numeric.simulate import percentile_band

    p05, median, p95 = percentile_band(mc.mse, len(mc.diverged))
    return {"median": median, "p05": p05, "p95": p95,
            "n": int(mc.seeds.size), "diverged": len(mc.diverged),
            "saturated_fraction_median": (float(_median(mc.saturated_fraction))
                                          if mc.seeds.size else math.nan)}


def _median(a) -> float:
    import numpy as np

    return float(np.median(a))


def _external_checks(quick: bool) -> dict[str, object]:
    """Issue 3's checks and the Theorem 1 verdict.

    Both modules ship with srwnn, so none is optional: one that fails to import, or that
    raises while running, is reported, never hidden: its error text lands in ``errors`` and
    counts as a failed check.
    """
    out: dict[str, object] = {"errors": {}, "checks": [], "theorem1": None}
    try:
        from srwnn.verification.checks import run_checks

        # the trajectory checks run below, at the report's own horizons
        out["checks"] = [c.to_dict() for c in run_checks(quick=quick, trajectory=False)]
    except Exception as exc:  # a crash is a failure to report, not to swallow
        out["errors"]["srwnn.verification.checks.run_checks"] = _one_line(exc)
    try:
        from srwnn.verification.proofs import theorem1_verdict

        out["theorem1"] = theorem1_verdict()
    except Exception as exc:
        out["errors"]["srwnn.verification.proofs.theorem1_verdict"] = _one_line(exc)
    return out


def _one_line(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".strip().splitlines()
    return text[0][:300] if text else type(exc).__name__


def reproduce(
    out: str | Path,
    *,
    seeds: int = 100,
    sweep_seeds: int = 50,
    quick: bool = False,
    force: bool = False,
    progress: bool = False,
    log: Callable[[str], None] | None = None,
) -> dict[str, object]:
    """Run the whole reproduction and write ``out/report.md``, figures and ``summary.json``.

    Parameters
    ----------
    out : path
        Output folder; refused if non-empty and not ours unless ``force``.
    seeds : int
        Seeds of the Table 1 Monte Carlo (>= 1; the report uses 100).
    sweep_seeds : int
        Seeds per point of the sensitivity sweep.
    quick : bool
        Shorter verification horizons (for tests).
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
    import numpy as np

    from srwnn.numeric.plots import plot_section_iv, plot_sensitivity, plot_v3
    from srwnn.numeric.simulate import monte_carlo, simulate
    from srwnn.symbolic.controller import controller_rates_function, controller_step_function
    from srwnn.symbolic.error_dynamics import vdot3_function
    from srwnn.symbolic.params import ControllerParams
    from srwnn.symbolic.scenarios import paper_scenario
    from srwnn.verification.trajectory import (
        check_boundary_layer_bound,
        check_continuous_decrease,
        check_sampling_remainder,
        continuous_matched_run,
        flipped_adaptation_graph,
        sampled_attribution,
    )

    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise ValueError(f"seeds must be an integer >= 1, got {seeds!r}")
    if isinstance(sweep_seeds, bool) or not isinstance(sweep_seeds, int) or sweep_seeds < 1:
        raise ValueError(f"sweep_seeds must be an integer >= 1, got {sweep_seeds!r}")
    say = log or (lambda _msg: None)
    out = prepare_output(Path(out), force, say)
    t_start = time.perf_counter()
    timings: dict[str, float] = {}
    params = ControllerParams()

    def lap(name: str, t0: float) -> None:
        timings[name] = time.perf_counter() - t0
        say(f"{name}: {timings[name]:.1f} s")

    t0 = time.perf_counter()
    step = controller_step_function(params)
    rates = controller_rates_function(params)
    derived = {"step_function": step.name(), "rates_function": rates.name(),
               "n_A": int(step.size1_in(2)), "step_nodes": int(step.n_nodes())}
    derived["vdot3_function"] = int(vdot3_function(params).n_nodes())
    lap("derive", t0)

    t0 = time.perf_counter()
    ext = _external_checks(quick)
    lap("verify (proofs and checks)", t0)

    t0 = time.perf_counter()
    runs = {key: simulate(params, paper_scenario(key == "with"), seed=0)
            for key in ("without", "with")}
    for key, res in runs.items():
        res.to_csv(out / f"run_{key}.csv", overwrite=True)
    figures = plot_section_iv(runs["without"], runs["with"], out, overwrite=True)
    lap("simulate both scenarios and draw Figs. 4-7", t0)

    t0 = time.perf_counter()
    table1 = {}
    for key in ("with", "without"):
        mc = monte_carlo(params, paper_scenario(key == "with"), seeds, progress=progress)
        mc.to_json(out / f"montecarlo_{key}.json", overwrite=True)
        table1[key] = {**_band(mc), "seed0": runs[key].mse,
                       "seed0_max_abs_delta": runs[key].max_abs_delta,
                       "seed0_saturated_fraction": runs[key].saturated_fraction,
                       "paper": PAPER_TABLE1[key]}
    lap(f"Monte Carlo, {seeds} seeds x 2 scenarios", t0)

    t0 = time.perf_counter()
    sweep: list[dict[str, object]] = []
    for split in SWEEP_SPLITS:
        for sat_name, sat in SWEEP_SATURATION.items():
            for lam in SWEEP_LAMBDA1:
                p = params.replace(lambda1=lam, delta_max=sat, plant_split=split)
                row: dict[str, object] = {"plant_split": split, "saturation": sat_name,
                                          "lambda1": lam}
                for key in ("with", "without"):
                    mc = monte_carlo(p, paper_scenario(key == "with"), sweep_seeds,
                                     skip_diverged=True)
                    row[key] = _band(mc)
                sweep.append(row)
    for split in SWEEP_SPLITS:
        x = np.array(SWEEP_LAMBDA1)
        bands = {}
        for sat_name in SWEEP_SATURATION:
            rows = [r for r in sweep if r["plant_split"] == split and r["saturation"] == sat_name]
            bands[f"rudder limit {sat_name}"] = tuple(
                np.array([r["with"][k] for r in rows]) for k in ("p05", "median", "p95"))
        figures[f"sensitivity_{split}"] = plot_sensitivity(
            x, bands, f"lambda1 (plant split '{split}', with d_r)",
            out / f"sensitivity_{split}.png", paper=PAPER_TABLE1["with"], overwrite=True)
    ideal = ideal_floor()
    physics = rudder_authority(params, paper_scenario(True))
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
        verification.append({**c.to_dict(), "source": "srwnn.verification.trajectory"})
    for c in flipped:
        verification.append({
            "name": f"{c.name} rejects a flipped adaptation sign",
            "passed": not c.passed, "figure": c.figure, "detail": c.detail,
            "source": "srwnn.verification.trajectory (wrong design)",
        })
    if ext["theorem1"] is not None:
        verification.append({"name": "Theorem 1 proofs (sympy)",
                             "passed": bool(ext["theorem1"]["proved"]), "figure": math.nan,
                             "detail": ext["theorem1"]["applies"],
                             "source": "srwnn.verification.proofs"})
    for where, err in ext["errors"].items():
        verification.append({"name": f"{where} ran", "passed": False, "figure": math.nan,
                             "detail": err, "source": where})
    failed = [v["name"] for v in verification if not v["passed"]]
    summary = {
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
    summary["elapsed"] = time.perf_counter() - t_start
    (out / "report.md").write_text(render_report(summary))
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=_json) + "\n")
    say(f"report: {out / 'report.md'} ({summary['elapsed']:.1f} s)")
    return summary


def _json(obj: object) -> object:
    try:
        return float(obj)  # numpy scalars
    except (TypeError, ValueError):
        return str(obj)


def _g(v: object, digits: int = 3) -> str:
    if v is None:
        return "n/a"
    if isinstance(v, float) and math.isnan(v):
        return "n/a"
    if isinstance(v, (int, float)):
        return f"{v:.{digits}g}"
    return str(v)


def _esc(text: object) -> str:
    """Text safe inside a Markdown table cell (``|`` would end the cell)."""
    return str(text).replace("|", "\\|")


def _cell(band: dict[str, object]) -> str:
    if not band["n"]:
        return f"all {band['diverged']} diverged"
    txt = f"{_g(band['median'])} [{_g(band['p05'])}, {_g(band['p95'])}]"
    if band["diverged"]:
        txt += f" ({band['diverged']} diverged)"
    return txt


def rudder_authority(params: ControllerParams, scenario: Scenario) -> dict[str, float]:
    """What the rudder can do against the cross-flow drag along the reference.

    Returns
    -------
    dict
        ``peak_ref_rate`` (max |psi_d_dot| over the samples, rad/s), ``f_quadratic`` (the
        actual plant's ``r|r|`` coefficient), ``drag_at_peak`` (``|f_quadratic|
        peak_ref_rate^2``, rad/s^2) and ``rudder_authority`` (``B delta_max``, rad/s^2).
    """
    import numpy as np

    from srwnn.symbolic.plant import split_plant
    from srwnn.symbolic.reference import reference_function

    t = np.arange(scenario.n_samples(params.T)) * params.T
    ref = np.asarray(reference_function(scenario.heading)(t[None, :]))
    peak = float(np.max(np.abs(ref[1])))
    actual = split_plant(params.plant_split).actual
    return {"peak_ref_rate": peak, "f_quadratic": actual.f_quadratic,
            "drag_at_peak": abs(actual.f_quadratic) * peak**2,
            "rudder_authority": actual.b * params.delta_max}


def _times(value: float, ref: float) -> str:
    """``value`` against ``ref`` in words: "N times", "1/N of", or "within a factor 2 of"."""
    ratio = value / ref
    if 0.5 <= ratio <= 2.0:
        return "within a factor of 2 of"
    return f"{ratio:.0f} times" if ratio > 1 else f"1/{1 / ratio:.0f} of"


def _explanation(s: dict[str, object]) -> str:
    """Why Table 1 differs (or not), every number and every claim taken from the summary."""
    t1 = s["table1"]
    paper = PAPER_TABLE1["with"]
    med = t1["with"]["median"]
    if not math.isfinite(med):
        return "Every seed of the Table 1 Monte Carlo with the disturbance diverged."
    far = med > 2 * paper
    text = (f"The median MSE with the disturbance is {_times(med, paper)} the paper's "
            f"{paper}" + (": the stated parameters do not reproduce it. " if far else ". "))
    phys = s.get("physics")
    if phys:
        ratio = phys["drag_at_peak"] / phys["rudder_authority"]
        text += (
            f"At the reference's peak yaw rate ({phys['peak_ref_rate']:.2f} rad/s) the REMUS "
            f"cross-flow drag ({phys['f_quadratic']:.4g} r|r|) is "
            f"{phys['drag_at_peak']:.3g} rad/s^2, {ratio:.2g} times what the rudder limit "
            f"allows (B delta_max = {phys['rudder_authority']:.3g} rad/s^2). "
        )
    sat = t1["with"]["saturated_fraction_median"]
    if math.isfinite(sat):
        text += (f"Over the seeds, the median share of samples with the rudder at its limit "
                 f"is {100 * sat:.0f} %. ")
    finite = [r for r in s["sweep"] if r["with"]["n"]]
    best = min(finite, key=lambda r: r["with"]["median"]) if finite else None
    if best is not None:
        b_med = best["with"]["median"]
        text += (
            f"Across the sensitivity sweep the smallest median is {_g(b_med)} "
            f"(lambda1 = {best['lambda1']:g}, rudder limit {best['saturation']}, plant split "
            f"`{best['plant_split']}`), {_times(b_med, paper)} the paper's {paper}"
            + ("; no reading in the sweep reaches it. " if b_med > 2 * paper else ". ")
            + "Nothing was tuned to approach it. "
        )
    ideal = {r["T"]: r["mse"] for r in s.get("ideal", []) if r["plant_split"] == "exact"}
    if ideal:
        fast, slow = min(ideal), max(ideal)
        text += (
            f"The ideal controller (plant known exactly, no limit, no adaptation, no d_r) "
            f"gives {_g(ideal[slow])} at T = {slow:g} s and {_g(ideal[fast])} at "
            f"T = {fast:g} s. "
        )
        if ideal[slow] > 2 * paper and ideal[fast] <= 2 * paper:
            text += (
                "So even a controller that knows the plant stays above the paper's figure at "
                "the stated T; only a much faster one comes down to it: the paper's figures "
                "are consistent with a nearly continuous controller on a plant it nearly "
                "knows, not with the stated T on the REMUS drag."
            )
    return text


def render_report(s: dict[str, object]) -> str:
    """Markdown of the reproduction summary produced by :func:`reproduce`."""
    p = s["params"]
    t1 = s["table1"]
    fig = s["figures"]
    lines: list[str] = []
    add = lines.append
    add("# srwnn: reproduction of Section IV (SRWNN adaptive backstepping, REMUS yaw)\n")
    verdict = "all checks passed" if not s["failed"] else (
        f"**{len(s['failed'])} check(s) FAILED**: " + "; ".join(s["failed"]))
    add(f"Generated by `srwnn reproduce` in {s['elapsed']:.0f} s; verification: {verdict}.\n")
    sc = s["scenario"]
    add("## Set-up\n")
    add(f"Table 1 parameters K1 = {p['k1']}, K2 = {p['k2']}, lambda1 = {p['lambda1']}, "
        f"lambda2 = {p['lambda2']}, beta = {p['beta']}, T = {p['T']} s, N_w = "
        f"{p['n_wavelets']}, rudder limit {p['delta_max']} rad, plant split "
        f"`{p['plant_split']}`, gradient `{p['gradient']}`. Scenario `paper`: "
        f"psi_d = sin(0.7 t) + 2 cos(0.3 t), d_r = r sin(5 t), horizon {sc['horizon']:g} s, "
        f"psi(0) = {sc['psi0']:g} rad, r(0) = {sc['r0']:g} rad/s, {sc['substeps']} RK4 "
        "substeps per sample. Choices and reasons: docs/paper-notes.md.\n")
    d = s.get("derived", {})
    if d:
        add(f"Derived (CasADi): the controller step, {d['n_A']} SRWNN weights, "
            f"{d['step_nodes']} graph nodes; V3_dot by AD: {d['vdot3_function']} nodes.\n")
    add("## Table 1\n")
    add(f"MSE of E1 = psi - psi_d over the samples; srwnn: median [5 %, 95 %] over "
        f"{s['seeds']} seeds of the initial weights, and the seed-0 run of the figures.\n")
    add("| | paper | srwnn (Monte Carlo) | srwnn seed 0 | saturated samples (seed 0) |")
    add("|---|---|---|---|---|")
    add(f"| number of wavelet functions | {PAPER_TABLE1['n_wavelets']} | {p['n_wavelets']} | | |")
    add(f"| sampling time (s) | {PAPER_TABLE1['T']} | {p['T']} | | |")
    add(f"| beta (boundary layer) | {PAPER_TABLE1['beta']} | {p['beta']} | | |")
    for key, label in (("with", "MSE with disturbance"), ("without", "MSE without disturbance")):
        r = t1[key]
        add(f"| {label} | {r['paper']} | {_cell(r)} | {_g(r['seed0'])} | "
            f"{100 * r['seed0_saturated_fraction']:.0f} % |")
    add("\n" + _explanation(s) + "\n")
    add("## Sensitivity sweep\n")
    add(f"Median [5 %, 95 %] MSE(E1) with the disturbance ({s['sweep_seeds']} seeds per cell, "
        "a diverged seed counted as an infinite MSE); "
        "the 0.5 deg row is the paper's printed unit, `none` removes the limit; plant splits "
        "as in docs/paper-notes.md section 1.\n")
    for split in SWEEP_SPLITS:
        rows = [r for r in s["sweep"] if r["plant_split"] == split]
        add(f"**plant split `{split}`**\n")
        add("| lambda1 | " + " | ".join(f"limit {k}" for k in SWEEP_SATURATION) + " |")
        add("|---|" + "---|" * len(SWEEP_SATURATION))
        for lam in SWEEP_LAMBDA1:
            cells = [_cell(next(r for r in rows if r["lambda1"] == lam
                                and r["saturation"] == k)["with"])
                     for k in SWEEP_SATURATION]
            add(f"| {lam:g} | " + " | ".join(cells) + " |")
        add("")
        if f"sensitivity_{split}" in fig:
            add(f"![sensitivity, split {split}]({fig[f'sensitivity_{split}']})\n")
    if s.get("ideal"):
        from srwnn.symbolic.plant import remus_yaw_model

        slope = 2 * abs(remus_yaw_model().f_quadratic)  # |d(f r|r|)/dr| at r = 1 rad/s
        tau = 1 / slope
        add("**The ideal controller** (no d_r): the plant known exactly (split `exact`), no "
            "rudder limit, the SRWNN starting at zero output with adaptation off. What remains "
            f"is the start-up transient at K1 = {p['k1']}, K2 = {p['k2']} and the cost of the "
            f"zero-order hold against the cross-flow drag (slope {slope:.1f} 1/s at r = 1 "
            f"rad/s, a time constant of {tau:.3f} s, "
            f"{'shorter' if tau < p['T'] else 'not shorter'} than T = {p['T']:g} s). The "
            "`linear` rows leave the drag to an SRWNN that does not learn.\n")
        periods = sorted({r["T"] for r in s["ideal"]}, reverse=True)
        add("| plant split | " + " | ".join(f"T = {T:g} s" for T in periods) + " |")
        add("|---|" + "---|" * len(periods))
        for split in ("exact", "linear"):
            vals = {r["T"]: r["mse"] for r in s["ideal"] if r["plant_split"] == split}
            add(f"| {split} | " + " | ".join(_g(vals[T]) for T in periods) + " |")
        add("")
    add("## Figures 4-7\n")
    add("| (a) without external disturbance | (b) with external disturbance |")
    add("|---|---|")
    for n in (4, 5, 6, 7):
        add(f"| ![Fig. {n}(a)]({fig[f'fig{n}a']}) | ![Fig. {n}(b)]({fig[f'fig{n}b']}) |")
    add(f"\nRobust-term gain: ![delta_u_hat]({fig['delta_u_hat']})\n")
    add("## Theorem 1\n")
    th = s["theorem1"]
    crash = s.get("external_errors", {}).get("srwnn.verification.proofs.theorem1_verdict")
    if crash:
        add(f"The exact proofs (srwnn.verification.proofs) **FAILED to run**: {crash}\n")
    else:
        add(f"- {th['beta_zero']}\n- {th['beta_positive']}\n- Table 1's design: "
            f"{th['applies']}.\n- Bound: ${th['bound']}$\n")
    add("## Lyapunov along trajectories (matched case)\n")
    tr = s["trajectory"]
    a, b = tr["case_a"], tr["case_b"]
    add("Teacher plant Omega = Omega_hat(x | A*), theta* = 0, exact nominal; "
        "theta_u* = [max |alpha|, 0, 0] along each run (docs/paper-notes.md).\n")
    add(f"- (a) continuous, beta = 0, no limit, {a['detail']['horizon']:g} s: largest V3 "
        f"increase {_g(a['figure'])} (allowed: {_g(a['detail']['allowed'])}, 10 x the "
        f"integrator error {_g(a['detail']['integrator_error'])}); over 60 s "
        f"{_g(tr['case_a_60s_largest_increase'])}; measured vs derived V3_dot, median "
        f"relative mismatch {_g(a['detail']['vdot_mismatch_median'])}: "
        f"**{'passed' if a['passed'] else 'FAILED'}**.")
    add(f"- (b) continuous, beta = {b['detail']['beta']}: largest excess of the V3 increase "
        f"over the derived bound {_g(b['figure'])} (tolerance {_g(b['detail']['tolerance'])})"
        f": **{'passed' if b['passed'] else 'FAILED'}**.")
    for key, label in (("case_c", "without d_r"), ("case_c_with_disturbance", "with d_r")):
        c = tr[key]
        causes = ", ".join(f"{k}: {c['samples_by_cause'][k]} samples, rise "
                           f"{_g(c['rise_by_cause'][k])}" for k in c["rise_by_cause"])
        add(f"- (c) sampled, Table 1 ({label}): {c['n_intervals']} intervals with V3_dot > 0;"
            f" {causes}; V3 from {_g(c['V3_start'], 6)} to {_g(c['V3_end'], 6)}.")
    cc = tr["case_c_check"]
    add(f"- (c) as a check: the part of the rises left to sampling must vanish with T; halving "
        f"T divides it by {_g(cc['figure'])} (at least {cc['detail']['min_ratio']} required): "
        f"**{'passed' if cc['passed'] else 'FAILED'}**.")
    intervals = tr["case_c"]["intervals"][:12]
    if intervals:
        add("\n| start (s) | end (s) | V3 rise | cause |\n|---|---|---|---|")
        for iv in intervals:
            add(f"| {iv['start']:.1f} | {iv['end']:.1f} | {_g(iv['increase'])} | "
                f"{_esc(iv['cause'])} |")
    add(f"\n![V3]({fig['v3']})\n")
    add("## Verification\n")
    add("| check | result | figure | source |\n|---|---|---|---|")
    for v in s["verification"]:
        add(f"| {_esc(v['name'])} | {'passed' if v['passed'] else '**FAILED**'} | "
            f"{_esc(_g(v['figure']))} | {_esc(v['source'])} |")
    for where, err in s.get("external_errors", {}).items():
        add(f"\n{where} raised: `{err}`")
    add("\n## Timings\n")
    for k, v in s["timings"].items():
        add(f"- {k}: {v:.1f} s")
    add("")
    return "\n".join(lines)
