"""Prestero's (2001) REMUS 100 coefficients, one table for the sway-yaw and 6-DOF plants.

Values from T. Prestero, "Verification of a six-degree of freedom simulation model for the
REMUS autonomous underwater vehicle", MS thesis, MIT/WHOI, 2001, as transcribed in
``../shared/reference/remus-prestero-6dof.md`` (SI units, angles in rad, body axes x forward,
y starboard, z down, origin at the centre of buoyancy). The one choice: ``Y_vv = -131`` kg/m,
equal to ``Z_ww`` as a body of revolution requires (the thesis table prints -1310; pass
``coefficients={"Y_vv": -1310.0}`` for that reading). See docs/plants.md.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

#: Gravity used to turn Prestero's weight into mass (m = W / g = 30.48 kg).
GRAVITY = 9.81

#: The coefficient table; keys follow Prestero's names (``B`` is buoyancy, not the rudder gain).
PRESTERO: dict[str, float] = {
    # vehicle
    "W": 299.0, "B": 306.0,
    "x_g": 0.0, "y_g": 0.0, "z_g": 0.0196, "x_b": 0.0, "y_b": 0.0, "z_b": 0.0,
    "I_xx": 0.177, "I_yy": 3.45, "I_zz": 3.45,
    # propulsion at cruise (Prestero's fixed propeller model)
    "X_prop": 3.86, "K_prop": -0.543,
    # added mass
    "X_udot": -0.930, "Y_vdot": -35.5, "Z_wdot": -35.5, "K_pdot": -0.0704,
    "M_wdot": -1.93, "M_qdot": -4.88, "Z_qdot": -1.93, "Y_rdot": 1.93, "N_vdot": 1.93,
    "N_rdot": -4.88,
    # added-mass cross terms
    "X_wq": -35.5, "X_qq": -1.93, "X_vr": 35.5, "X_rr": -1.93, "Y_wp": 35.5, "Y_pq": 1.93,
    "Z_vp": -35.5, "Z_rp": 1.93, "M_rp": 4.86, "M_vp": -1.93, "N_wp": -1.93, "N_pq": -4.86,
    # damping, lift and fins
    "X_uu": -1.62,
    "Y_vv": -131.0, "Y_rr": 0.632, "Y_uv": -28.6, "Y_ur": 5.22, "Y_uudr": 9.64,
    "Z_ww": -131.0, "Z_qq": -0.632, "Z_uw": -28.6, "Z_uq": -5.22, "Z_uuds": -9.64,
    "K_pp": -0.130,
    "M_ww": 3.18, "M_qq": -188.0, "M_uw": 24.0, "M_uq": -2.00, "M_uuds": -6.15,
    "N_vv": -3.18, "N_rr": -94.0, "N_uv": -24.0, "N_ur": -2.00, "N_uudr": -6.15,
}


def remus_coefficients(overrides: Mapping[str, float] | None = None) -> dict[str, float]:
    """Prestero's table with ``overrides`` applied, plus the mass ``m = W / g``.

    Parameters
    ----------
    overrides : mapping, optional
        Coefficient name -> value (e.g. ``{"N_rr": 94.0}`` for a flipped damping sign in a
        test, or ``{"Y_vv": -1310.0}`` for the thesis' printed value).

    Raises
    ------
    ValueError
        For an unknown name or a non-finite value, naming it.
    """
    c = dict(PRESTERO)
    for key, val in dict(overrides or {}).items():
        if key not in PRESTERO:
            raise ValueError(f"coefficients: unknown coefficient {key!r} (known: "
                             f"{', '.join(sorted(PRESTERO))})")
        if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(val):
            raise ValueError(f"coefficients[{key!r}] must be a finite number, got {val!r}")
        c[key] = float(val)
    if c["W"] <= 0:
        raise ValueError(f"coefficients['W'] must be positive, got {c['W']!r}")
    c["m"] = c["W"] / GRAVITY
    return c
