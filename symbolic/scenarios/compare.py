"""Small trackable manoeuvres for ``srwnn compare`` on the yaw plant (this module's own).

The paper's reference (``sin(0.7 t) + 2 cos(0.3 t)``) asks for up to 1.3 rad/s of yaw rate,
about five times what REMUS 100's rudder can hold at 0.5 rad (0.26 rad/s against the
cross-flow drag): every controller saturates and the tables measure the rudder limit. These
stay inside the rudder's authority, so the controllers' differences show:

* ``gentle-sine``: ``psi_d = 0.6 sin(0.15 t)`` (peak rate 0.09 rad/s), 120 s.
* ``gentle-steps``: smooth steps of +30, -30 and +15 deg every 30 s (``tanh`` edges, 4 s),
  120 s.
* ``gentle-turn``: a steady turn at 0.08 rad/s after a 5 s first-order spin-up, 120 s (the
  heading passes 9 rad: absolute heading as a network input grows without bound).

All start on the reference at rest, with the paper's disturbance ``r sin(5 t)``.
"""

from __future__ import annotations

import math

import casadi as ca

from srwnn.symbolic.scenarios.catalog import Scenario


def _sine(t: ca.SX) -> ca.SX:
    return 0.6 * ca.sin(0.15 * t)


_STEPS = ((10.0, math.radians(30)), (40.0, -math.radians(60)), (70.0, math.radians(45)))


def _steps(t: ca.SX) -> ca.SX:
    return sum(h / 2 * (1 + ca.tanh((t - t0) / 4.0)) for t0, h in _STEPS) - sum(
        h / 2 * (1 + math.tanh(-t0 / 4.0)) for t0, h in _STEPS)


def _turn(t: ca.SX) -> ca.SX:
    rc, tau = 0.08, 5.0
    return rc * (t - tau * (1 - ca.exp(-t / tau)))


#: Name -> Scenario of the small manoeuvres.
COMPARE_SCENARIOS: dict[str, Scenario] = {
    "gentle-sine": Scenario(name="gentle-sine", horizon=120.0, psi0=0.0, heading=_sine),
    "gentle-steps": Scenario(name="gentle-steps", horizon=120.0, psi0=0.0, heading=_steps),
    "gentle-turn": Scenario(name="gentle-turn", horizon=120.0, psi0=0.0, heading=_turn),
}


def find_scenario(name: str) -> Scenario:
    """A scenario of :data:`COMPARE_SCENARIOS`, else of ``srwnn.symbolic.scenarios.catalog``.

    Raises
    ------
    ValueError
        If neither knows ``name``.
    """
    if name in COMPARE_SCENARIOS:
        return COMPARE_SCENARIOS[name]
    from srwnn.symbolic.scenarios.catalog import SCENARIOS, get_scenario

    try:
        return get_scenario(name)
    except ValueError:
        raise ValueError(f"scenario must be one of {(*tuple(SCENARIOS), *COMPARE_SCENARIOS)}"
                         f", got {name!r}") from None
