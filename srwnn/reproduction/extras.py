"""The sections of ``srwnn reproduce`` beyond Section IV: robust laws and the 6-DOF comparison.

Each stage computes with :mod:`srwnn.numeric` / :mod:`srwnn.verification` and returns its
Markdown and its figures as data; :func:`srwnn.reproduction.run.reproduce` puts both into
the report and ``summary.json``. They apply to the paper's family of designs (the SRWNN on
the REMUS yaw plant, no modification: the robust section adds each modification to it, the
comparison runs it on the 6-DOF REMUS 100 with that vehicle's rudder limit); for any other
design :func:`extras_section` says why they did not run.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

from srwnn.numeric.compare.report import format_table, write_figure
from srwnn.numeric.compare.tables import compare_rows, winner
from srwnn.reproduction.robust import robust_section
from srwnn.symbolic.design import Design
from srwnn.symbolic.plants.library import get_plant

#: Manoeuvres of the 6-DOF comparison (issue 10): the standard zigzag, heading steps, a slow
#: sweep and a turning circle.
COMPARE_MANOEUVRES = ("zigzag", "steps", "sweep", "turn")

#: The 6-DOF REMUS 100 rudder limit the compared designs are given (the plant's own 15 deg).
COMPARE_RUDDER_LIMIT = math.radians(15.0)


def comparison_section(out: Path, design: Design, seeds: int, *, progress: bool = False,
                       manoeuvres: tuple[str, ...] = COMPARE_MANOEUVRES,
                       say: Callable[[str], None] | None = None) -> tuple[str, dict]:
    """Every controller of ``srwnn compare`` on the 6-DOF REMUS 100, one table a manoeuvre.

    The design runs with its own gains, untuned, on the 6-DOF plant with that vehicle's
    15 deg rudder limit; the baselines' gains follow their stated rules (docs/compare.md).
    """
    on_6dof = design.replace(plant=get_plant("6dof"), delta_max=COMPARE_RUDDER_LIMIT)
    lines = ["## Controllers compared on the 6-DOF REMUS 100 (issue 10)", "",
             "`srwnn compare --plant 6dof`: the design (its gains, untuned, rudder "
             "limit 15 deg), the same law without a network, the WNN (theta = 0), a Gaussian "
             "RBF network, a PID and Fossen's integral sliding-mode autopilot, whose gains "
             "come from stated rules on the plant's nominal model (docs/compare.md). Median "
             f"[5 %, 95 %] over {seeds} seeds of the random initial weights; a diverged run "
             "counts as an infinite error. The plant and its choices: docs/plants.md.", ""]
    data: dict[str, object] = {"seeds": seeds, "rows": {}, "winners": {}, "figures": {}}
    for name in manoeuvres:
        traces: dict = {}
        rows = compare_rows(on_6dof, name, seeds, progress=progress, traces=traces)
        data["rows"][name] = rows
        data["winners"][name] = winner(rows)
        fig = f"compare_6dof_{name}.png"
        write_figure(traces, out / fig, f"6-DOF REMUS 100, {name}", overwrite=True)
        data["figures"][name] = fig
        lines += [f"### {name}", "", "```", format_table(rows).rstrip(), "```", "",
                  f"![heading and rudder, {name}]({fig})", ""]
        if say is not None:
            say(f"compare 6dof/{name}: lowest RMS {data['winners'][name]}")
    won = sorted(set(data["winners"].values()))
    lines.append("Lowest RMS heading error on each manoeuvre: "
                 + ", ".join(f"{k}: {v}" for k, v in data["winners"].items())
                 + (". The design wins none of them." if "srwnn" not in won else "."))
    lines.append("")
    return "\n".join(lines), data


def extras_applies(design: Design) -> tuple[bool, str]:
    """Whether the extra sections apply to ``design`` (module docstring), and why not."""
    if design.approximator.family != "srwnn" or design.plant.kind != "remus-yaw":
        return False, "they study the paper's SRWNN on the REMUS yaw plant"
    if design.modification.name != "none":
        return False, "the robust section adds each modification to the paper's laws"
    return True, ""


def extras_section(out: Path, design: Design, seeds: int, compare_seeds: int, quick: bool,
                   progress: bool, say: Callable[[str], None], timings: dict[str, float]
                   ) -> dict[str, object]:
    """The robust-modification and 6-DOF comparison sections, where they apply."""
    applies, why = extras_applies(design)
    if not applies:
        return {"skipped": f"robust modifications and 6-DOF comparison not run: {why}"}
    extras: dict[str, object] = {}
    t0 = time.perf_counter()
    md, data = robust_section(out, design, horizon=600.0 if quick else 3600.0,
                              seeds=min(seeds, 100), overwrite=True, progress=progress)
    extras["robust"] = {"markdown": md, **data}
    timings["robust modifications"] = time.perf_counter() - t0
    say(f"robust modifications: {timings['robust modifications']:.1f} s")
    t0 = time.perf_counter()
    md, data = comparison_section(out, design, compare_seeds, progress=progress, say=say)
    extras["compare_6dof"] = {"markdown": md, **data}
    timings["6-DOF comparison"] = time.perf_counter() - t0
    say(f"6-DOF comparison: {timings['6-DOF comparison']:.1f} s")
    return extras
