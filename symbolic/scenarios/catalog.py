"""Named simulation scenarios: what the plant meets, not how the controller is tuned.

The paper states neither the horizon nor the initial state; the choices are recorded in
docs/paper-notes.md and are fields here, so another reading is one argument away.

Besides ``paper``, the standard manoeuvres (docs/plants.md), each 200 s, starting on the
reference (``psi0 = psi_d(0)``, ``r0 = psi_d_dot(0)``), calm water (the paper's disturbance off
unless asked for; the plant's own unmodelled dynamics are the uncertainty):

- ``zigzag``: a 20 deg / 20 deg zigzag *as a reference*: a +-20 deg square-wave heading
  command, switched every 25 s, through Fossen's third-order reference model. (The true
  zigzag test switches the rudder when the heading crosses 20 deg, a closed-loop event on a
  rudder-driven plant; a heading controller needs a reference, so this is the reference
  reading of it.)
- ``steps``: heading changes of +60, -90, +45 and -120 deg from 135 deg; the first one
  crosses +-180 deg, which the wrapped heading error must take the short way.
- ``sweep``: a slow sinusoid, 30 deg amplitude, 60 s period.
- ``turn``: a turning circle, 5 deg/s ordered at t = 5 s (the heading runs through +-180 deg
  about every 72 s).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from srwnn.symbolic.scenarios.reference import (
    ReferenceModel,
    Sinusoid,
    SteadyTurn,
    StepSequence,
    paper_reference,
)
from srwnn.symbolic.validate import require_count, require_positive

#: Horizon of the manoeuvres, s.
MANOEUVRE_HORIZON = 200.0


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


@functools.cache
def paper_scenario(disturbance: bool = True) -> Scenario:
    """Section IV: ``psi_d = sin(0.7 t) + 2 cos(0.3 t)``, optional ``d_r = r sin(5 t)``.

    Horizon 60 s, starting on the reference heading ``psi(0) = psi_d(0) = 2 rad`` at rest
    (``r(0) = 0``); both are this project's choices (docs/paper-notes.md).
    """
    return Scenario(name="paper", disturbance=disturbance)


@functools.cache
def zigzag_scenario(amplitude_deg: float = 20.0, switch_period: float = 25.0,
                    horizon: float = MANOEUVRE_HORIZON, disturbance: bool = False) -> Scenario:
    """The 20/20 zigzag read as a reference: a +-``amplitude`` heading square wave.

    The first change (+amplitude) is ordered at 5 s, then the sign flips every
    ``switch_period`` s; each change passes through :class:`ReferenceModel`.
    """
    a = math.radians(require_positive("amplitude_deg", amplitude_deg))
    period = require_positive("switch_period", switch_period)
    horizon = require_positive("horizon", horizon)
    times = [5.0 + k * period for k in range(int((horizon - 5.0) // period) + 1)]
    steps = tuple((tk, a if k == 0 else (-2 * a if k % 2 else 2 * a))
                  for k, tk in enumerate(times) if tk < horizon)
    return Scenario(name="zigzag", disturbance=disturbance, horizon=horizon, psi0=0.0, r0=0.0,
                    heading=StepSequence(0.0, steps, ReferenceModel()))


@functools.cache
def steps_scenario(horizon: float = MANOEUVRE_HORIZON, disturbance: bool = False) -> Scenario:
    """Heading changes +60 (crossing +-180), -90, +45, -120 deg from 135 deg."""
    psi0 = math.radians(135.0)
    steps = tuple((tk, math.radians(d)) for tk, d in
                  ((5.0, 60.0), (55.0, -90.0), (105.0, 45.0), (145.0, -120.0)) if tk < horizon)
    return Scenario(name="steps", disturbance=disturbance, horizon=horizon, psi0=psi0, r0=0.0,
                    heading=StepSequence(psi0, steps, ReferenceModel()))


@functools.cache
def sweep_scenario(amplitude_deg: float = 30.0, period: float = 60.0,
                   horizon: float = MANOEUVRE_HORIZON, disturbance: bool = False) -> Scenario:
    """``psi_d = A sin(2 pi t / P)``; starts on it with ``r0 = 2 pi A / P``."""
    a = math.radians(require_positive("amplitude_deg", amplitude_deg))
    period = require_positive("period", period)
    return Scenario(name="sweep", disturbance=disturbance, horizon=horizon, psi0=0.0,
                    r0=2 * math.pi * a / period, heading=Sinusoid(a, period, 0.0))


@functools.cache
def turn_scenario(rate_deg_s: float = 5.0, horizon: float = MANOEUVRE_HORIZON,
                  disturbance: bool = False) -> Scenario:
    """A turning circle: ``rate_deg_s`` ordered at 5 s through the reference model."""
    rate = math.radians(require_positive("rate_deg_s", rate_deg_s))
    return Scenario(name="turn", disturbance=disturbance, horizon=horizon, psi0=0.0, r0=0.0,
                    heading=SteadyTurn(rate, 0.0, 5.0, ReferenceModel()))


#: The scenario registry: name -> factory (``disturbance=`` keyword). A manoeuvre is a
#: reference builder (symbolic/scenarios/reference.py or a new module) plus one line here.
SCENARIO_FACTORIES: dict[str, Callable[..., Scenario]] = {
    "paper": paper_scenario,
    "zigzag": zigzag_scenario,
    "steps": steps_scenario,
    "sweep": sweep_scenario,
    "turn": turn_scenario,
}

#: Scenario names :func:`get_scenario` knows (at import; the registry is the truth).
SCENARIOS = tuple(SCENARIO_FACTORIES)


def get_scenario(name: str, disturbance: bool | None = None) -> Scenario:
    """Look a scenario up by name (one shared object per name and disturbance).

    Parameters
    ----------
    name : str
        One of :data:`SCENARIOS`.
    disturbance : bool, optional
        Switch the paper's yaw disturbance on or off; ``None``: the scenario's default (on
        for ``paper``, off for the manoeuvres).

    Raises
    ------
    ValueError
        If ``name`` is not one of :data:`SCENARIOS`.
    """
    if name not in SCENARIO_FACTORIES:
        raise ValueError(f"scenario must be one of {tuple(SCENARIO_FACTORIES)}, got {name!r}")
    if disturbance is None:
        return SCENARIO_FACTORIES[name]()
    return SCENARIO_FACTORIES[name](disturbance=bool(disturbance))


def as_scenario(scenario: object) -> Scenario:
    """``scenario``, or the paper scenario for ``None``.

    Raises
    ------
    ValueError
        For anything that is not a Scenario (a name is looked up with :func:`get_scenario`).
    """
    if scenario is None:
        return paper_scenario()
    if not isinstance(scenario, Scenario):
        raise ValueError(f"scenario must be a Scenario, got {scenario!r}")
    return scenario
