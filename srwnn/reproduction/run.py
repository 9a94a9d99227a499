"""``srwnn reproduce``: the whole reproduction of Section IV for the design it is given.

:func:`reproduce` runs the stages of :mod:`srwnn.reproduction.stages` on ``design`` (every
check, simulation and figure is of that design, whatever its plant or network), writes the
figures, CSV and JSON files, ``report.md`` (:func:`srwnn.reproduction.report.render_report`)
and ``summary.json``, whose ``"design"`` names the design (``design.identity()``).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

from srwnn.numeric.files import (
    atomic_write_text,
    folder_lock,
    incomplete_marker,
    prepare_folder,
    write_json,
)
from srwnn.reproduction import stages
from srwnn.reproduction.certified import certified_section
from srwnn.reproduction.extras import extras_section
from srwnn.reproduction.report import render_report
from srwnn.symbolic.design import Design, require_design

#: Marker file: a folder holding it was written by ``srwnn reproduce`` and may be refreshed.
MARKER = ".srwnn-reproduce"


def prepare_output(out: Path, force: bool, say: Callable[[str], None] | None = None) -> Path:
    """Create ``out`` or accept it if it is empty, ours (marker) or ``force`` is given.

    Replacing an earlier reproduction (or writing into a foreign folder with ``force``) is
    announced through ``say``, never silent. An earlier reproduction's ``report.md`` and
    ``summary.json`` are removed first, so an interrupted refresh never shows the old report
    beside new data.

    Raises
    ------
    FileExistsError
        ``out`` is a non-empty folder not written by ``srwnn reproduce`` (or a file).
    """
    out = Path(out)
    state = prepare_folder(out, MARKER, force=force, owner="srwnn reproduce",
                           hint="--force")
    if state == "ours":
        for name in ("report.md", "summary.json"):
            (out / name).unlink(missing_ok=True)
    if say is not None and state != "new":
        what = "an earlier reproduction" if state == "ours" else "other files (--force)"
        say(f"{out} holds {what}; its report, figures and data are replaced")
    return out


def _count(name: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return value


def reproduce(
    out: str | Path,
    design: Design,
    *,
    seeds: int = 100,
    sweep_seeds: int = 50,
    quick: bool = False,
    compare_seeds: int = 20,
    force: bool = False,
    progress: bool = False,
    log: Callable[[str], None] | None = None,
) -> dict[str, object]:
    """Run the whole reproduction of ``design`` and write ``out/report.md``, figures and
    ``summary.json``.

    Parameters
    ----------
    out : path
        Output folder; refused if non-empty and not ours unless ``force``.
    design : Design
        What is derived, checked, simulated and drawn (``srwnn.reproduce`` reads a
        ControllerParams or ``None`` as the paper's design).
    seeds : int
        Seeds of the Table 1 Monte Carlo (>= 1; the report uses 100).
    sweep_seeds : int
        Seeds per point of the sensitivity sweep.
    quick : bool
        Shorter verification horizons (for tests); the drift study of the robust
        modifications runs 600 s instead of 1 h.
    compare_seeds : int
        Seeds of the 6-DOF controller comparison (the paper's design only).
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
    design = require_design(design)
    seeds, sweep_seeds = _count("seeds", seeds), _count("sweep_seeds", sweep_seeds)
    compare_seeds = _count("compare_seeds", compare_seeds)
    say = log or (lambda _msg: None)
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"{out} exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    # One reproduction at a time per folder: a second one fails at once, never interleaves.
    with folder_lock(out, wait=False):
        prepare_output(out, force, say)
        with incomplete_marker(out, "srwnn reproduce"):
            summary = stages.run_all(out, design, seeds, sweep_seeds, quick, progress, say)
            summary["extras"] = extras_section(out, design, seeds, compare_seeds, quick,
                                               progress, say, summary["timings"])
            t0 = time.perf_counter()  # issue 16: the certified set beside the Monte Carlo
            try:
                md, data = certified_section(design, out, quick=quick, overwrite=True)
            except ValueError as exc:  # a design the sampled certificate does not cover
                md, data = (f"\n## Certified set of the sampled loop (srwnn certify)\n\n"
                            f"Not applicable to this design: {exc}.\n", {"skipped": str(exc)})
            summary["certified_set"] = {"markdown": md, **data}
            summary["timings"]["certified set (srwnn certify)"] = time.perf_counter() - t0
            say(f"certified set: {time.perf_counter() - t0:.1f} s")
            summary["elapsed"] = time.perf_counter() - t_start
            atomic_write_text(out / "report.md", render_report(summary), overwrite=True)
            write_json(out / "summary.json", summary, overwrite=True)
    say(f"report: {out / 'report.md'} ({summary['elapsed']:.1f} s)")
    return summary


__all__ = ["MARKER", "prepare_output", "reproduce"]
