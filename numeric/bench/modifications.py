"""Step time of each robust modification relative to ``none`` (issue 9, item 6).

Each modification's generated step is compiled with the C timing loop
(:func:`srwnn.numeric.bench.timing.step_timer`) and timed on the same typical input,
interleaved with ``none`` in rounds so that machine load hits all of them alike; the ratio
is of the fastest rounds within one run (load on a shared machine only adds time).
The goal is <= 1.3x; it is measured, never asserted.
"""

from __future__ import annotations

import numpy as np

from srwnn.numeric.bench.timing import step_timer, typical_inputs
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.modifications import MODIFICATIONS

#: The step-time ratio the issue asks for (a goal, reported, not a test).
RATIO_GOAL = 1.3


def modification_step_ratios(design: Design, *, rounds: int = 15,
                             n_iter: int = 200_000) -> dict[str, dict[str, object]]:
    """Median ns per step of each modification of the registry on ``design``, and its ratio
    to ``none``.

    Each modification is ``design.replace(modification=name)`` with its default settings.

    Returns
    -------
    dict
        ``modification -> {"ns_per_step" (fastest round), "ns_median", "ratio",
        "meets_goal"}`` (a JSON output that holds it names ``design`` at its top level).
    """
    design = require_design(design)
    timers = {m: step_timer(design.replace(modification=m)) for m in MODIFICATIONS}
    inputs = typical_inputs(design)
    times: dict[str, list[float]] = {m: [] for m in MODIFICATIONS}
    for _ in range(rounds):
        for m, timer in timers.items():
            times[m].append(timer.ns_per_step(inputs, n_iter))
    # the fastest round of each: the machine is shared, load only ever adds time
    base = float(np.min(times["none"]))
    out: dict[str, dict[str, object]] = {}
    for m in MODIFICATIONS:
        ns = float(np.min(times[m]))
        out[m] = {"ns_per_step": ns, "ns_median": float(np.median(times[m])),
                  "ratio": ns / base, "meets_goal": ns / base <= RATIO_GOAL}
    return out
