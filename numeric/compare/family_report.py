"""Tables and figures of a plant-family comparison (``srwnn compare --plant-family``)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, never a window; must precede pyplot

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from srwnn.numeric.plots.save import save_png  # noqa: E402

#: Columns of the text table: row key -> header.
COLUMNS = {"rms_deg": "median RMS", "rms_deg_worst_decile": "worst decile",
           "rms_deg_max": "max RMS", "rudder_tv_deg": "rudder TV",
           "saturated_fraction": "saturated", "n_diverged": "diverged"}


def _fmt(key: str, value: object) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "inf" if key != "saturated_fraction" else "-"
    if key == "saturated_fraction":
        return f"{100 * float(value):.1f} %"
    if key == "n_diverged":
        return str(int(value))
    return f"{float(value):.3g}"


def format_family_table(rows: Sequence[Mapping[str, object]]) -> str:
    """Per manoeuvre (and ``all``), one line per controller; degrees, after settling."""
    if not rows:
        return "(no rows)\n"
    r0 = rows[0]
    out = [f"plant family {r0['plant_family']} (size {r0['family_size']}, seed "
           f"{r0['family_seed']}); RMS |E1| and rudder TV in deg after settling; worst "
           "decile = 90th percentile over members x seeds"]
    scenarios = list(dict.fromkeys(str(r["scenario"]) for r in rows))
    cols = ["controller", *COLUMNS.values(), "runs"]
    for sc in scenarios:
        body = [[str(r["controller"]), *(_fmt(k, r[k]) for k in COLUMNS), str(r["n_runs"])]
                for r in rows if r["scenario"] == sc]
        widths = [max(len(c), *(len(b[i]) for b in body)) for i, c in enumerate(cols)]
        out += ["", f"manoeuvre {sc}",
                "  ".join(c.ljust(w) for c, w in zip(cols, widths, strict=True)),
                "  ".join("-" * w for w in widths)]
        out += ["  ".join(c.ljust(w) for c, w in zip(b, widths, strict=True)) for b in body]
    return "\n".join(out) + "\n"


def family_figure(per_run: Mapping[tuple[str, str], Sequence[object]], title: str
                  ) -> plt.Figure:
    """Per manoeuvre, the distribution over the family of each controller's RMS (log scale)
    and rudder TV: where it wins, where it loses."""
    scenarios = list(dict.fromkeys(sc for _, sc in per_run))
    ctrls = list(dict.fromkeys(c for c, _ in per_run))
    fig, axes = plt.subplots(2, len(scenarios), figsize=(3.2 * len(scenarios) + 1, 6.0),
                             squeeze=False, layout="constrained")
    for j, sc in enumerate(scenarios):
        for i, (key, label) in enumerate((("rms_deg", "RMS |E1| (deg)"),
                                          ("rudder_tv_deg", "rudder TV (deg)"))):
            ax = axes[i, j]
            data, names = [], []
            for c in ctrls:
                runs = per_run.get((c, sc))
                if runs is None:
                    continue
                vals = [r[key] for r in runs if r is not None]
                n_div = sum(r is None for r in runs)
                data.append(vals or [np.nan])
                names.append(c + (f"\n({n_div} div.)" if n_div else ""))
            ax.boxplot(data, whis=(10, 90), showfliers=True)
            ax.set_xticks(range(1, len(names) + 1), names, rotation=45, fontsize=7)
            ax.set_yscale("log")
            if j == 0:
                ax.set_ylabel(label)
            if i == 0:
                ax.set_title(sc, fontsize=9)
    fig.suptitle(title, fontsize=10)
    return fig


def write_family_figure(per_run: Mapping[tuple[str, str], Sequence[object]],
                        path: str | Path, title: str, *, overwrite: bool = False) -> Path:
    """Write :func:`family_figure` as PNG, atomically; refuse an existing file."""
    return save_png(family_figure(per_run, title), path, overwrite=overwrite, hint="--force")


def member_medians(runs: Sequence[object], size: int) -> np.ndarray:
    """Each member's median RMS over its runs (member-major order; ``inf`` if one diverged)."""
    per = len(runs) // size
    out = []
    for i in range(size):
        vals = [math.inf if r is None else r["rms_deg"] for r in runs[i * per:(i + 1) * per]]
        out.append(float(np.median(vals)))
    return np.asarray(out)


def rudder_gain_ratio(draw: Mapping[str, object], u_nominal: float = 1.54) -> float:
    """How far a member's rudder gain is from the nominal's: effectiveness x (U / U0)^2."""
    return float(draw["rudder_scale"]) * (float(draw["speed"]) / u_nominal) ** 2


def member_figure(per_run: Mapping[tuple[str, str], Sequence[object]],
                  draws: Sequence[Mapping[str, object]], title: str,
                  controllers: Sequence[str] = ("srwnn", "backstepping", "ismc")
                  ) -> plt.Figure:
    """Per manoeuvre, each member's median RMS against its rudder-gain ratio (how far the
    member's ``B`` is from the nominal's): where adaptation should help, and whether it does."""
    scenarios = list(dict.fromkeys(sc for _, sc in per_run))
    ratio = np.array([rudder_gain_ratio(d) for d in draws])
    fig, axes = plt.subplots(1, len(scenarios), figsize=(3.2 * len(scenarios) + 1, 3.4),
                             squeeze=False, layout="constrained")
    for j, sc in enumerate(scenarios):
        ax = axes[0, j]
        for k, c in enumerate(controllers):
            runs = per_run.get((c, sc))
            if runs is None:
                continue
            med = member_medians(runs, len(draws))
            ok = np.isfinite(med)
            # the design hollow and larger: it often sits on its own ablation
            style = ({"s": 46, "facecolors": "none", "edgecolors": f"C{k}"} if k == 0
                     else {"s": 14, "c": f"C{k}"})
            ax.scatter(ratio[ok], med[ok], label=c, **style)
            if (~ok).any():
                ax.scatter(ratio[~ok], np.full((~ok).sum(), ax.get_ylim()[1]), marker="x",
                           c=f"C{k}")
        ax.set_yscale("log")
        ax.set_xlabel("member's B / nominal B")
        ax.set_title(sc, fontsize=9)
        if j == 0:
            ax.set_ylabel("median RMS |E1| (deg)")
            ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    return fig


def write_member_figure(per_run: Mapping[tuple[str, str], Sequence[object]],
                        draws: Sequence[Mapping[str, object]], path: str | Path, title: str,
                        *, overwrite: bool = False) -> Path:
    """Write :func:`member_figure` as PNG, atomically; refuse an existing file."""
    return save_png(member_figure(per_run, draws, title), path, overwrite=overwrite,
                    hint="--force")


__all__ = ["COLUMNS", "family_figure", "format_family_table", "member_figure",
           "member_medians", "rudder_gain_ratio", "write_family_figure", "write_member_figure"]
