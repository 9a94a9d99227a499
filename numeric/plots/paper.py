"""Figures 4-7 of Section IV and the Lyapunov / robust-gain curves, as PNG (matplotlib Agg).

Each of Figs. 4-7 has panel (a) without and (b) with the disturbance; srwnn writes each panel
as its own file (``fig4a.png`` ... ``fig7b.png``) so a report can lay them out side by side.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, never a window; must precede pyplot

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from srwnn.numeric.plots.save import save_png  # noqa: E402
from srwnn.numeric.simulate.results import SimulationResult  # noqa: E402

#: Figure number -> (title, y label) as the paper captions them.
FIGURES = {
    4: ("Tracking control results", "heading psi (rad)"),
    5: ("Tracking errors", "E1 = psi - psi_d (rad)"),
    6: ("Yaw rate", "r (rad/s)"),
    7: ("Control input (rudder plane angle)", "delta (rad)"),
}

PANELS = {"a": "without external disturbance", "b": "with external disturbance"}


def panel_figure(number: int, panel: str, res: SimulationResult) -> Figure:
    """Build panel ``panel`` ("a" or "b") of Fig. ``number`` (4-7) from one run.

    Raises
    ------
    ValueError
        Unknown figure number or panel.
    """
    if number not in FIGURES:
        raise ValueError(f"number must be one of {sorted(FIGURES)}, got {number!r}")
    if panel not in PANELS:
        raise ValueError(f"panel must be one of {sorted(PANELS)}, got {panel!r}")
    title, ylabel = FIGURES[number]
    fig, ax = plt.subplots(figsize=(6.0, 3.2), layout="constrained")
    t = res.t
    if number == 4:
        ax.plot(t, res.psi_d, "k--", lw=1.2, label="reference psi_d")
        ax.plot(t, res.psi, "C0", lw=1.4, label="heading psi")
        ax.legend(loc="best", fontsize=8)
    elif number == 5:
        ax.plot(t, res.E1, "C3", lw=1.2)
        ax.axhline(0.0, color="0.6", lw=0.8)
    elif number == 6:
        ax.plot(t, res.r, "C2", lw=1.2)
    else:
        ax.step(t, res.delta, "C1", lw=1.0, where="post", label="delta (held)")
        lim = res.params.delta_max
        if np.isfinite(lim):
            for s in (-1, 1):
                ax.axhline(s * lim, color="0.5", ls=":", lw=0.9)
    ax.set_title(f"Fig. {number}({panel}) {title}, {PANELS[panel]}", fontsize=9)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    return fig


def save(fig: Figure, path: str | Path, *, overwrite: bool = False) -> Path:
    """Write ``fig`` as PNG atomically and close it; refuse an existing file unless
    ``overwrite``.

    The PNG is drawn into a temporary file beside ``path`` and renamed over it, so an
    interrupted or failed write never leaves a truncated figure.
    """
    return save_png(fig, path, overwrite=overwrite)


def plot_section_iv(
    without: SimulationResult, with_disturbance: SimulationResult, out_dir: str | Path,
    *, overwrite: bool = False,
) -> dict[str, Path]:
    """Write the eight panels of Figs. 4-7 and ``delta_u_hat.png``.

    Parameters
    ----------
    without, with_disturbance : SimulationResult
        Panel (a) and panel (b) runs.
    out_dir : path
        Folder (created if needed).
    overwrite : bool
        Replace existing files; otherwise an existing file raises ``FileExistsError``.

    Returns
    -------
    dict
        ``"fig4a"`` ... ``"fig7b"``, ``"delta_u_hat"`` -> written path.
    """
    out = Path(out_dir)
    paths: dict[str, Path] = {}
    for number in FIGURES:
        for panel, res in (("a", without), ("b", with_disturbance)):
            key = f"fig{number}{panel}"
            paths[key] = save(panel_figure(number, panel, res), out / f"{key}.png",
                              overwrite=overwrite)
    paths["delta_u_hat"] = save(
        curves_figure({"(a) without d_r": (without.t, without.delta_u_hat),
                       "(b) with d_r": (with_disturbance.t, with_disturbance.delta_u_hat)},
                      "Robust-term gain delta_u_hat = theta_u_hat^T Lambda_u (eq. 24)",
                      "delta_u_hat"),
        out / "delta_u_hat.png", overwrite=overwrite)
    return paths


def curves_figure(curves: Mapping[str, tuple[np.ndarray, np.ndarray]], title: str,
                  ylabel: str, *, logy: bool = False) -> Figure:
    """One axes with a line per ``label -> (t, y)``."""
    fig, ax = plt.subplots(figsize=(6.0, 3.2), layout="constrained")
    for label, (t, y) in curves.items():
        ax.plot(t, y, lw=1.2, label=label)
    if logy:
        ax.set_yscale("log")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return fig


def plot_v3(curves: Mapping[str, tuple[np.ndarray, np.ndarray]], path: str | Path, *,
            overwrite: bool = False) -> Path:
    """Write V3(t) curves (eq. 27), shifted to ``V3 - V3(0)`` so small changes show."""
    shifted = {k: (t, np.asarray(v) - np.asarray(v)[0]) for k, (t, v) in curves.items()}
    fig = curves_figure(shifted, "Lyapunov function V3(t) - V3(0), matched case (eq. 27)",
                        "V3 - V3(0)")
    return save(fig, path, overwrite=overwrite)


def plot_sensitivity(x: np.ndarray, bands: Mapping[str, tuple[np.ndarray, np.ndarray,
                                                             np.ndarray]],
                     xlabel: str, path: str | Path, *, paper: float | None = None,
                     overwrite: bool = False) -> Path:
    """Median and 5-95 % band of MSE(E1) per series against a swept parameter (log-log)."""
    fig, ax = plt.subplots(figsize=(6.0, 3.4), layout="constrained")
    for label, (lo, med, hi) in bands.items():
        line, = ax.plot(x, med, "o-", lw=1.2, label=label)
        ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2)
    if paper is not None:
        ax.axhline(paper, color="k", ls="--", lw=0.9, label="paper (Table 1)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("MSE(E1)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="best", fontsize=8)
    return save(fig, path, overwrite=overwrite)
