"""The status codes of the generated C functions and what the Python binding raises for them.

Every function of ``srwnn_controller.h`` returns a status; :func:`check_status` turns a
non-zero one into the exception the house rules ask for: bad input (a NaN or an entry
outside the input range) is a ``ValueError`` naming the entry, a run-time fault of the
controller a :class:`ControllerFaultError` (an :class:`~srwnn.symbolic.errors.SrwnnError`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from srwnn.symbolic.errors import SrwnnError

#: Status codes of the generated functions (srwnn_controller.h).
SRWNN_OK, SRWNN_ERR_ARGUMENT, SRWNN_ERR_NONFINITE_INPUT, SRWNN_ERR_NONFINITE_OUTPUT = 0, -1, 1, 2
SRWNN_ERR_INPUT_RANGE, SRWNN_ERR_OUTPUT_RANGE = 3, 4
#: Name of each status code.
STATUS_NAMES = {SRWNN_OK: "SRWNN_OK", SRWNN_ERR_ARGUMENT: "SRWNN_ERR_ARGUMENT",
                SRWNN_ERR_NONFINITE_INPUT: "SRWNN_ERR_NONFINITE_INPUT",
                SRWNN_ERR_NONFINITE_OUTPUT: "SRWNN_ERR_NONFINITE_OUTPUT",
                SRWNN_ERR_INPUT_RANGE: "SRWNN_ERR_INPUT_RANGE",
                SRWNN_ERR_OUTPUT_RANGE: "SRWNN_ERR_OUTPUT_RANGE"}


class ControllerFaultError(SrwnnError):
    """The compiled controller refused a step: finite inputs gave a non-finite result.

    The C function returned ``SRWNN_ERR_NONFINITE_OUTPUT`` (or, for the step,
    ``SRWNN_ERR_OUTPUT_RANGE``: a finite result outside the input range) and wrote its safe
    output (``delta = 0``, the state held); the binding raises instead of returning that.
    """


def offending_entry(named: Sequence[tuple[str, np.ndarray]], limit: float = np.inf) -> str:
    """``"x[1] = nan"`` for the first entry of the named buffers that is not finite (or not
    within ``+-limit``)."""
    for name, arr in named:
        arr = np.asarray(arr).reshape(-1)
        bad = np.flatnonzero(~np.isfinite(arr) | ~(np.abs(arr) <= limit))
        if bad.size:
            return f"{name}[{int(bad[0])}] = {float(arr[bad[0]])!r}"
    return "an input"  # pragma: no cover - the C saw one


def check_status(status: int, what: str, named: Sequence[tuple[str, np.ndarray]],
                 input_max: float = np.inf) -> None:
    """Raise for a non-zero status of a generated function.

    Parameters
    ----------
    status : int
    what : str
        The C function, for the message.
    named : sequence of (str, ndarray)
        Its inputs, to name the offending entry.
    input_max : float
        The package's input range (``SRWNN_INPUT_MAX``).

    Raises
    ------
    ValueError
        ``SRWNN_ERR_NONFINITE_INPUT``, ``SRWNN_ERR_INPUT_RANGE`` (naming the entry) or
        ``SRWNN_ERR_ARGUMENT``.
    ControllerFaultError
        ``SRWNN_ERR_NONFINITE_OUTPUT``, ``SRWNN_ERR_OUTPUT_RANGE`` or an unknown code.
    """
    if status == SRWNN_OK:
        return
    if status == SRWNN_ERR_NONFINITE_INPUT:
        raise ValueError(f"{what}: inputs must be finite, got {offending_entry(named)} "
                         "(the C returned SRWNN_ERR_NONFINITE_INPUT, delta = 0)")
    if status == SRWNN_ERR_INPUT_RANGE:
        raise ValueError(f"{what}: inputs must be within the input range |v| <= "
                         f"{input_max:g}, got {offending_entry(named, input_max)} (the C "
                         "returned SRWNN_ERR_INPUT_RANGE, delta = 0)")
    if status == SRWNN_ERR_ARGUMENT:
        raise ValueError(f"{what}: the C refused its arguments (SRWNN_ERR_ARGUMENT)")
    if status == SRWNN_ERR_NONFINITE_OUTPUT:
        raise ControllerFaultError(
            f"{what}: finite inputs gave a non-finite result (overflow); the C returned "
            "SRWNN_ERR_NONFINITE_OUTPUT and its safe output delta = 0")
    if status == SRWNN_ERR_OUTPUT_RANGE:
        raise ControllerFaultError(
            f"{what}: a result left the input range |v| <= {input_max:g} (or the command its "
            "limit); the C returned SRWNN_ERR_OUTPUT_RANGE and its safe output delta = 0")
    raise ControllerFaultError(f"{what}: unknown status {status} from the C")
