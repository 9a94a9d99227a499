"""What a member of a plant family draws (:mod:`srwnn.symbolic.plants.families`).

The ranges are the issue's (uniform draws): each hydrodynamic coefficient scaled in
``[0.8, 1.2]``, the rudder effectiveness in ``[0.7, 1.3]``, the actuator's time constant in
``[0.05, 0.3]`` s, a current of ``[0, 0.3]`` m/s from any direction, the forward speed in
``[1.0, 2.0]`` m/s. Member ``index`` of family seed ``seed`` draws from
``numpy.random.SeedSequence([seed, index])``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from srwnn.symbolic.plants.remus_coefficients import PRESTERO

#: The ranges every member is drawn from (uniform), as the issue states them.
RANGES: dict[str, tuple[float, float]] = {
    "coefficient_scale": (0.8, 1.2),
    "rudder_scale": (0.7, 1.3),
    "actuator_tau": (0.05, 0.3),
    "current_speed": (0.0, 0.3),
    "current_direction": (-math.pi, math.pi),
    "speed": (1.0, 2.0),
}

#: Prestero's entries that are not hydrodynamic coefficients (mass, geometry, inertia) or
#: are drawn otherwise (the propeller by the speed, the rudder by its effectiveness).
VEHICLE = ("W", "B", "x_g", "y_g", "z_g", "x_b", "y_b", "z_b", "I_xx", "I_yy", "I_zz")
PROPULSION = ("X_prop", "K_prop")
RUDDER = ("Y_uudr", "N_uudr")

#: Added-mass cross terms and the added mass each is made of (Prestero's relations,
#: ``X_wq = Z_wdot``, ``X_vr = -Y_vdot``, ...; M_rp and N_pq, sums of two added masses,
#: follow the larger one), and the symmetric partners of the mass matrix: each is scaled by
#: its source's factor, so the relations hold in every member as they do in the table.
DERIVED: dict[str, str] = {
    "X_wq": "Z_wdot", "X_qq": "Z_qdot", "X_vr": "Y_vdot", "X_rr": "Y_rdot",
    "Y_wp": "Z_wdot", "Y_pq": "Z_qdot", "Z_vp": "Y_vdot", "Z_rp": "Y_rdot",
    "M_vp": "Y_rdot", "N_wp": "Z_qdot", "M_rp": "N_rdot", "N_pq": "M_qdot",
    "M_wdot": "Z_qdot", "N_vdot": "Y_rdot",
}

#: The coefficients drawn independently (every other non-vehicle entry follows one).
INDEPENDENT = tuple(k for k in PRESTERO
                    if k not in VEHICLE + PROPULSION + RUDDER and k not in DERIVED)

#: The coefficients of the sway-yaw model (surge held, no roll or pitch).
SWAY_YAW_KEYS = ("Y_vdot", "Y_rdot", "N_rdot", "Y_uv", "Y_ur", "Y_vv", "Y_rr", "N_uv",
                 "N_ur", "N_vv", "N_rr")


def draw_member(seed: int, index: int, keys: tuple[str, ...], *, current: bool = True
                ) -> dict[str, object]:
    """The factors of member ``index`` of family seed ``seed`` (module docstring)."""
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), int(index)]))
    lo, hi = RANGES["coefficient_scale"]
    scales = {k: float(rng.uniform(lo, hi)) for k in keys}
    draw: dict[str, object] = {"index": int(index), "coefficient_scales": scales}
    for name in ("rudder_scale", "actuator_tau", "speed"):
        draw[name] = float(rng.uniform(*RANGES[name]))
    speed, direction = (float(rng.uniform(*RANGES[n]))
                        for n in ("current_speed", "current_direction"))
    draw["current_speed"], draw["current_direction"] = ((speed, direction) if current
                                                        else (0.0, 0.0))
    return draw


def member_coefficients(draw: Mapping[str, object]) -> dict[str, float]:
    """Prestero's table for a member: scaled, cross terms from their sources, propulsion
    for its speed, rudder effectiveness scaled."""
    c = dict(PRESTERO)
    scales = {k: float(v) for k, v in dict(draw["coefficient_scales"]).items()}
    for k, s in scales.items():
        c[k] = PRESTERO[k] * s
    for k, src in DERIVED.items():
        if src in scales:
            c[k] = PRESTERO[k] * scales[src]
    for k in RUDDER:
        c[k] = PRESTERO[k] * float(draw["rudder_scale"])
    thrust = -c["X_uu"] * float(draw["speed"]) ** 2  # balances the surge drag at the speed
    c["K_prop"] = PRESTERO["K_prop"] * thrust / PRESTERO["X_prop"]
    c["X_prop"] = thrust
    return c


__all__ = ["DERIVED", "INDEPENDENT", "PROPULSION", "RANGES", "RUDDER", "SWAY_YAW_KEYS",
           "VEHICLE", "draw_member", "member_coefficients"]
