"""The trade-off of ``srwnn tune --pareto``: RMS heading error against rudder travel.

Every feasible candidate a search evaluates has a training median RMS(E1) (rad) and a
training median rudder total variation per second (rad/s). ``--pareto`` runs one search per
rudder-travel weight ``w`` (the objective's ``--tv-weight``), keeps every feasible candidate
of all of them, and reports

- the **front**: the candidates no other candidate beats in both figures (non-dominated),
  sorted by rudder travel;
- the **chosen design**, by a stated rule: the *knee* of the front, the point farthest from
  the straight line through the front's two ends, in coordinates where each figure is
  scaled to the front's range (a front of one or two points: its lowest-RMS point).
  The rule uses training figures only; the held-out ones are reported, never used to choose.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, never a window; must precede pyplot

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from srwnn.numeric.plots.save import save_png  # noqa: E402

#: The rudder-travel weights (s) of the searches when ``--pareto`` names none.
PARETO_WEIGHTS = (0.0, 0.03, 0.1, 0.3, 1.0)

#: The rule, in words (written into every output).
RULE = ("knee of the front: the point farthest from the line through its two ends, each "
        "figure scaled to the front's range (training figures only)")


def non_dominated(rms: Sequence[float], tv: Sequence[float]) -> list[int]:
    """Indices of the points no other point beats in both (lower is better), by ``tv``.

    Exact duplicates keep their first index.
    """
    r, t = np.asarray(rms, dtype=float), np.asarray(tv, dtype=float)
    keep = []
    for i in range(r.size):
        if not (math.isfinite(r[i]) and math.isfinite(t[i])):
            continue
        dominated = np.any((r <= r[i]) & (t <= t[i]) & ((r < r[i]) | (t < t[i])))
        duplicate = np.any((r[:i] == r[i]) & (t[:i] == t[i]))
        if not dominated and not duplicate:
            keep.append(i)
    return sorted(keep, key=lambda i: (t[i], r[i]))


def knee(rms: Sequence[float], tv: Sequence[float], front: Sequence[int]) -> int:
    """The index (into the points) the rule chooses from ``front`` (module docstring).

    Raises
    ------
    ValueError
        For an empty front.
    """
    if not front:
        raise ValueError("front must hold at least one point")
    r = np.array([rms[i] for i in front], dtype=float)
    t = np.array([tv[i] for i in front], dtype=float)
    if len(front) <= 2:
        return int(front[int(np.argmin(r))])
    span_r, span_t = np.ptp(r), np.ptp(t)
    x = (t - t.min()) / (span_t if span_t > 0 else 1.0)
    y = (r - r.min()) / (span_r if span_r > 0 else 1.0)
    a = np.array([x[0], y[0]])
    b = np.array([x[-1], y[-1]])
    d = b - a
    norm = float(np.hypot(*d)) or 1.0
    dist = np.abs(d[0] * (y - a[1]) - d[1] * (x - a[0])) / norm
    return int(front[int(np.argmax(dist))])


def pareto_figure(rms: Sequence[float], tv: Sequence[float], front: Sequence[int],
                  chosen: int, title: str) -> plt.Figure:
    """Every feasible candidate, the front and the chosen design (RMS in deg, TV in deg/s)."""
    r, t = np.degrees(np.asarray(rms, dtype=float)), np.degrees(np.asarray(tv, dtype=float))
    fig, ax = plt.subplots(figsize=(6.0, 4.2), layout="constrained")
    ax.scatter(t, r, s=8, c="0.7", label="feasible candidates")
    ax.plot(t[list(front)], r[list(front)], "C0o-", ms=4, lw=1.2, label="front")
    ax.plot([t[chosen]], [r[chosen]], "C3*", ms=14, label="chosen (knee)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("training median rudder travel (deg/s)")
    ax.set_ylabel("training median RMS heading error (deg)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8)
    return fig


def write_pareto_figure(rms: Sequence[float], tv: Sequence[float], front: Sequence[int],
                        chosen: int, path: str | Path, title: str, *,
                        overwrite: bool = False) -> Path:
    """Write :func:`pareto_figure` as PNG, atomically; refuse an existing file."""
    return save_png(pareto_figure(rms, tv, front, chosen, title), path, overwrite=overwrite,
                    dpi=120, hint="--force")


def parse_weights(text: str | None) -> tuple[float, ...]:
    """The rudder-travel weights of ``--pareto W,W,...`` (:data:`PARETO_WEIGHTS` if empty).

    Raises
    ------
    ValueError
        Naming ``--pareto``: not numbers, a negative or non-finite one, or duplicates.
    """
    if text is None or not str(text).strip():
        return PARETO_WEIGHTS
    try:
        values = tuple(float(v) for v in str(text).split(",") if v.strip())
    except ValueError:
        raise ValueError(f"--pareto must be weights W,W,... (s), got {text!r}") from None
    if not values or any(not (math.isfinite(v) and v >= 0) for v in values) or len(
            set(values)) != len(values):
        raise ValueError(f"--pareto must be distinct finite weights >= 0, got {text!r}")
    return values


__all__ = ["PARETO_WEIGHTS", "RULE", "knee", "non_dominated", "pareto_figure",
           "parse_weights", "write_pareto_figure"]
