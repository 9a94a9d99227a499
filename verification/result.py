"""The one result type of every check: :class:`CheckResult`.

Every check of srwnn (a sympy proof, an interval certificate, an oracle comparison, a check
along trajectories) returns ``CheckResult(name, passed, figure, detail, source, data)``:
``figure`` is the headline number (a count of A_tilde terms left, a largest error, a
certified fraction) or ``None``, ``detail`` the sentence a person reads, ``source`` the
``module:qualname`` of the function that ran (:func:`source_of`, derived from the function
object so that it cannot go stale when a function moves) and ``data`` what else was
measured, JSON-friendly. The registry that decides which checks apply to a design is
:mod:`srwnn.verification.checks`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np


def source_of(fn: Callable[..., object]) -> str:
    """``"module:qualname"`` of the function ``fn`` (the ``source`` of its results)."""
    return f"{fn.__module__}:{fn.__qualname__}"


def strict_json(value: object) -> object:
    """``value`` with tuples as lists, NumPy scalars as Python numbers and non-finite floats
    as ``None`` (strict JSON: no NaN, no inf)."""
    if isinstance(value, Mapping):
        return {str(k): strict_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict_json(v) for v in value]
    if isinstance(value, np.ndarray):
        return [strict_json(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


@dataclass(frozen=True)
class CheckResult:
    """One verification's outcome.

    Attributes
    ----------
    name : str
        What was checked.
    passed : bool
    figure : float or None
        The headline number (``None`` when the check has none); never NaN in JSON. A
        non-finite figure makes the result a failure, whatever ``passed`` says.
    detail : str
        One or two sentences: the claim, what was found, the figure in words.
    source : str
        ``module:qualname`` of the function that ran the check (:func:`source_of`).
    data : mapping
        What else was measured (numbers, flags, short lists), for reports and tests.

    Raises
    ------
    ValueError
        If ``figure`` is not a number or None, or ``data`` not a mapping.
    """

    name: str
    passed: bool
    figure: float | None
    detail: str
    source: str
    data: Mapping[str, object] = field(default_factory=dict)

    def __post_init__(self) -> None:
        fig = self.figure
        if fig is not None:
            if isinstance(fig, np.generic):
                fig = fig.item()
            if isinstance(fig, bool) or not isinstance(fig, (int, float)):
                raise ValueError(f"figure must be a number or None, got {fig!r}")
            object.__setattr__(self, "figure", float(fig))
        passed = bool(self.passed)
        if self.figure is not None and not math.isfinite(self.figure):
            # a NaN or inf headline is never a pass: whatever was measured did not come out
            # as a number (a NaN plant once passed every check)
            if passed:
                object.__setattr__(self, "detail", f"{self.detail} (FAILED: the figure is "
                                   f"{self.figure}, not a finite number)")
            passed = False
        object.__setattr__(self, "passed", passed)
        if not isinstance(self.data, Mapping):
            raise ValueError(f"data must be a mapping, got {self.data!r}")
        object.__setattr__(self, "data", dict(self.data))  # a copy: the caller's may change

    def to_dict(self) -> dict[str, object]:
        """``{"name", "passed", "figure", "detail", "source", "data"}``, strict JSON."""
        fig = self.figure
        return {"name": self.name, "passed": self.passed,
                "figure": fig if fig is None or math.isfinite(fig) else None,
                "detail": self.detail, "source": self.source,
                "data": strict_json(self.data)}

    def figure_text(self) -> str:
        """The figure for a table: ``4.2e-13``, ``3``, or an em dash for ``None``."""
        fig = self.figure
        if fig is None or not math.isfinite(fig):
            return "—"
        return f"{fig:.0f}" if fig.is_integer() and abs(fig) < 1e6 else f"{fig:.3g}"


def data_sentence(data: Mapping[str, object]) -> str:
    """The scalar entries of ``data`` as one readable sentence (``key value; ...``)."""
    parts = []
    for k, v in data.items():
        key = k.replace("_", " ")
        if isinstance(v, (bool, np.bool_)):
            parts.append(f"{key}: {'yes' if v else 'no'}")
        elif isinstance(v, (int, float, np.number)):
            parts.append(f"{key} {v:.3g}" if math.isfinite(v) else f"{key} {v}")
    return "; ".join(parts)


__all__ = ["CheckResult", "data_sentence", "source_of", "strict_json"]
