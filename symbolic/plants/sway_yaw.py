"""The coupled sway-yaw manoeuvring model of REMUS 100 (Prestero 2001), state ``[v, r, psi]``.

Surge is held at ``u0`` and ``w = p = q = 0`` (``../shared/reference/remus-prestero.md``):

    (m - Y_vdot) v_dot + (m x_g - Y_rdot) r_dot
        = Y_uv u v + (Y_ur - m) u r + Y_vv v|v| + Y_rr r|r| + Y_uudr u^2 dr
    (m x_g - N_vdot) v_dot + (I_zz - N_rdot) r_dot
        = N_uv u v + N_ur u r + N_vv v|v| + N_rr r|r| + N_uudr u^2 dr
    psi_dot = r

The rudder command is ``delta = -dr`` (a positive command raises the yaw rate, as in
:mod:`srwnn.symbolic.plants.remus_yaw`). The controller is told the yaw-only linear model (sway
neglected, eq. 3 without ``r|r|``): ``F_bar = N_ur u0 r / (I_zz - N_rdot)``,
``B_bar = -N_uudr u0^2 / (I_zz - N_rdot)``; sway coupling, cross-flow drag and the open-loop
instability are the uncertainty Omega the network must observe.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping

import casadi as ca
import numpy as np

from srwnn.symbolic.plants.model import N_HEADING, PlantModel
from srwnn.symbolic.plants.remus_coefficients import remus_coefficients
from srwnn.symbolic.validate import require_positive

#: REMUS 100 cruise speed, m/s.
U0 = 1.54

#: What the controller may be told: the yaw-only linear model, or only the rudder gain.
SWAY_YAW_NOMINALS = ("linear", "zero")


def sway_yaw_mass(c: Mapping[str, float]) -> np.ndarray:
    """The 2x2 rigid-body plus added mass matrix of ``[v_dot, r_dot]``."""
    m = c["m"]
    return np.array([[m - c["Y_vdot"], m * c["x_g"] - c["Y_rdot"]],
                     [m * c["x_g"] - c["N_vdot"], c["I_zz"] - c["N_rdot"]]])


def sway_yaw_forces(c: Mapping[str, float], u: object, v: object, r: object,
                    dr: object) -> tuple[object, object]:
    """Sway force Y and yaw moment N (right-hand sides above) at surge ``u``."""
    m = c["m"]
    Y = (c["Y_uv"] * u * v + (c["Y_ur"] - m) * u * r + c["Y_vv"] * v * ca.fabs(v)
         + c["Y_rr"] * r * ca.fabs(r) + c["Y_uudr"] * u**2 * dr)
    N = (c["N_uv"] * u * v + (c["N_ur"] + m * c["x_g"]) * u * r + c["N_vv"] * v * ca.fabs(v)
         + c["N_rr"] * r * ca.fabs(r) + c["N_uudr"] * u**2 * dr)
    return Y, N


def yaw_nominal(c: Mapping[str, float], u0: float, nominal: str = "linear"
                ) -> tuple[ca.Function, ca.Function]:
    """``nominal_F``, ``nominal_B`` ``[psi, r] -> scalar``: the yaw-only model at ``u0``.

    ``"linear"``: ``F_bar = N_ur u0 r / (I_zz - N_rdot)``; ``"zero"``: ``F_bar = 0``. Both
    use ``B_bar = -N_uudr u0^2 / (I_zz - N_rdot)`` (minus: ``delta = -dr``).
    """
    if nominal not in SWAY_YAW_NOMINALS:
        raise ValueError(f"nominal must be one of {SWAY_YAW_NOMINALS}, got {nominal!r}")
    inertia = c["I_zz"] - c["N_rdot"]
    y = ca.SX.sym("y", N_HEADING)
    f_lin = c["N_ur"] * u0 / inertia if nominal == "linear" else 0.0
    F = ca.Function("nominal_F", [y], [f_lin * y[1]], ["heading"], ["F_bar"])
    B = ca.Function("nominal_B", [y], [ca.SX(-c["N_uudr"] * u0**2 / inertia)], ["heading"],
                    ["B_bar"])
    return F, B


def _key(coefficients: Mapping[str, float] | None) -> tuple | None:
    return None if coefficients is None else tuple(sorted(dict(coefficients).items()))


def compass_heading(x: ca.SX, psi_index: int, r_index: int, compass: bool) -> ca.Function:
    """``x -> [psi, r]``: the state's continuous heading, or a compass's (-pi, pi] reading."""
    psi = x[psi_index]
    if compass:
        psi = ca.atan2(ca.sin(psi), ca.cos(psi))
    return ca.Function("heading", [x], [ca.vertcat(psi, x[r_index])], ["x"], ["heading"])


def sway_yaw_plant(u0: float = U0, coefficients: Mapping[str, float] | None = None,
                   nominal: str = "linear", compass: bool = False) -> PlantModel:
    """REMUS 100's coupled sway-yaw model as a :class:`PlantModel` (state ``[v, r, psi]``).

    Parameters
    ----------
    u0 : float
        Surge speed held, m/s (cruise 1.54).
    coefficients : mapping, optional
        Overrides of Prestero's table (:func:`remus_coefficients`), e.g. a flipped sign.
    nominal : {"linear", "zero"}
        What the controller is told (:func:`yaw_nominal`).
    compass : bool
        Measure the heading as a compass does, wrapped to (-pi, pi] (it jumps at +-pi);
        by default the continuous heading of the state (the network and the bounding
        regressor then see an unbounded heading in a turning circle).

    Returns
    -------
    PlantModel
        ``heading = [psi, r]``, ``heading_index = (2, 1)``, the yaw disturbance on
        ``r_dot``, heading errors wrapped; ``x0 = 0`` (a scenario writes psi0, r0).
    """
    return _sway_yaw_plant(require_positive("u0", u0), _key(coefficients), nominal,
                           bool(compass))


@functools.cache
def _sway_yaw_plant(u0: float, key: tuple | None, nominal: str, compass: bool) -> PlantModel:
    c = remus_coefficients(dict(key) if key else None)
    Minv = np.linalg.inv(sway_yaw_mass(c))  # constant: inverted once, numerically
    x = ca.SX.sym("x", 3)
    delta = ca.SX.sym("delta")
    t = ca.SX.sym("t")
    v, r = x[0], x[1]
    Y, N = sway_yaw_forces(c, u0, v, r, -delta)  # dr = -delta
    acc = ca.mtimes(ca.DM(Minv), ca.vertcat(Y, N))
    rhs = ca.Function("rhs", [x, delta, t], [ca.vertcat(acc, r)], ["x", "delta", "t"],
                      ["x_dot"])
    heading = compass_heading(x, 2, 1, compass)
    F, B = yaw_nominal(c, u0, nominal)
    return PlantModel(rhs=rhs, heading=heading, nominal_F=F, nominal_B=B, x0=(0.0, 0.0, 0.0),
                      name=f"sway-yaw (u0 = {u0:g} m/s)", disturbance_input=(0.0, 1.0, 0.0),
                      heading_index=(2, 1), wrap_heading=True, kind="sway-yaw",
                      options={"u0": u0, "nominal": nominal, "compass": compass,
                               "coefficients": dict(key) if key else None},
                      state_names=("v", "r", "psi"))


def linearisation(plant: PlantModel, x: object = (0.0, 0.0, 0.0), delta: float = 0.0
                  ) -> tuple[np.ndarray, np.ndarray]:
    """``A = d x_dot / d x`` and ``B = d x_dot / d delta`` at ``(x, delta)``, by CasADi AD."""
    xs = ca.SX.sym("x", plant.n_states)
    ds = ca.SX.sym("delta")
    f = plant.rhs(xs, ds, 0.0)
    jac = ca.Function("linearisation", [xs, ds], [ca.jacobian(f, xs), ca.jacobian(f, ds)])
    A, B = jac(np.asarray(x, dtype=float), float(delta))
    return np.asarray(A), np.asarray(B).reshape(-1)


@functools.cache
def horizontal_unforced(coefficients_key: tuple | None = None
                        ) -> tuple[ca.Function, ca.Function]:
    """The unforced surge-sway-yaw model (thrust off, rudder zero) and its kinetic energy.

    With surge held at ``u0`` the sway-yaw model is forced (the held speed feeds the Munk
    moment; that is its open-loop instability), so the energy check frees surge with
    Prestero's X equation (``(m - X_udot) u_dot = X_uu u|u| + (X_vr + m) v r
    + (X_rr + m x_g) r^2``).

    Returns
    -------
    rhs : casadi.Function
        ``[u, v, r] -> [u_dot, v_dot, r_dot]``.
    energy : casadi.Function
        ``[u, v, r] -> 1/2 nu^T M nu`` (rigid-body plus added mass).
    """
    c = remus_coefficients(dict(coefficients_key) if coefficients_key else None)
    m = c["m"]
    M = np.zeros((3, 3))
    M[0, 0] = m - c["X_udot"]
    M[1:, 1:] = sway_yaw_mass(c)
    nu = ca.SX.sym("nu", 3)
    u, v, r = nu[0], nu[1], nu[2]
    X = c["X_uu"] * u * ca.fabs(u) + (c["X_vr"] + m) * v * r + (c["X_rr"] + m * c["x_g"]) * r**2
    Y, N = sway_yaw_forces(c, u, v, r, 0.0)
    rhs = ca.Function("rhs", [nu], [ca.mtimes(ca.DM(np.linalg.inv(M)), ca.vertcat(X, Y, N))])
    energy = ca.Function("energy", [nu], [0.5 * ca.dot(nu, ca.mtimes(ca.DM(M), nu))])
    return rhs, energy
