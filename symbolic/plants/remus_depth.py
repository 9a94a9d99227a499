"""The REMUS 100 depth channel as an order-3 strict-feedback plant, run on the 6-DOF (issue 18).

From the 6-DOF equations (:mod:`srwnn.symbolic.plants.remus6dof`, Prestero 2001) in the
vertical plane (``phi = v = p = r = 0``) at the cruise speed ``u0``:

    z' = -u0 sin(theta) + w cos(theta),   theta' = q,   [w'; q'] = M_wq^-1 [Z; M],

with M_wq the heave-pitch block of the rigid-body plus added mass matrix. The chain is
``x = [z, s, q]`` with ``s = sin(theta)`` (|theta| < 90 deg), which makes the kinematics exact
strict feedback:

    z' = -u0 s,   s' = cos(theta) q = sqrt(1 - s^2) q,   q' = f_3(s, q) + g_3 ds.

**The pitch-heave coupling, as handled:** the heave velocity w is not a state of the chain.
The model takes ``w = 0`` (its value on the straight, level trim; with pitch held near level
it stays small): ``f_3`` is the pitch row of ``M_wq^-1`` applied to Prestero's Z and M at
``w = 0`` (hydrostatics, ``M_qq q|q|``, ``(M_uq - m x_g) u0 q``, ``Z_qq``, ``(Z_uq + m) u0 q``,
the added-mass coupling ``Z_qdot``, ``M_wdot`` through the inverse), ``g_3`` the stern plane's
``Z_uuds``, ``M_uuds`` terms through the same row. What w adds (``w cos theta`` in z', the
``Z_uw``, ``M_uw``, ``Z_ww``, ``M_ww`` terms, the coupling ``m z_g w q``) and the speed change
are the chain's unknown part: a network at step 3 learns what reaches q'; ``w cos theta`` in z'
is unmatched, and the run on the 6-DOF shows what it costs.

The body that runs is the full 6-DOF REMUS (:func:`depth_body`) with the stern plane as the
input (saturated at +-15 deg) and the rudder held by an inner heading hold (a PD loop on psi,
through the rudder actuator), so depth is controlled on the coupled vehicle.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import casadi as ca
import numpy as np

from srwnn.symbolic.plants.remus6dof import (
    DepthLoop,
    forces,
    kinematics,
    mass_matrix,
    remus_6dof_plant,
)
from srwnn.symbolic.plants.remus_coefficients import remus_coefficients
from srwnn.symbolic.plants.strict_feedback import Body, StrictFeedbackPlant

#: Stern-plane limit (rad): the issue's +-15 deg.
STERN_LIMIT = math.radians(15.0)

#: Indices of u, w, q, z, theta, psi, r and the rudder actuator in the 13-state.
U_, W_, Q_, Z_, THETA_, PSI_, R_, ACT_ = 0, 2, 4, 8, 10, 11, 5, 12


def heave_pitch_inverse(c: Mapping[str, float]) -> np.ndarray:
    """``M_wq^-1``: the inverse of the (Z, M) x (w_dot, q_dot) block of the mass matrix."""
    M = mass_matrix(c)
    return np.linalg.inv(M[np.ix_([2, 4], [2, 4])])


def depth_model(c: Mapping[str, float], u0: float) -> tuple[list, list]:
    """``(f, g)`` of the chain ``[z, sin theta, q]`` at ``w = 0`` (module docstring)."""
    Mi = heave_pitch_inverse(c)
    m, W, Bu = c["m"], c["W"], c["B"]
    xg, zg, xb, zb = c["x_g"], c["z_g"], c["x_b"], c["z_b"]

    def pitch(x: ca.SX) -> ca.SX:
        s, q = x[1], x[2]
        ct = ca.sqrt(1 - s**2)
        Z = ((W - Bu) * ct + c["Z_qq"] * q * ca.fabs(q) + (c["Z_uq"] + m) * u0 * q
             + m * zg * q**2)
        Mm = (-(zg * W - zb * Bu) * s - (xg * W - xb * Bu) * ct + c["M_qq"] * q * ca.fabs(q)
              + (c["M_uq"] - m * xg) * u0 * q)
        return Mi[1, 0] * Z + Mi[1, 1] * Mm

    g3 = float(Mi[1, 0] * c["Z_uuds"] * u0**2 + Mi[1, 1] * c["M_uuds"] * u0**2)
    f = [lambda x: 0.0, lambda x: 0.0, pitch]
    g = [lambda x: -u0, lambda x: ca.sqrt(1 - x[1] ** 2), lambda x: g3]
    return f, g


def depth_body(c: Mapping[str, float] | None = None, *, psi_ref: float = 0.0,
               k_psi: float = 1.0, k_r: float = 1.0, z0: float = 0.0,
               stern_limit: float = STERN_LIMIT) -> Body:
    """The 6-DOF REMUS with the stern plane as the input and an inner heading hold.

    ``ds = sat(u, 15 deg)``; the rudder command ``sat(-k_psi (psi - psi_ref) - k_r r,
    15 deg)`` goes through the plant's first-order actuator. The start is the 6-DOF's
    straight, level trim at depth ``z0``.
    """
    c = remus_coefficients(None) if c is None else c
    base = remus_6dof_plant(depth_loop=DepthLoop(enabled=False))
    x = ca.SX.sym("x", 13)
    u, t = ca.SX.sym("u"), ca.SX.sym("t")
    nu, eta, act = x[:6], x[6:12], x[12]
    ds = ca.fmin(ca.fmax(u, -stern_limit), stern_limit)
    Minv = ca.DM(np.linalg.inv(mass_matrix(c)))
    nu_dot = ca.mtimes(Minv, forces(c, nu, eta, -act, ds))
    cmd = -k_psi * (eta[5] - psi_ref) - k_r * nu[5]
    rudder = ca.fmin(ca.fmax(cmd, -STERN_LIMIT), STERN_LIMIT)
    tau = float(base.options["actuator_tau"])
    rhs = ca.Function("rhs", [x, u, t], [ca.vertcat(nu_dot, kinematics(nu, eta),
                                                    (rudder - act) / tau)],
                      ["x", "delta", "t"], ["x_dot"])
    chain = ca.Function("chain", [x], [ca.vertcat(x[Z_], ca.sin(x[THETA_]), x[Q_])],
                        ["x"], ["chain"])
    x0 = np.array(base.x0, dtype=float)
    x0[Z_] = z0
    return Body(rhs=rhs, chain=chain, x0=tuple(x0), name="6dof (stern plane input)")


def remus_depth_plant(*, on_6dof: bool = True, z0: float = 0.0,
                      stern_limit: float = STERN_LIMIT) -> StrictFeedbackPlant:
    """The depth channel ``[z, sin theta, q]``, the stern plane as u (module docstring).

    ``on_6dof``: run the full 6-DOF body; else the chain model itself (w = 0).
    ``stern_limit``: the stern plane's saturation (rad; the issue's 15 deg).
    """
    c = remus_coefficients(None)
    base = remus_6dof_plant(depth_loop=DepthLoop(enabled=False))
    u0 = float(base.x0[U_])
    f, g = depth_model(c, u0)
    body = depth_body(c, z0=z0, stern_limit=stern_limit) if on_6dof else None
    x0 = None if on_6dof else [z0, 0.0, 0.0]
    return StrictFeedbackPlant(f, g, x0=x0, u_max=stern_limit, body=body,
                               name="remus depth" + (" on 6dof" if on_6dof else " (chain)"))


__all__ = ["STERN_LIMIT", "depth_body", "depth_model", "heave_pitch_inverse",
           "remus_depth_plant"]
