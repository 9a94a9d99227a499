"""The sections of ``srwnn reproduce`` beyond Section IV: robust laws and the 6-DOF comparison.

Each stage computes with :mod:`srwnn.numeric` / :mod:`srwnn.verification` and returns its
Markdown and its figures as data; :func:`srwnn.commands.reproduce.reproduce` puts both into
the report and ``summary.json``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

#: Manoeuvres of the 6-DOF comparison (issue 10): the standard zigzag, heading steps, a slow
#: sweep and a turning circle.
COMPARE_MANOEUVRES = ("zigzag", "steps", "sweep", "turn")

#: The 6-DOF REMUS 100 rudder limit the compared designs are given (the plant's own 15 deg).
COMPARE_RUDDER_LIMIT = math.radians(15.0)


def comparison_section(out: Path, seeds: int, *, progress: bool = False,
                       manoeuvres: tuple[str, ...] = COMPARE_MANOEUVRES,
                       say: Callable[[str], None] | None = None) -> tuple[str, dict]:
    """Every controller of ``srwnn compare`` on the 6-DOF REMUS 100, one table a manoeuvre.

    The paper's design runs with Table 1's gains, untuned, and the plant's 15 deg rudder
    limit; the baselines' gains follow their stated rules (docs/compare.md).
    """
    from srwnn.numeric.compare.report import format_table, write_figure
    from srwnn.numeric.compare.tables import compare_rows, winner
    from srwnn.symbolic.params import ControllerParams

    params = ControllerParams(delta_max=COMPARE_RUDDER_LIMIT)
    lines = ["## Controllers compared on the 6-DOF REMUS 100 (issue 10)", "",
             "`srwnn compare --plant 6dof`: the paper's design (Table 1 gains, untuned, rudder "
             "limit 15 deg), the same law without a network, the WNN (theta = 0), a Gaussian "
             "RBF network, a PID and Fossen's integral sliding-mode autopilot, whose gains "
             "come from stated rules on the plant's nominal model (docs/compare.md). Median "
             f"[5 %, 95 %] over {seeds} seeds of the random initial weights; a diverged run "
             "counts as an infinite error. The plant and its choices: docs/plants.md.", ""]
    data: dict[str, object] = {"seeds": seeds, "rows": {}, "winners": {}, "figures": {}}
    for name in manoeuvres:
        traces: dict = {}
        rows = compare_rows("6dof", name, seeds, params=params, progress=progress,
                            traces=traces)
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
                 + (". The paper's design wins none of them." if "srwnn" not in won else "."))
    lines.append("")
    return "\n".join(lines), data


def robust_stage(out: Path, params: object, *, horizon: float, seeds: int,
                 progress: bool = False) -> tuple[str, dict]:
    """The "robust modifications" section (issue 9), via :mod:`srwnn.reproduction.robust`."""
    from srwnn.reproduction.robust import robust_section

    return robust_section(out, params, horizon=horizon, seeds=seeds, overwrite=True,
                          progress=progress)
