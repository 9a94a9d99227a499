"""Single-precision C from CasADi's generated code: float type, float literals, float libm.

CasADi's code generator takes ``casadi_real`` as an option but prints every constant as a
double literal (``-3.6974789915966388e-01``, ``2.``) and calls the double functions of
``<math.h>`` (``exp``, ``fabs``, ``fmin``, ...). Compiled with ``casadi_real = float`` that
code promotes to double at every call and every constant, which is slow on a single-precision
FPU (Cortex-M4F: software double) and not what the rounding bound describes. :func:`to_single`
rewrites both: each literal becomes the nearest float, printed with 9 significant digits (a
float's exact round-trip, so the literal in the C *is* ``float32(c)``) and the ``f`` suffix;
each libm call becomes its ``f`` variant. The result compiles clean under
``-Wdouble-promotion -Werror`` (tested).
"""

from __future__ import annotations

import re

import numpy as np

#: Accepted precisions; "double" is the default everywhere.
PRECISIONS = ("double", "single")

#: The C type of each precision.
C_TYPE = {"double": "double", "single": "float"}

#: Unit roundoff u of each precision (round to nearest): |fl(x) - x| <= u |x|.
UNIT_ROUNDOFF = {"double": 2.0 ** -53, "single": 2.0 ** -24}

#: libm functions CasADi may call; each has an ``f`` variant in C99.
LIBM = (
    "exp", "log", "sin", "cos", "tan", "sqrt", "fabs", "fmin", "fmax", "tanh", "sinh",
    "cosh", "asin", "acos", "atan", "atan2", "pow", "floor", "ceil", "fmod", "erf", "log1p",
    "expm1", "copysign", "hypot",
)

_LIBM_RE = re.compile(r"(?<![\w.])(" + "|".join(LIBM) + r")\s*\(")
# A decimal floating literal as CasADi prints it: digits with a point and/or an exponent.
# Identifiers (a01), hex and integer literals (array indices, 0) are left alone.
_LITERAL_RE = re.compile(
    r"(?<![\w.])((?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+)(?![\w.])"
)


def check_precision(precision: object) -> str:
    """Validate a precision name.

    Raises
    ------
    ValueError
        ``precision`` is not one of :data:`PRECISIONS`.
    """
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {PRECISIONS}, got {precision!r}")
    return str(precision)


def float_literal(value: float) -> str:
    """The C float literal of ``float32(value)``, exact (9 significant digits, ``f``).

    Raises
    ------
    ValueError
        The constant overflows single precision (its literal would be an infinity).
    """
    with np.errstate(over="ignore"):
        f = np.float32(value)
    if not np.isfinite(f) and np.isfinite(value):
        raise ValueError(f"the constant {value!r} of the graph overflows single precision")
    text = f"{float(f):.9g}"
    if "e" not in text and "." not in text:
        text += "."
    return text + "f"


def to_single(casadi_c: str) -> str:
    """Rewrite CasADi's C for ``casadi_real = float``: float literals and float libm calls.

    Only the generated bodies and CasADi's helper functions are touched; the preprocessor
    lines (``__STDC_VERSION__ < 199901L``) carry no floating literal.
    """
    out = []
    for line in casadi_c.splitlines():
        if line.lstrip().startswith("#"):
            out.append(line)
            continue
        line = _LITERAL_RE.sub(lambda m: float_literal(float(m.group(1))), line)
        line = _LIBM_RE.sub(lambda m: m.group(1) + "f(", line)
        out.append(line)
    return "\n".join(out) + "\n"
