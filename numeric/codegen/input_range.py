"""The input range of the generated ``srwnn_step`` (docs/c-controller.md, "Input range").

Every input and state entry of the step must satisfy ``|v| <= SRWNN_INPUT_MAX``, and a status-0
command ``|delta| <= SRWNN_DELTA_LIMIT`` (the rudder limit, or the range if there is none);
outside it the step is refused (status 3 for inputs, 4 for outputs) with the safe output. One
finite outlier (a glitched ``r = 1e150``) would otherwise move ``A_hat`` to about ``1e296`` and
every later step would command full rudder with status 0.
"""

from __future__ import annotations

import math

import numpy as np

from srwnn.numeric.codegen.precision import check_precision

#: Default input range of ``srwnn_step``: every input and state entry within +-1e6
#: (docs/c-controller.md, "Input range", says why this value).
INPUT_MAX = 1e6


def check_input_max(value: object, precision: str = "double") -> float:
    """The input range of ``srwnn_step``, validated and rounded to the C's type.

    Raises
    ------
    ValueError
        Naming ``input_max``, unless a finite number > 0 that the precision can hold.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"input_max must be a number, got {value!r}")
    out = float(value)
    if not (math.isfinite(out) and out > 0):
        raise ValueError(f"input_max must be a finite number > 0, got {value!r}")
    if check_precision(precision) == "single":
        tiny, huge = float(np.finfo(np.float32).tiny), float(np.finfo(np.float32).max)
        if not tiny <= out <= huge:
            raise ValueError(f"input_max must be within single precision's range, got {value!r}")
        out = float(np.float32(out))
    return out


def c_literal(value: float, precision: str) -> str:
    """``value`` (representable in the precision) as an exact C literal of ``srwnn_real``."""
    text = repr(float(value))
    if "e" not in text and "." not in text:
        text += ".0"
    return text + ("f" if precision == "single" else "")


def range_fields(precision: str, input_max: float, delta_max: float) -> dict[str, object]:
    """Template fields of the input range and the command's bound (docs/c-controller.md)."""
    limit = min(delta_max, input_max)
    if precision == "single":
        # the clamp's literal in single precision is float32(delta_max) (precision.py)
        limit = float(np.float32(limit))
    return {"INPUT_MAX": c_literal(input_max, precision), "INPUT_MAX_DOC": f"{input_max:g}",
            "DELTA_LIMIT": c_literal(limit, precision),
            "FABS": "fabsf" if precision == "single" else "fabs"}
