"""The one set of input validators: each returns the value or raises ``ValueError`` naming it.

Every frozen parameter object (ControllerParams, the plants, networks and modifications)
validates its fields with these, so a bad value gets the same one-line message everywhere.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import casadi as ca
import numpy as np


def require_finite(name: str, value: object) -> float:
    """Return ``value`` as a finite float, or raise ``ValueError`` naming ``name``."""
    if isinstance(value, np.generic) and not isinstance(value, np.bool_):
        value = value.item()
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


def require_positive(name: str, value: object) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` naming ``name``.

    Parameters
    ----------
    name : str
        Field name used in the error message.
    value : object
        Candidate value; must be a finite real number > 0.

    Returns
    -------
    float
    """
    value = require_finite(name, value)
    if value <= 0.0:
        raise ValueError(f"{name} must be positive, got {value!r}")
    return value


def require_nonnegative(name: str, value: object) -> float:
    """Return ``value`` as a finite float >= 0, or raise ``ValueError`` naming ``name``."""
    value = require_finite(name, value)
    if value < 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return value


def require_count(name: str, value: object) -> int:
    """Return ``value`` as an int >= 1, or raise ``ValueError`` naming ``name``.

    NumPy integers are accepted; bools and floats are not.
    """
    if isinstance(value, np.integer):
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


def require_function(name: str, f: object, n_in: int, n_out: int) -> ca.Function:
    """``f`` if it is a CasADi Function of ``n_in`` inputs and ``n_out`` outputs, without free
    variables; else ``ValueError`` naming ``name``."""
    if not isinstance(f, ca.Function):
        raise ValueError(f"{name} must be a casadi.Function, got {type(f).__name__}")
    if f.n_in() != n_in or f.n_out() != n_out:
        raise ValueError(
            f"{name} must have {n_in} input(s) and {n_out} output(s), got "
            f"{f.n_in()} and {f.n_out()}"
        )
    if f.has_free():
        raise ValueError(f"{name} has free variables {f.get_free()!r}")
    return f


def finite_vector(name: str, value: object, size: int | None = None) -> tuple[float, ...]:
    """``value`` as a tuple of finite floats (of ``size`` entries if given), or ``ValueError``."""
    try:
        arr = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a vector of numbers, got {value!r}") from None
    if size is not None and arr.size != size:
        raise ValueError(f"{name} must have {size} entries, got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()!r}")
    return tuple(float(v) for v in arr)


def first_line(exc: BaseException) -> str:
    """``Type: message`` of an exception in one line (CasADi's messages run over several)."""
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    return f"{type(exc).__name__}: {lines[0][:300]}" if lines else type(exc).__name__


def scalar_of_part(part: str, fn: Callable[..., object], *args: object,
                   **kwargs: object) -> ca.SX:
    """Call ``fn``, a user callable of the design part ``part``, and return its result as a
    1 x 1 ``casadi.SX``.

    A design's disturbance ``(t, x) -> d`` and Lyapunov candidate ``(E1, E2, A_tilde,
    theta_u_tilde, lambda1=, lambda2=) -> V`` are the user's code: a wrong signature, an
    error inside or a result that is not one number or scalar expression (a string, None, a
    vector) is a ``ValueError`` naming the part, in one line, not a TypeError from deep in
    a graph build.

    Raises
    ------
    ValueError
        Naming ``part``.
    """
    try:
        out = fn(*args, **kwargs)
    except Exception as exc:  # the user's code: any failure is a failure of this part
        raise ValueError(f"{part}: calling it raised {first_line(exc)}") from exc
    try:
        expr = out if isinstance(out, ca.SX) else ca.SX(out)
    except Exception:
        raise ValueError(f"{part} must return one number or a scalar casadi.SX expression, "
                         f"got {type(out).__name__} {str(out)[:80]!r}") from None
    if expr.numel() != 1:
        raise ValueError(f"{part} must return a scalar, got a {expr.size1()}x{expr.size2()} "
                         "expression")
    return expr
