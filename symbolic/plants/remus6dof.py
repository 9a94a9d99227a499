"""Six-degree-of-freedom REMUS 100 (Prestero 2001, ch. 4) with Fossen's (2021) kinematics.

State (13): ``x = [u, v, w, p, q, r, x_n, y_e, z_d, phi, theta, psi, delta_act]``:
velocities relative to the water ``nu_r`` (body axes, x forward, y starboard, z down, origin
at the centre of buoyancy), NED position and zyx Euler angles ``eta``, and the rudder angle
``delta_act`` in the project's convention (``dr = -delta_act``: a positive command raises the
yaw rate, :mod:`srwnn.symbolic.plants.remus_yaw`).

- Kinetics: Prestero's force and moment sums with the 6x6 rigid-body plus added mass matrix
  on the left (``../shared/reference/remus-prestero-6dof.md``), evaluated on ``nu_r``. For a
  constant, irrotational ocean current this is exact (Fossen 2021, Property 10.1:
  ``M_RB nu_dot + C_RB(nu) nu = M_RB nu_r_dot + C_RB(nu_r) nu_r``).
- Kinematics (Fossen 2021, eqs. 2.18 and 2.29): ``p_dot = R(Theta) v_r + v_c``,
  ``Theta_dot = T(Theta) omega``; the current ``v_c = V_c [cos beta_c, sin beta_c, 0]`` (NED).
- Rudder: command saturated at +-15 deg, first-order actuator (0.1 s), optionally rate
  limited (``rudder_rate``, rad/s; none by default).
- Propeller: Prestero's constant thrust ``X_prop = 3.86 N`` and torque ``K_prop = -0.543 N m``
  (cruise at ``u = sqrt(X_prop / -X_uu) = 1.544 m/s`` on a straight course).
- Stern plane: an inner depth/pitch loop ``ds = sat(k_theta (theta - theta_d) + k_q q)``,
  ``theta_d = sat(k_z (z - z_ref))`` (:class:`DepthLoop`), so the vehicle holds its depth and
  stays nearly level.

Everything is pure SX with ``fmin``/``fmax`` saturations, so the plant exports to C.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.remus_coefficients import remus_coefficients
from srwnn.symbolic.plants.sway_yaw import U0, compass_heading, yaw_nominal
from srwnn.symbolic.validate import require_positive

#: Names of the 13 state entries.
STATE_NAMES = ("u", "v", "w", "p", "q", "r", "x_n", "y_e", "z_d", "phi", "theta", "psi",
               "delta_act")

#: Index of the yaw rate ``r`` and the heading ``psi`` in the state.
R_INDEX, PSI_INDEX = 5, 11

#: Rudder limit (rad) and actuator time constant (s): the issue's 15 deg and Fossen's 0.1 s.
RUDDER_LIMIT = math.radians(15.0)
ACTUATOR_TAU = 0.1


@dataclass(frozen=True)
class DepthLoop:
    """The stern-plane loop inside the plant: a pitch loop under a depth loop.

    ``theta_d = sat(k_z (z - z_ref), theta_max)``; ``ds = sat(k_theta (theta - theta_d)
    + k_q q, ds_max)``. Positive ``ds`` pitches the nose down (``M_uuds < 0``), so a nose-up
    error or a pitch-up rate asks for positive ``ds``; too deep (``z > z_ref``) asks for a
    nose-up ``theta_d``. Gains: every longitudinal mode at the trim damped with ratio
    >= 0.7 (docs/plants.md). ``ds_max`` is 25 deg (public REMUS models use 15-30 deg fins): at
    15 deg the loop saturates in hard turns, where the slightly buoyant vehicle slows, and it
    sinks (docs/plants.md). ``enabled=False`` holds ``ds = 0``.
    """

    k_theta: float = 2.0
    k_q: float = 3.0
    k_z: float = 0.2
    theta_max: float = math.radians(20.0)
    ds_max: float = math.radians(25.0)
    z_ref: float = 0.0
    enabled: bool = True

    def __post_init__(self) -> None:
        for name in ("k_theta", "k_q", "k_z", "theta_max", "ds_max", "z_ref"):
            val = getattr(self, name)
            if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(
                    val):
                raise ValueError(f"depth_loop.{name} must be a finite number, got {val!r}")
        for name in ("theta_max", "ds_max"):
            require_positive(f"depth_loop.{name}", getattr(self, name))

    def stern_plane(self, z: ca.SX, theta: ca.SX, q: ca.SX) -> ca.SX:
        """The stern-plane angle ``ds`` (rad)."""
        if not self.enabled:
            return ca.SX(0)
        theta_d = _sat(self.k_z * (z - self.z_ref), self.theta_max)
        return _sat(self.k_theta * (theta - theta_d) + self.k_q * q, self.ds_max)


def _sat(value: ca.SX, limit: float) -> ca.SX:
    return ca.fmin(ca.fmax(value, -limit), limit)


def mass_matrix(c: Mapping[str, float]) -> np.ndarray:
    """Prestero's 6x6 rigid-body plus added mass matrix (rows X..N, columns u_dot..r_dot)."""
    m, xg, yg, zg = c["m"], c["x_g"], c["y_g"], c["z_g"]
    return np.array([
        [m - c["X_udot"], 0, 0, 0, m * zg, -m * yg],
        [0, m - c["Y_vdot"], 0, -m * zg, 0, m * xg - c["Y_rdot"]],
        [0, 0, m - c["Z_wdot"], m * yg, -m * xg - c["Z_qdot"], 0],
        [0, -m * zg, m * yg, c["I_xx"] - c["K_pdot"], 0, 0],
        [m * zg, 0, -m * xg - c["M_wdot"], 0, c["I_yy"] - c["M_qdot"], 0],
        [-m * yg, m * xg - c["N_vdot"], 0, 0, 0, c["I_zz"] - c["N_rdot"]],
    ], dtype=float)


def forces(c: Mapping[str, float], nu: ca.SX, eta: ca.SX, dr: object, ds: object,
           thrust: bool = True) -> ca.SX:
    """Prestero's ``[X, Y, Z, K, M, N]`` at relative velocity ``nu`` and attitude ``eta``."""
    u, v, w, p, q, r = (nu[i] for i in range(6))
    phi, theta = eta[3], eta[4]
    m, W, Bu = c["m"], c["W"], c["B"]
    xg, yg, zg, xb, yb, zb = (c[k] for k in ("x_g", "y_g", "z_g", "x_b", "y_b", "z_b"))
    st, ct, sp, cp = ca.sin(theta), ca.cos(theta), ca.sin(phi), ca.cos(phi)
    Ixx, Iyy, Izz = c["I_xx"], c["I_yy"], c["I_zz"]
    uu = u * u
    X = (-(W - Bu) * st + c["X_uu"] * u * ca.fabs(u) + (c["X_wq"] - m) * w * q
         + (c["X_qq"] + m * xg) * q**2 + (c["X_vr"] + m) * v * r + (c["X_rr"] + m * xg) * r**2
         - m * yg * p * q - m * zg * p * r + (c["X_prop"] if thrust else 0.0))
    Y = ((W - Bu) * ct * sp + c["Y_vv"] * v * ca.fabs(v) + c["Y_rr"] * r * ca.fabs(r)
         + c["Y_uv"] * u * v + (c["Y_wp"] + m) * w * p + (c["Y_ur"] - m) * u * r
         - m * zg * q * r + (c["Y_pq"] - m * xg) * p * q + c["Y_uudr"] * uu * dr)
    Z = ((W - Bu) * ct * cp + c["Z_ww"] * w * ca.fabs(w) + c["Z_qq"] * q * ca.fabs(q)
         + c["Z_uw"] * u * w + (c["Z_uq"] + m) * u * q + (c["Z_vp"] - m) * v * p
         + m * zg * (p**2 + q**2) + (c["Z_rp"] - m * xg) * r * p + c["Z_uuds"] * uu * ds)
    K = (-(yg * W - yb * Bu) * ct * cp - (zg * W - zb * Bu) * ct * sp
         + c["K_pp"] * p * ca.fabs(p) - (Izz - Iyy) * q * r - m * zg * w * p + m * zg * u * r
         + (c["K_prop"] if thrust else 0.0))
    M = (-(zg * W - zb * Bu) * st - (xg * W - xb * Bu) * ct * cp + c["M_ww"] * w * ca.fabs(w)
         + c["M_qq"] * q * ca.fabs(q) + (c["M_rp"] - (Ixx - Izz)) * r * p + m * zg * v * r
         - m * zg * w * q + (c["M_uq"] - m * xg) * u * q + c["M_uw"] * u * w
         + (c["M_vp"] + m * xg) * v * p + c["M_uuds"] * uu * ds)
    N = (-(xg * W - xb * Bu) * ct * sp - (yg * W - yb * Bu) * st + c["N_vv"] * v * ca.fabs(v)
         + c["N_rr"] * r * ca.fabs(r) + c["N_uv"] * u * v + (c["N_pq"] - (Iyy - Ixx)) * p * q
         + (c["N_wp"] - m * xg) * w * p + (c["N_ur"] + m * xg) * u * r
         + c["N_uudr"] * uu * dr)
    return ca.vertcat(X, Y, Z, K, M, N)


def rotation(phi: ca.SX, theta: ca.SX, psi: ca.SX) -> ca.SX:
    """Body-to-NED rotation ``R = R_z(psi) R_y(theta) R_x(phi)`` (Fossen 2021, eq. 2.18)."""
    cf, sf, ct, st, cs, ss = (ca.cos(phi), ca.sin(phi), ca.cos(theta), ca.sin(theta),
                              ca.cos(psi), ca.sin(psi))
    return ca.vertcat(
        ca.horzcat(cs * ct, -ss * cf + cs * st * sf, ss * sf + cs * cf * st),
        ca.horzcat(ss * ct, cs * cf + sf * st * ss, -cs * sf + st * ss * cf),
        ca.horzcat(-st, ct * sf, ct * cf),
    )


def euler_rates(phi: ca.SX, theta: ca.SX, omega: ca.SX) -> ca.SX:
    """``Theta_dot = T(Theta) omega`` for zyx Euler angles (Fossen 2021, eq. 2.29)."""
    sf, cf, ct, tt = ca.sin(phi), ca.cos(phi), ca.cos(theta), ca.tan(theta)
    p, q, r = omega[0], omega[1], omega[2]
    return ca.vertcat(p + (sf * q + cf * r) * tt, cf * q - sf * r, (sf * q + cf * r) / ct)


def kinematics(nu: ca.SX, eta: ca.SX, current_ned: tuple[object, object] = (0.0, 0.0)
               ) -> ca.SX:
    """``eta_dot`` from the relative velocity and a constant NED current ``(v_N, v_E)``."""
    R = rotation(eta[3], eta[4], eta[5])
    pos = ca.mtimes(R, nu[:3]) + ca.vertcat(current_ned[0], current_ned[1], 0.0)
    return ca.vertcat(pos, euler_rates(eta[3], eta[4], nu[3:]))


def actuator_rate(command: ca.SX, angle: ca.SX, rudder_limit: float, tau: object,
                  rudder_rate: object = math.inf) -> ca.SX:
    """The rudder's rate: first order towards the clipped command, optionally rate limited."""
    rate = (_sat(command, rudder_limit) - angle) / tau
    if isinstance(rudder_rate, (int, float)) and rudder_rate == math.inf:
        return rate
    return _sat(rate, rudder_rate)


def six_dof_rate(c: Mapping[str, object], Minv: ca.SX, x: ca.SX, delta: ca.SX, *,
                 current_ned: tuple[object, object], loop: DepthLoop, rudder_limit: float,
                 tau: object, rudder_rate: object = math.inf) -> ca.SX:
    """``x_dot`` of the 13-state model (module docstring) with coefficients ``c`` and the
    inverse mass matrix ``Minv``; both may hold CasADi symbols (a plant family's draws)."""
    nu, eta, act = x[:6], x[6:12], x[12]
    ds = loop.stern_plane(eta[2], eta[4], nu[4])
    nu_dot = ca.mtimes(Minv, forces(c, nu, eta, -act, ds))  # dr = -delta_act
    act_dot = actuator_rate(delta, act, rudder_limit, tau, rudder_rate)
    return ca.vertcat(nu_dot, kinematics(nu, eta, current_ned), act_dot)


def potential_energy(c: Mapping[str, float], eta: ca.SX) -> ca.SX:
    """Hydrostatic potential ``-W z_G + B z_B`` (NED z down) of weight and buoyancy."""
    R = rotation(eta[3], eta[4], eta[5])
    zG = eta[2] + ca.dot(R[2, :].T, ca.DM([c["x_g"], c["y_g"], c["z_g"]]))
    zB = eta[2] + ca.dot(R[2, :].T, ca.DM([c["x_b"], c["y_b"], c["z_b"]]))
    return -c["W"] * zG + c["B"] * zB


def _current_ned(current: object) -> tuple[float, float]:
    """``(speed, direction)`` -> NED components; direction is where the water flows to."""
    if current is None:
        return (0.0, 0.0)
    try:
        speed, direction = (float(v) for v in current)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ValueError(f"current must be (speed m/s, direction rad) or None, got "
                         f"{current!r}") from None
    if not (math.isfinite(speed) and math.isfinite(direction)) or speed < 0:
        raise ValueError(f"current must be a finite speed >= 0 and direction, got {current!r}")
    return (speed * math.cos(direction), speed * math.sin(direction))


def trim_speed(c: Mapping[str, float]) -> float:
    """Straight-course thrust/drag balance ``sqrt(X_prop / -X_uu)`` (m/s)."""
    return math.sqrt(c["X_prop"] / -c["X_uu"])


def straight_trim(rhs: ca.Function, u_guess: float) -> tuple[np.ndarray, float]:
    """The straight, level course of the 13-state ``rhs``: ``r = 0``, steady, depth held.

    Newton on the unknowns ``u, v, w, p, q, z, phi, theta`` and the rudder ``delta`` (held by
    the actuator) with the six accelerations, ``z_dot``, ``phi_dot`` and ``theta_dot`` zero
    (``psi_dot = 0`` follows from ``q = r = 0``). The course is an unstable equilibrium in yaw
    (the sway-yaw mode), which the heading controller holds.

    Returns
    -------
    x : numpy.ndarray
        The 13-state at ``x_n = y_e = psi = 0``.
    residual : float
        Largest residual (``inf`` if Newton failed).
    """
    y = ca.SX.sym("y", 9)
    x = ca.vertcat(y[0:5], 0, 0, 0, y[5], y[6], y[7], 0, y[8])
    xdot = rhs(x, y[8], 0.0)
    g = ca.Function("trim_residual", [y], [ca.vertcat(xdot[0:6], xdot[8], xdot[9], xdot[10])])
    fx = ca.Function("trim_state", [y], [x])
    try:
        sol = ca.rootfinder("trim", "newton", g, {"abstol": 1e-12, "error_on_fail": True})(
            np.r_[u_guess, np.zeros(8)])
    except RuntimeError:
        return np.r_[u_guess, np.zeros(12)], math.inf
    residual = float(np.max(np.abs(np.asarray(g(sol)))))
    return np.asarray(fx(sol), dtype=float).reshape(-1), residual


def remus_6dof_plant(current: tuple[float, float] | None = None,
                     coefficients: Mapping[str, float] | None = None, *,
                     depth_loop: DepthLoop | None = None, rudder_limit: float = RUDDER_LIMIT,
                     actuator_tau: float = ACTUATOR_TAU, nominal: str = "linear",
                     compass: bool = False, rudder_rate: float = math.inf) -> PlantModel:
    """The 6-DOF REMUS 100 as a :class:`PlantModel` (module docstring for the model).

    Parameters
    ----------
    current : (float, float), optional
        Constant ocean current: speed (m/s) and the direction it flows towards (rad, from
        north, clockwise); ``None`` for still water.
    coefficients : mapping, optional
        Overrides of Prestero's table (a flipped sign for a test, ``X_prop`` for another
        speed).
    depth_loop : DepthLoop, optional
        The stern-plane loop (defaults of :class:`DepthLoop`).
    rudder_limit, actuator_tau : float
        Rudder saturation (rad) and actuator time constant (s).
    nominal : {"linear", "zero"}
        What the controller is told: the yaw-only linear model at cruise speed
        (:func:`srwnn.symbolic.plants.sway_yaw.yaw_nominal`), or only the rudder gain.
    compass : bool
        Measure the heading wrapped to (-pi, pi] (:func:`srwnn.symbolic.plants.sway_yaw.
        compass_heading`); the continuous heading by default.
    rudder_rate : float
        Rate limit of the rudder actuator, rad/s (``inf``: none, the default).

    Returns
    -------
    PlantModel
        ``heading = [psi, r]`` (``heading_index = (11, 5)``), yaw disturbance on ``r_dot``,
        wrapped heading errors; ``x0``: the straight, level trim (:func:`straight_trim`).
    """
    key = None if coefficients is None else tuple(sorted(dict(coefficients).items()))
    if depth_loop is not None and not isinstance(depth_loop, DepthLoop):
        raise ValueError(f"depth_loop must be a DepthLoop or None, got {depth_loop!r}")
    rate = rudder_rate if rudder_rate == math.inf else require_positive("rudder_rate",
                                                                        rudder_rate)
    return _plant(_current_ned(current), key, depth_loop or DepthLoop(),
                  require_positive("rudder_limit", rudder_limit),
                  require_positive("actuator_tau", actuator_tau), nominal, bool(compass),
                  rate)


@functools.cache
def _plant(current_ned: tuple[float, float], key: tuple | None, loop: DepthLoop,
           rudder_limit: float, tau: float, nominal: str, compass: bool,
           rudder_rate: float = math.inf) -> PlantModel:
    c = remus_coefficients(dict(key) if key else None)
    Minv = ca.DM(np.linalg.inv(mass_matrix(c)))  # constant: inverted once, numerically
    x = ca.SX.sym("x", 13)
    delta = ca.SX.sym("delta")
    t = ca.SX.sym("t")
    rhs = ca.Function("rhs", [x, delta, t],
                      [six_dof_rate(c, Minv, x, delta, current_ned=current_ned, loop=loop,
                                    rudder_limit=rudder_limit, tau=tau,
                                    rudder_rate=rudder_rate)],
                      ["x", "delta", "t"], ["x_dot"])
    heading = compass_heading(x, PSI_INDEX, R_INDEX, compass)
    F, B = yaw_nominal(c, U0, nominal)
    u_guess = trim_speed(c) if c["X_prop"] > 0 else U0
    x0, residual = straight_trim(rhs, u_guess)
    if not (residual < 1e-8 and abs(x0[9]) < 1.0 and abs(x0[10]) < 1.0):
        x0 = np.r_[u_guess, np.zeros(12)]  # no sensible trim (a test's flipped plant): level
        x0[8] = loop.z_ref
    g = np.zeros(13)
    g[R_INDEX] = 1.0
    label = "6dof" if current_ned == (0.0, 0.0) else (
        f"6dof (current {math.hypot(*current_ned):g} m/s)")
    options = {"current_ned": list(current_ned), "rudder_limit": rudder_limit,
               "actuator_tau": tau, "nominal": nominal, "compass": compass,
               "coefficients": dict(key) if key else None, "depth_loop": repr(loop)}
    if rudder_rate != math.inf:  # stated only when set: the default plant keeps its options
        options["rudder_rate"] = rudder_rate
    return PlantModel(rhs=rhs, heading=heading, nominal_F=F, nominal_B=B, x0=tuple(x0),
                      name=label, disturbance_input=tuple(g),
                      heading_index=(PSI_INDEX, R_INDEX), wrap_heading=True, kind="remus-6dof",
                      options=options, state_names=STATE_NAMES)


@functools.cache
def unforced_6dof(key: tuple | None = None) -> tuple[ca.Function, ca.Function]:
    """The unforced 6-DOF model and its energy, for the energy check.

    No thrust or propeller torque, no current, rudder and stern plane at zero.

    Returns
    -------
    rhs : casadi.Function
        ``[nu, eta] (12) -> [nu_dot, eta_dot]``.
    energy : casadi.Function
        ``[nu, eta] -> 1/2 nu^T M nu + U(eta)`` (kinetic of rigid-body plus added mass, and
        the hydrostatic potential, which only exchanges energy with it).
    """
    c = remus_coefficients(dict(key) if key else None)
    M = mass_matrix(c)
    s = ca.SX.sym("s", 12)
    nu, eta = s[:6], s[6:]
    nu_dot = ca.mtimes(ca.DM(np.linalg.inv(M)), forces(c, nu, eta, 0.0, 0.0, thrust=False))
    rhs = ca.Function("rhs", [s], [ca.vertcat(nu_dot, kinematics(nu, eta))])
    kinetic = 0.5 * ca.dot(nu, ca.mtimes(ca.DM(M), nu))
    energy = ca.Function("energy", [s], [kinetic + potential_energy(c, eta)])
    return rhs, energy
