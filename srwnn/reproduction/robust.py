"""The "robust modifications" section of ``srwnn reproduce`` (issue 9, item 5).

:func:`robust_section` runs, for each modification added to the design, a Monte Carlo at
the paper's 60 s (MSE beside ``none``), the one-hour drift study
(:mod:`srwnn.verification.trajectory.drift`) and the proved ultimate bound
(:mod:`srwnn.verification.proofs.ultimate_bound`), writes the figure of theta_u_hat(t) and
||A_hat(t)|| and returns the section's Markdown and its figures as data.
"""

from __future__ import annotations

from pathlib import Path

from srwnn.numeric.plots.robust import save_drift_figure
from srwnn.numeric.simulate.run import monte_carlo
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.modifications import MODIFICATIONS
from srwnn.symbolic.scenarios.catalog import paper_scenario
from srwnn.verification.proofs.ultimate_bound import ultimate_bound
from srwnn.verification.trajectory.drift import DRIFT_TOLERANCE, drift_study

FIGURE_NAME = "robust_drift.png"


def _num(v: object, fmt: str = ".3g") -> str:
    return "-" if v is None else format(v, fmt)


def robust_figures(design: Design, *, horizon: float = 3600.0, seeds: int = 100,
                   mc_seeds: int | None = None, progress: bool = False) -> dict[str, object]:
    """Every figure of the section for ``design`` with each registered modification, as
    data (the drift runs included)."""
    design = require_design(design)
    mc_seeds = seeds if mc_seeds is None else mc_seeds
    study = drift_study(design, horizon=horizon, seeds=seeds, progress=progress)
    rows = {}
    for mod in MODIFICATIONS:
        modified = design.replace(modification=mod)
        mc = monte_carlo(modified, paper_scenario(), mc_seeds, backend="c")
        bound = ultimate_bound(modified)
        d = study[mod]
        rows[mod] = {"mse_60s_median": mc.mse_median, "mse_60s_mean": float(mc.mse.mean()),
                     "growth": d["growth"], "bounded": d["bounded"],
                     "growth_per_weight": d["growth_per_weight"],
                     "growth_per_seed": d["growth_per_seed"],
                     "theta_slope": d["theta_slope"], "theta_final": d["theta_final"],
                     "A_norm_final": d["A_norm_final"], "c": bound["c"], "b": bound["b"],
                     "E1_max": bound["E1_max"], "proved": bound["proved"]}
    return {"rows": rows, "study": study, "horizon": horizon, "seeds": seeds,
            "mc_seeds": mc_seeds}


def robust_markdown(fig: dict[str, object], figure_path: str | None = FIGURE_NAME) -> str:
    """The section's Markdown from :func:`robust_figures`."""
    h = fig["horizon"]
    lines = [
        "## Robust modifications",
        "",
        "Each modification is a stated term added to the laws solved from V3 "
        "(symbolic/laws/modifications/). MSE(E1) over "
        f"{fig['mc_seeds']} seeds at the paper's 60 s; drift over {h:g} s (paper scenario "
        f"with d_r, {fig['seeds']} seeds): the largest growth of a weight's maximum (over "
        f"all seeds) from the first to the second half (bounded if <= {DRIFT_TOLERANCE:.0%}; "
        "the worst single seed beside it) and the slope of "
        "theta_u_hat over the second half; the ultimate bound V3_dot <= -c V3 + b as proved "
        "(verification/proofs/ultimate_bound.py; '-' where none holds).",
        "",
        "| modification | MSE 60 s (median) | growth 2nd/1st half | worst seed | bounded | "
        "theta_u_hat slope (1/s) | theta_u_hat(end) | c | b | E1_max |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for mod, r in fig["rows"].items():
        slope = ", ".join(f"{v:.2e}" for v in r["theta_slope"])
        final = ", ".join(f"{v:.2f}" for v in r["theta_final"])
        lines.append(
            f"| {mod} | {r['mse_60s_median']:.4g} | {r['growth']:+.1%} | "
            f"{r['growth_per_seed']:+.1%} | "
            f"{'yes' if r['bounded'] else 'NO'} | {slope} | {final} | {_num(r['c'])} | "
            f"{_num(r['b'])} | {_num(r['E1_max'])} |")
    if figure_path:
        lines += ["", f"![theta_u_hat(t) and ||A_hat(t)|| over {h:g} s]({figure_path})"]
    return "\n".join(lines) + "\n"


def robust_section(out_dir: str | Path, design: Design, *, horizon: float = 3600.0,
                   seeds: int = 100, overwrite: bool = False, progress: bool = False
                   ) -> tuple[str, dict[str, object]]:
    """Run the section, write its figure into ``out_dir``; return (Markdown, figures)."""
    fig = robust_figures(design, horizon=horizon, seeds=seeds, progress=progress)
    curves = {mod: (d["run"].t, d["run"].theta_u.mean(axis=0), d["run"].A_norm.mean(axis=0))
              for mod, d in fig["study"].items()}
    save_drift_figure(curves, Path(out_dir) / FIGURE_NAME, overwrite=overwrite)
    data = {k: v for k, v in fig.items() if k != "study"}
    return robust_markdown(fig), data
