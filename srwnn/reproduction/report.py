"""Rendering of the reproduction of Section IV: the summary as Markdown, and nothing else.

:func:`render_report` turns the summary that ``srwnn reproduce``
(:func:`srwnn.reproduction.run.reproduce`) measured for its design into ``report.md``:
figures embedded, Table 1 beside the paper's numbers, the sensitivity sweep, the
ideal-controller floor, the Theorem 1 finding, Lyapunov along trajectories and the
verification table. Every number and every claim comes from the summary; the diagnostics
are computed in :mod:`srwnn.numeric.diagnostics`.
"""

from __future__ import annotations

import math

from srwnn.numeric.diagnostics import PAPER_TABLE1

__all__ = ["PAPER_TABLE1", "render_report"]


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


def _setup(s: dict[str, object]) -> str:
    """The set-up paragraph: the design's name, fingerprint and parts, the scenario."""
    p, sc, parts = s["params"], s["scenario"], s["parts"]
    ident = s["design"]
    mod = parts["modification"]
    settings = ", ".join(f"{k} = {v:g}" for k, v in mod.items() if k != "name")
    net = parts["network"] + (f", gradient `{parts['gradient']}`" if parts["gradient"] else "")
    split = f" (split `{parts['plant_split']}`)" if parts["plant_split"] else ""
    return (f"Design `{_esc(ident['name'])}`, fingerprint `{ident['fingerprint']}` (the "
            "\"design\" of summary.json and of every --json output for the same options). "
            f"Gains K1 = {p['k1']}, K2 = {p['k2']}, lambda1 = {p['lambda1']}, "
            f"lambda2 = {p['lambda2']}, beta = {p['beta']}, T = {p['T']} s, rudder limit "
            f"{p['delta_max']} rad; plant {parts['plant']}{split}; network {net} "
            f"({parts['n_A']} weights); modification `{mod['name']}`"
            + (f" ({settings})" if settings else "") + "; disturbance "
            + ("d_r = r sin(5 t) in the `with` scenario" if parts["disturbance"] else "none")
            + ". Scenario `paper`: psi_d = sin(0.7 t) + 2 cos(0.3 t), horizon "
            f"{sc['horizon']:g} s, psi(0) = {sc['psi0']:g} rad, r(0) = {sc['r0']:g} rad/s, "
            f"{sc['substeps']} RK4 substeps per sample. Choices and reasons: "
            "docs/paper-notes.md.\n")


def _trajectory_section(s: dict[str, object]) -> str:
    """Lyapunov along trajectories: the checks that ran, the 60 s trace, case (c)."""
    lines = ["## Lyapunov along trajectories (matched case)\n"]
    tr = s["trajectory"]
    if not tr.get("applies"):
        lines.append(f"Not run for this design: {tr.get('reason', '')}.\n")
        return "\n".join(lines)
    lines.append("Teacher plant Omega = Omega_hat(x | A*) (the design's own network), "
                 "theta* = 0, the design's nominal model; theta_u* = [max |alpha|, 0, 0] "
                 "along each run (docs/paper-notes.md).\n")
    for v in s["verification"]:
        if "trajectory" in v["source"]:  # the registry's checks along trajectories
            lines.append(f"- {_esc(v['name'])}: figure {_g(v['figure'])}; {v['detail']}: "
                         f"**{'passed' if v['passed'] else 'FAILED'}**.")
    lines.append(f"- (a) over 60 s (beta = 0, no limit): largest V3 increase "
                 f"{_g(tr['case_a_60s_largest_increase'])}.")
    for key, label in (("case_c", "without d_r"), ("case_c_with_disturbance", "with d_r")):
        c = tr[key]
        causes = ", ".join(f"{k}: {c['samples_by_cause'][k]} samples, rise "
                           f"{_g(c['rise_by_cause'][k])}" for k in c["rise_by_cause"])
        lines.append(f"- (c) sampled, the design's beta and limit ({label}): "
                     f"{c['n_intervals']} intervals with V3_dot > 0; {causes}; V3 from "
                     f"{_g(c['V3_start'], 6)} to {_g(c['V3_end'], 6)}.")
    intervals = tr["case_c"]["intervals"][:12]
    if intervals:
        lines.append("\n| start (s) | end (s) | V3 rise | cause |\n|---|---|---|---|")
        for iv in intervals:
            lines.append(f"| {iv['start']:.1f} | {iv['end']:.1f} | {_g(iv['increase'])} | "
                         f"{_esc(iv['cause'])} |")
    lines.append(f"\n![V3]({s['figures']['v3']})\n")
    return "\n".join(lines)


def render_report(s: dict[str, object]) -> str:
    """Markdown of the reproduction summary produced by :func:`reproduce`."""
    p = s["params"]
    t1 = s["table1"]
    fig = s["figures"]
    parts = s["parts"]
    lines: list[str] = []
    add = lines.append
    add(f"# srwnn: reproduction of Section IV for the design `{_esc(s['design']['name'])}`\n")
    verdict = "all checks passed" if not s["failed"] else (
        f"**{len(s['failed'])} check(s) FAILED**: " + "; ".join(s["failed"]))
    add(f"Generated by `srwnn reproduce` in {s['elapsed']:.0f} s; verification: {verdict}.\n")
    add("## Set-up\n")
    add(_setup(s))
    d = s.get("derived", {})
    if d:
        add(f"Derived (CasADi): the controller step, {d['n_A']} network weights, "
            f"{d['step_nodes']} graph nodes; V3_dot by AD: {d['vdot3_function']} nodes.\n")
    add("## Table 1\n")
    add(f"MSE of E1 = psi - psi_d over the samples; srwnn: median [5 %, 95 %] over "
        f"{s['seeds']} seeds of the initial weights, and the seed-0 run of the figures.\n")
    add("| | paper | srwnn (Monte Carlo) | srwnn seed 0 | saturated samples (seed 0) |")
    add("|---|---|---|---|---|")
    add(f"| number of wavelet functions | {PAPER_TABLE1['n_wavelets']} | "
        f"{_g(parts['n_wavelets'])} | | |")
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
    # The table's axes are the sweep's own, in the order it ran them.
    saturations = list(dict.fromkeys(r["saturation"] for r in s["sweep"]))
    lambdas = list(dict.fromkeys(r["lambda1"] for r in s["sweep"]))
    for split in dict.fromkeys(r["plant_split"] for r in s["sweep"]):
        rows = [r for r in s["sweep"] if r["plant_split"] == split]
        add(f"**plant split `{split}`**\n")
        add("| lambda1 | " + " | ".join(f"limit {k}" for k in saturations) + " |")
        add("|---|" + "---|" * len(saturations))
        for lam in lambdas:
            cells = [_cell(next(r for r in rows if r["lambda1"] == lam
                                and r["saturation"] == k)["with"])
                     for k in saturations]
            add(f"| {lam:g} | " + " | ".join(cells) + " |")
        add("")
        if f"sensitivity_{split}" in fig:
            add(f"![sensitivity, split {split}]({fig[f'sensitivity_{split}']})\n")
    if s.get("ideal"):
        slope = 2 * abs(s["physics"]["f_quadratic"])  # |d(f r|r|)/dr| at r = 1 rad/s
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
    crash = s.get("external_errors", {}).get("srwnn.verification.proofs.theorem1.theorem1_verdict")
    if crash:
        add(f"The exact proofs (srwnn.verification.proofs.theorem1) **FAILED to run**: {crash}\n")
    elif th is None:
        add("The exact proofs were not run.\n")
    else:
        add(f"- {th['beta_zero']}\n- {th['beta_positive']}\n- The design: "
            f"{th['applies']}.\n- Bound: ${th['bound']}$\n")
    add(_trajectory_section(s))
    add("## Verification\n")
    add("| check | result | figure | source |\n|---|---|---|---|")
    for v in s["verification"]:
        add(f"| {_esc(v['name'])} | {'passed' if v['passed'] else '**FAILED**'} | "
            f"{_esc(_g(v['figure']))} | {_esc(v['source'])} |")
    for row in s.get("skipped", []):
        add(f"\nSkipped: {_esc(row['name'])} ({_esc(row['reason'])}).")
    for where, err in s.get("external_errors", {}).items():
        add(f"\n{where} raised: `{err}`")
    if s.get("extras", {}).get("skipped"):
        add(f"\n{s['extras']['skipped']}.")
    for key in ("robust", "compare_6dof"):  # issue 9 and issue 10 sections
        section = s.get("extras", {}).get(key)
        if section:
            add("\n" + section["markdown"].rstrip() + "\n")
    if s.get("certified_set"):  # issue 16: the sampled loop's certified set
        add("\n" + s["certified_set"]["markdown"].rstrip() + "\n")
    add("\n## Timings\n")
    for k, v in s["timings"].items():
        add(f"- {k}: {v:.1f} s")
    add("")
    return "\n".join(lines)
