"""Tables, the JSON report and figures of ``srwnn compare`` (text, strict JSON, PNG)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, never a window; must precede pyplot

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from srwnn.numeric.compare.tables import METRICS, Trace, winner  # noqa: E402
from srwnn.numeric.plots.save import save_png  # noqa: E402
from srwnn.symbolic.design import Design, require_design  # noqa: E402


def _cell(row: Mapping[str, object], key: str) -> str:
    med = row[key]
    if med is None or not math.isfinite(med):
        return "diverged"
    if key == "saturated_fraction":
        return f"{100 * med:.0f} %"
    text = f"{med:.3g}"
    lo, hi = row.get(f"{key}_p05"), row.get(f"{key}_p95")
    if row.get("n_seeds", 1) > 1 and lo is not None and hi is not None:
        hi_t = "inf" if not math.isfinite(hi) else f"{hi:.3g}"
        text += f" [{lo:.3g}, {hi_t}]"
    return text


def format_table(rows: Sequence[Mapping[str, object]]) -> str:
    """A plain-text table of :func:`srwnn.numeric.compare.tables.compare_rows`, with the winner."""
    if not rows:
        return "(no rows)\n"
    r0 = rows[0]
    head = (f"plant {r0['plant']}, scenario {r0['scenario']}, metrics after "
            f"{r0['settle_s']:g} s; median [5 %, 95 %] over seeds where weights are random\n")
    cols = ["controller", *METRICS.values(), "seeds"]
    body = [[str(r["controller"]), *(_cell(r, k) for k in METRICS),
             f"{r['n_seeds']}" + (f" ({r['n_diverged']} diverged)" if r["n_diverged"] else "")]
            for r in rows]
    widths = [max(len(c), *(len(b[i]) for b in body)) for i, c in enumerate(cols)]
    line = lambda cells: "  ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True))  # noqa: E731
    out = [head, line(cols), line(["-" * w for w in widths]), *map(line, body)]
    best = winner(rows, "rms_deg")
    least = winner(rows, "rudder_tv_deg")
    out.append(f"lowest RMS heading error: {best or 'none (all diverged)'}; "
               f"least rudder activity: {least or 'none'}")
    return "\n".join(out) + "\n"


def format_input_map_table(rows: Sequence[Mapping[str, object]]) -> str:
    """A plain-text table of :func:`srwnn.numeric.compare.tables.input_map_rows`."""
    if not rows:
        return "(no rows)\n"
    r0 = rows[0]
    out = [f"SRWNN input maps, plant {r0['plant']}, scenario {r0['scenario']}, "
           f"{r0['n_seeds']} seeds: median [5 %, 95 %]"]
    for r in rows:
        rms = _cell({**r, "n_seeds": r["n_seeds"]}, "rms_deg")
        mse = r["mse_after_settle"]
        mse_t = "diverged" if mse is None or not math.isfinite(mse) else f"{mse:.3g}"
        out.append(f"  {r['input_map']:<6}  RMS |E1| {rms} deg, MSE {mse_t} rad^2"
                   + (f", {r['n_diverged']} diverged" if r["n_diverged"] else ""))
    finite = [r for r in rows if r["rms_deg"] is not None and math.isfinite(r["rms_deg"])]
    if finite:
        out.append(f"  best: {min(finite, key=lambda r: r['rms_deg'])['input_map']}")
    return "\n".join(out) + "\n"


def compare_report(design: Design, rows: Sequence[Mapping[str, object]],
                   seeds: int | Sequence[int], *,
                   input_maps: Sequence[Mapping[str, object]] | None = None
                   ) -> dict[str, object]:
    """The JSON object of ``srwnn compare``: the design's identity, its params, the rows,
    the winner per scenario (lowest median RMS heading error) and the input-map rows.

    Parameters
    ----------
    design : Design
        The design compared (:func:`srwnn.numeric.compare.tables.compare_rows`).
    rows : sequence of dict
        Every scenario's rows.
    seeds : int or sequence of int
        As given to ``compare_rows``.
    input_maps : sequence of dict, optional
        :func:`srwnn.numeric.compare.tables.input_map_rows`; left out when ``None``.
    """
    design = require_design(design)
    by_scenario: dict[str, list[Mapping[str, object]]] = {}
    for row in rows:
        by_scenario.setdefault(str(row["scenario"]), []).append(row)
    out: dict[str, object] = {
        "design": design.identity(), "params": design.params.to_dict(),
        "rows": list(rows), "winners": {k: winner(v) for k, v in by_scenario.items()},
        "seeds": seeds if isinstance(seeds, int) else list(seeds),
    }
    if input_maps is not None:
        out["input_maps"] = list(input_maps)
    return out


def compare_figure(traces: Mapping[str, Trace], title: str) -> plt.Figure:
    """Heading (and reference) and rudder of each controller, one run each (deg)."""
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7.0, 5.0), sharex=True, layout="constrained")
    ref_drawn = False
    for i, (name, tr) in enumerate(traces.items()):
        if not ref_drawn:
            ax1.plot(tr.t, np.degrees(tr.psi_d), "k--", lw=1.2, label="reference")
            ref_drawn = True
        ax1.plot(tr.t, np.degrees(tr.psi), f"C{i}", lw=1.0, label=name)
        ax2.plot(tr.t, np.degrees(tr.delta), f"C{i}", lw=0.8, label=name)
    ax1.set_ylabel("heading psi (deg)")
    ax2.set_ylabel("rudder delta (deg)")
    ax2.set_xlabel("t (s)")
    ax1.set_title(title)
    ax1.legend(loc="best", fontsize=7, ncol=2)
    return fig


def write_figure(traces: Mapping[str, Trace], path: str | Path, title: str, *,
                 overwrite: bool = False) -> Path:
    """Write :func:`compare_figure` as PNG, atomically; refuse an existing file."""
    return save_png(compare_figure(traces, title), path, overwrite=overwrite, dpi=120,
                    hint="--force")
