"""Checks of the plant library against physics and against Prestero's published figures.

- :func:`energy_check`: the unforced model (no thrust, no current, fins at zero) must not gain
  energy. The rate ``dE/dt = grad E . x_dot`` is derived by CasADi AD and sampled over a box of
  forward-moving states (``u >= 0``: Prestero's lift coefficients describe forward motion).
  ``E`` is the kinetic energy of the rigid-body plus added mass matrix (plus the hydrostatic
  potential on the 6-DOF, which only exchanges energy with it).
- :func:`srwnn.verification.plants.certificate.certify_dissipation`: the same claim proved
  for every forward state at every speed, in interval arithmetic (``plant_report`` runs both).
- :func:`eigenvalue_check`: the sway-yaw linearisation at cruise (CasADi Jacobian) against
  ``../shared/reference/remus-prestero.md`` (eigenvalues -2.334 and +1.022 1/s).
- :func:`zigzag_test`: the rudder-switching zigzag's overshoots (reported; no reference).
- :func:`steady_turn` and :func:`trim`: the steady turning rate for a rudder angle and the
  straight-course trim speed, reported beside Prestero's figures where the reference has them.

Each check returns a result with ``passed`` and ``to_dict()``; tests make each fail on a
plant with a flipped damping sign.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.plants.library import get_plant
from srwnn.symbolic.plants.remus6dof import (
    R_INDEX,
    remus_6dof_plant,
    straight_trim,
    trim_speed,
    unforced_6dof,
)
from srwnn.symbolic.plants.remus_coefficients import remus_coefficients
from srwnn.symbolic.plants.sway_yaw import (
    U0,
    horizontal_unforced,
    linearisation,
    sway_yaw_forces,
    sway_yaw_plant,
)

#: The reference file's sway-yaw linearisation at u0 = 1.54 (input dr; ours is delta = -dr).
REFERENCE_A = np.array([[-0.8028, -0.6045], [-4.6230, -0.5098]])
REFERENCE_B_DR = np.array([0.2973, -1.6821])
REFERENCE_EIGENVALUES = (-2.334, 1.022)

#: The reference's zero-rudder steady turn of the sway-yaw model, deg/s, by Y_vv reading.
REFERENCE_ZERO_RUDDER_TURN = {-131.0: 12.4, -1310.0: 6.7}

#: Prestero's nominal speed and the thrust/drag balance the reference prints, m/s.
REFERENCE_U0 = 1.54
REFERENCE_TRIM_SPEED = 1.544

#: Half-widths of the energy-check box (u runs over [0, 2.5] m/s).
ENERGY_BOX_6DOF = {"u": (0.0, 2.5), "v": 1.0, "w": 1.0, "p": 2.0, "q": 1.0, "r": 1.0,
                   "x_n": 10.0, "y_e": 10.0, "z_d": 10.0, "phi": 1.0, "theta": 1.0,
                   "psi": math.pi}
ENERGY_BOX_HORIZONTAL = {"u": (0.0, 2.5), "v": 1.0, "r": 1.0}

#: Largest energy rate (W) counted as zero: round-off of the conservative terms.
ENERGY_TOL = 1e-9

PLANTS_CHECKED = ("sway-yaw", "6dof")


def _key(coefficients: Mapping[str, float] | None) -> tuple | None:
    return None if not coefficients else tuple(sorted(dict(coefficients).items()))


def _check_plant(name: str) -> str:
    if name not in PLANTS_CHECKED:
        raise ValueError(f"plant must be one of {PLANTS_CHECKED}, got {name!r}")
    return name


@dataclass(frozen=True)
class EnergyCheck:
    """Largest sampled energy rate of the unforced model (``passed``: ``<= tol``)."""

    plant: str
    n_samples: int
    max_rate: float
    worst_state: tuple[float, ...]
    tol: float
    passed: bool

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def _box(box: Mapping[str, object]) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = [], []
    for val in box.values():
        a, b = val if isinstance(val, tuple) else (-val, val)
        lo.append(a)
        hi.append(b)
    return np.array(lo, dtype=float), np.array(hi, dtype=float)


def energy_rate_function(plant: str = "6dof",
                         coefficients: Mapping[str, float] | None = None) -> ca.Function:
    """``s -> dE/dt`` of the unforced model, by AD (``s`` the 12- or 3-state)."""
    _check_plant(plant)
    rhs, energy = (unforced_6dof(_key(coefficients)) if plant == "6dof"
                   else horizontal_unforced(_key(coefficients)))
    s = ca.SX.sym("s", rhs.numel_in(0))
    rate = ca.dot(ca.gradient(energy(s), s), rhs(s))
    return ca.Function("energy_rate", [s], [rate])


def energy_check(plant: str = "6dof", coefficients: Mapping[str, float] | None = None, *,
                 n_samples: int = 20000, seed: int = 0, tol: float = ENERGY_TOL
                 ) -> EnergyCheck:
    """Sample ``dE/dt`` of the unforced plant over its box; it must be ``<= tol`` everywhere.

    The sway-yaw plant holds surge at ``u0``, and the held speed is a power source (it feeds
    the Munk moment: that is why the plant is open-loop unstable), so its check frees surge
    with Prestero's X equation (:func:`srwnn.symbolic.plants.sway_yaw.horizontal_unforced`). The
    samples include the corners of the box's velocity part, each velocity alone and the
    origin. A sampled check, not a proof: the cubic drag terms dominate at large speeds, so
    a flipped pure-damping coefficient shows, while a flipped lift coupling may hide behind
    the surge drag (the eigenvalue check catches those on the sway-yaw model).
    """
    f = energy_rate_function(plant, coefficients)
    lo, hi = _box(ENERGY_BOX_6DOF if plant == "6dof" else ENERGY_BOX_HORIZONTAL)
    rng = np.random.default_rng(seed)
    S = lo[:, None] + (hi - lo)[:, None] * rng.random((lo.size, int(n_samples)))
    # the corners of the velocity box (where the cubic drag terms are largest), each velocity
    # alone at its bounds (where one flipped drag term shows), and the origin
    n_vel = 6 if plant == "6dof" else 3
    corners = np.array(np.meshgrid(*[(lo[i], hi[i]) for i in range(n_vel)])).reshape(n_vel, -1)
    axes = np.hstack([np.diag(np.where(np.arange(n_vel) == i, b, 0.0))[:, [i]]
                      for i in range(n_vel) for b in (lo[i], hi[i], hi[i] / 4) if b != 0])
    extra = np.zeros((lo.size, corners.shape[1] + axes.shape[1] + 1))
    extra[:n_vel, 1:] = np.hstack([corners, axes])
    S = np.hstack([S, extra])
    rates = np.asarray(f.map(S.shape[1])(S)).reshape(-1)
    j = int(np.argmax(rates))
    return EnergyCheck(plant=plant, n_samples=S.shape[1], max_rate=float(rates[j]),
                       worst_state=tuple(float(v) for v in S[:, j]), tol=tol,
                       passed=bool(rates[j] <= tol))


@dataclass(frozen=True)
class EigenvalueCheck:
    """The sway-yaw linearisation at ``u0`` against the reference file."""

    u0: float
    A: tuple[tuple[float, ...], ...]
    B_dr: tuple[float, ...]
    eigenvalues: tuple[float, ...]
    reference_eigenvalues: tuple[float, ...]
    max_eigenvalue_error: float
    max_matrix_error: float
    unstable: bool
    passed: bool

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def eigenvalue_check(u0: float = U0, coefficients: Mapping[str, float] | None = None, *,
                     tol: float = 5e-4) -> EigenvalueCheck:
    """Linearise the sway-yaw plant at rest in yaw (``v = r = 0``, ``delta = 0``) by AD.

    Passes when the (v, r) block's eigenvalues and the A, B entries match the reference's
    printed figures to their last digit (``tol`` for the 3-decimal eigenvalues, ``tol / 10``
    for the 4-decimal matrices), and one eigenvalue is positive.
    """
    A, B = linearisation(sway_yaw_plant(u0, coefficients))
    Avr = A[:2, :2]
    ev = tuple(sorted(float(v) for v in np.real(np.linalg.eigvals(Avr))))
    ev_err = max(abs(a - b) for a, b in zip(ev, sorted(REFERENCE_EIGENVALUES), strict=True))
    B_dr = -B[:2]  # delta = -dr
    mat_err = float(max(np.max(np.abs(Avr - REFERENCE_A)), np.max(np.abs(B_dr - REFERENCE_B_DR))))
    unstable = max(ev) > 0
    return EigenvalueCheck(
        u0=float(u0), A=tuple(tuple(float(v) for v in row) for row in Avr),
        B_dr=tuple(float(v) for v in B_dr), eigenvalues=ev,
        reference_eigenvalues=tuple(sorted(REFERENCE_EIGENVALUES)),
        max_eigenvalue_error=float(ev_err), max_matrix_error=mat_err, unstable=unstable,
        passed=bool(ev_err <= tol and mat_err <= tol / 10 * 1.0001 and unstable))


@dataclass(frozen=True)
class SteadyTurn:
    """A steady turn: yaw rate (deg/s), speed through the water and turning diameter."""

    plant: str
    rudder_deg: float
    r_deg_s: float
    speed: float
    diameter_m: float
    reference_r_deg_s: float | None

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def _sway_yaw_turn(rudder: float, u0: float, c: Mapping[str, float]) -> tuple[float, float]:
    """Solve ``Y = N = 0`` (steady sway and yaw) by Newton from a starboard-turn guess."""
    vr = ca.SX.sym("vr", 2)
    Y, N = sway_yaw_forces(c, u0, vr[0], vr[1], -rudder)
    g = ca.Function("g", [vr], [ca.vertcat(Y, N)])
    solve = ca.rootfinder("steady_turn", "newton", g, {"abstol": 1e-12})
    sol = np.asarray(solve([-0.05, 0.2])).reshape(-1)
    return float(sol[0]), float(sol[1])


def _6dof_run(plant: object, rudder: float, horizon: float) -> np.ndarray:
    x = ca.SX.sym("x", plant.n_states)
    d = ca.SX.sym("d")
    grid = np.linspace(0.0, horizon, int(horizon) + 1)[1:]
    integ = ca.integrator("turn", "cvodes", {"x": x, "p": d, "ode": plant.rhs(x, d, 0.0)},
                          0.0, grid, {"abstol": 1e-10, "reltol": 1e-10})
    return np.asarray(integ(x0=np.array(plant.x0), p=rudder)["xf"])


def steady_turn(plant: str = "sway-yaw", rudder_deg: float = 10.0,
                coefficients: Mapping[str, float] | None = None, *, u0: float = U0,
                horizon: float = 150.0) -> SteadyTurn:
    """The steady turning rate for a constant rudder command at cruise.

    ``sway-yaw``: the steady state of the nonlinear model (Newton on ``Y = N = 0``).
    ``6dof``: 150 s with the rudder held (propeller, depth loop on), the mean of the last
    20 s. The reference has a figure for the sway-yaw model at zero rudder only.
    """
    _check_plant(plant)
    c = remus_coefficients(coefficients)
    rudder = math.radians(rudder_deg)
    if plant == "sway-yaw":
        v, r = _sway_yaw_turn(rudder, u0, c)
        speed = math.hypot(u0, v)
        ref = REFERENCE_ZERO_RUDDER_TURN.get(c["Y_vv"]) if rudder_deg == 0 else None
    else:
        X = _6dof_run(remus_6dof_plant(coefficients=coefficients), rudder, horizon)
        tail = X[:, -20:]
        r = float(np.mean(tail[R_INDEX]))
        speed = float(np.mean(np.hypot(tail[0], tail[1])))
        ref = None
    return SteadyTurn(plant=plant, rudder_deg=float(rudder_deg), r_deg_s=math.degrees(r),
                      speed=speed, diameter_m=2 * speed / abs(r) if r else math.inf,
                      reference_r_deg_s=ref)


@dataclass(frozen=True)
class Trim:
    """The 6-DOF straight, level course: speed and the attitude and fins holding it."""

    speed: float
    thrust_drag_speed: float
    reference_speed: float
    theta_deg: float
    phi_deg: float
    rudder_deg: float
    residual: float

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def trim(coefficients: Mapping[str, float] | None = None) -> Trim:
    """Solve the 6-DOF plant's straight course (``r = 0``, steady, level depth) by Newton.

    Unknowns ``u, v, w, p, q, z, phi, theta`` and the rudder ``delta``; equations: the six
    accelerations, ``z_dot``, ``phi_dot``, ``theta_dot`` zero (``psi_dot = 0`` follows).
    """
    plant = remus_6dof_plant(coefficients=coefficients)
    c = remus_coefficients(coefficients)
    x, residual = straight_trim(plant.rhs, trim_speed(c))
    return Trim(speed=float(math.hypot(x[0], x[1])), thrust_drag_speed=trim_speed(c),
                reference_speed=REFERENCE_TRIM_SPEED, theta_deg=math.degrees(x[10]),
                phi_deg=math.degrees(x[9]), rudder_deg=math.degrees(x[12]), residual=residual)


@dataclass(frozen=True)
class LinearModes:
    """Modes of the 6-DOF linearisation at the straight trim (CasADi Jacobian)."""

    longitudinal: tuple[tuple[float, float], ...]
    lateral: tuple[tuple[float, float], ...]
    min_longitudinal_damping: float
    yaw_unstable: bool
    passed: bool

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


#: The depth loop's gain rule: every longitudinal mode damped at least this much.
LONGITUDINAL_DAMPING = 0.7


def linear_modes(plant: object | None = None) -> LinearModes:
    """Eigenvalues (real, imag) of the 6-DOF plant linearised at its ``x0`` (the trim).

    Longitudinal: ``u, w, q, z, theta``; lateral: ``v, p, r, phi`` and the actuator. Passes
    when the longitudinal modes meet the depth loop's rule (damping ratio >= 0.7, all
    stable); ``yaw_unstable`` reports the sway-yaw mode the heading controller must hold.
    """
    plant = remus_6dof_plant() if plant is None else plant
    x = ca.SX.sym("x", plant.n_states)
    d = ca.SX.sym("d")
    J = ca.Function("modes", [x, d], [ca.jacobian(plant.rhs(x, d, 0.0), x)])
    x0 = np.array(plant.x0)
    A = np.asarray(J(x0, x0[12]))

    def modes(idx: list[int]) -> list[complex]:
        return sorted(np.linalg.eigvals(A[np.ix_(idx, idx)]), key=lambda e: e.real)

    lon, lat = modes([0, 2, 4, 8, 10]), modes([1, 3, 5, 9, 12])
    damping = min(-e.real / abs(e) if abs(e) > 0 else 0.0 for e in lon)
    return LinearModes(
        longitudinal=tuple((float(e.real), float(e.imag)) for e in lon),
        lateral=tuple((float(e.real), float(e.imag)) for e in lat),
        min_longitudinal_damping=float(damping),
        yaw_unstable=bool(max(e.real for e in lat) > 0),
        passed=bool(damping >= LONGITUDINAL_DAMPING))


@dataclass(frozen=True)
class ZigzagTest:
    """The rudder-switching zigzag (the standard manoeuvring test) on a plant."""

    plant: str
    rudder_deg: float
    switch_deg: float
    overshoots_deg: tuple[float, ...]
    switch_times: tuple[float, ...]

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def zigzag_test(plant: str = "6dof", rudder_deg: float = 10.0, switch_deg: float = 10.0, *,
                horizon: float = 120.0, dt: float = 0.05) -> ZigzagTest:
    """Rudder to +``rudder_deg``; reverse it each time the heading passes +-``switch_deg``.

    The closed-loop event the scenario ``zigzag`` replaces by a heading reference
    (docs/plants.md). Integrated by CVODES over ``dt`` steps with the rudder held; a switch
    happens at the first step past the threshold. Overshoot: the heading's excursion past the
    threshold after each switch (deg).
    """
    _check_plant(plant)
    pm = get_plant(plant)
    x = ca.SX.sym("x", pm.n_states)
    d = ca.SX.sym("d")
    step = ca.integrator("zigzag", "cvodes", {"x": x, "p": d, "ode": pm.rhs(x, d, 0.0)},
                         0.0, dt, {"abstol": 1e-10, "reltol": 1e-10})
    heading = pm.heading
    xk = np.array(pm.x0)
    psi0 = float(heading(xk)[0])
    sign, a, thr = 1.0, math.radians(rudder_deg), math.radians(switch_deg)
    switches: list[float] = []
    peaks: list[float] = []
    extreme = 0.0
    for k in range(int(round(horizon / dt))):
        xk = np.asarray(step(x0=xk, p=sign * a)["xf"]).reshape(-1)
        dpsi = float(heading(xk)[0]) - psi0
        if switches:  # the excursion against the new rudder, past the last threshold
            extreme = max(extreme, -sign * dpsi)
        if sign * dpsi >= thr:  # past the threshold in the rudder's direction: reverse
            if switches:
                peaks.append(math.degrees(extreme) - switch_deg)
            switches.append((k + 1) * dt)
            sign, extreme = -sign, -math.inf
    return ZigzagTest(plant=plant, rudder_deg=float(rudder_deg), switch_deg=float(switch_deg),
                      overshoots_deg=tuple(peaks), switch_times=tuple(switches))


def plant_report(plant: str, coefficients: Mapping[str, float] | None = None
                 ) -> dict[str, object]:
    """Every check and figure of ``plant`` as one JSON-friendly dict (``passed`` overall)."""
    _check_plant(plant)
    out: dict[str, object] = {"plant": plant}
    # lazily, for start-up time: sympy and flint are slow to import; the sampled checks skip them
    from srwnn.verification.plants.certificate import certify_dissipation

    energy = energy_check(plant, coefficients)
    out["energy"] = energy.to_dict()
    cert = certify_dissipation(plant, coefficients)
    out["energy_certificate"] = cert.to_dict()
    passed = energy.passed and cert.passed
    turns = [steady_turn(plant, deg, coefficients) for deg in (0.0, 10.0)]
    out["steady_turns"] = [t.to_dict() for t in turns]
    if plant == "sway-yaw":
        eig = eigenvalue_check(coefficients=coefficients)
        out["eigenvalues"] = eig.to_dict()
        passed = passed and eig.passed
    else:
        out["trim"] = trim(coefficients).to_dict()
        modes = linear_modes(remus_6dof_plant(coefficients=coefficients))
        out["linear_modes"] = modes.to_dict()
        passed = passed and modes.passed
    out["passed"] = bool(passed)
    return out
