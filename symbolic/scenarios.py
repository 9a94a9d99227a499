"""Named simulation scenarios: what the plant meets, not how the controller is tuned.

The paper states neither the horizon nor the initial state; the choices are recorded in
docs/paper-notes.md and are fields here, so another reading is one argument away.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from srwnn.symbolic.params import require_count, require_positive
from srwnn.symbolic.reference import paper_reference

SCENARIOS = ("paper",)


@dataclass(frozen=True)
class Scenario:
    """A closed-loop experiment: reference, disturbance, horizon and initial state.

    Parameters
    ----------
    name : str
        Label used in reports.
    disturbance : bool
        Whether ``d_r = r sin(5 t)`` acts on the yaw rate.
    horizon : float
        Simulated time, s, > 0.
    psi0, r0 : float
        Initial heading (rad) and yaw rate (rad/s).
    substeps : int
        RK4 substeps of the plant per controller sample (the zero-order hold).
    heading : callable
        Builds the reference ``psi_d(t)`` from a CasADi time symbol.
    """

    name: str = "paper"
    disturbance: bool = True
    horizon: float = 60.0
    psi0: float = 2.0
    r0: float = 0.0
    substeps: int = 10
    heading: Callable[[ca.SX], ca.SX] = field(default=paper_reference, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "horizon", require_positive("horizon", self.horizon))
        for name in ("psi0", "r0"):
            val = getattr(self, name)
            if isinstance(val, (np.floating, np.integer)):  # NumPy numbers as Python ones
                val = val.item()
            if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(
                val
            ):
                raise ValueError(f"{name} must be a finite number, got {val!r}")
            object.__setattr__(self, name, float(val))
        object.__setattr__(self, "substeps", require_count("substeps", self.substeps))

    def n_samples(self, T: float) -> int:
        """Number of controller samples that cover the horizon at period ``T``."""
        return int(round(self.horizon / require_positive("T", T)))

    def with_disturbance(self, on: bool) -> Scenario:
        """Return a copy with the disturbance switched ``on`` or off."""
        return replace(self, disturbance=bool(on))


def paper_scenario(disturbance: bool = True) -> Scenario:
    """Section IV: ``psi_d = sin(0.7 t) + 2 cos(0.3 t)``, optional ``d_r = r sin(5 t)``.

    Horizon 60 s, starting on the reference heading ``psi(0) = psi_d(0) = 2 rad`` at rest
    (``r(0) = 0``); both are this project's choices (docs/paper-notes.md).
    """
    return Scenario(name="paper", disturbance=disturbance)


def get_scenario(name: str, disturbance: bool = True) -> Scenario:
    """Look a scenario up by name.

    Raises
    ------
    ValueError
        If ``name`` is not one of :data:`SCENARIOS`.
    """
    if name == "paper":
        return paper_scenario(disturbance)
    raise ValueError(f"scenario must be one of {SCENARIOS}, got {name!r}")
