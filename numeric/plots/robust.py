"""The figure of the robust-modifications section: theta_u_hat(t) and ||A_hat(t)|| (issue 9)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, never a window; must precede pyplot

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from srwnn.numeric.files import refuse_overwrite  # noqa: E402
from srwnn.numeric.plots.save import save_png  # noqa: E402


def drift_figure(curves: Mapping[str, tuple[np.ndarray, np.ndarray, np.ndarray]]) -> Figure:
    """Two panels over the horizon, one line per modification (seed means).

    Parameters
    ----------
    curves : mapping
        ``modification -> (t [s], theta_u_hat [n x 3], ||A_hat|| [n])``.
    """
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for name, (t, th, an) in curves.items():
        line, = ax1.plot(t / 60, np.asarray(th)[:, 0], label=f"{name}: theta_u_hat_1")
        ax1.plot(t / 60, np.asarray(th)[:, 1], color=line.get_color(), ls="--", lw=0.8)
        ax2.plot(t / 60, an, label=name, color=line.get_color())
    ax1.set(xlabel="t (min)", ylabel="theta_u_hat (1: solid, 2: dashed)",
            title="error-bound weights (seed mean)")
    ax2.set(xlabel="t (min)", ylabel="||A_hat||", title="SRWNN weights (seed mean)")
    ax1.legend(fontsize=7)
    ax2.legend(fontsize=7)
    return fig


def save_drift_figure(curves: Mapping[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
                      path: str | Path, *, overwrite: bool = False) -> Path:
    """Write :func:`drift_figure` to ``path`` (PNG), atomically; refuse to overwrite."""
    refuse_overwrite(Path(path), overwrite)  # before drawing
    return save_png(drift_figure(curves), path, overwrite=overwrite)
