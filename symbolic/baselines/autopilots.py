"""Classical heading autopilots as baselines: PID with anti-windup and Fossen's integral SMC.

Both are designed on the first-order Nomoto model of the design's nominal yaw model,
linearised at ``r = 0`` (:func:`nomoto_model`):

    r_dot = a r + B delta,   a = dF_bar/dr (0, 0),  B = B_bar(0, 0);
    T_n = -1/a,  K = B T_n  (the Nomoto form T_n r_dot + r = K delta, when a != 0).

Gain rules (stated, never tuned on a comparison; docs/compare.md):

* Bandwidth: ``omega_n = sqrt(1 + K1 K2)``, the natural frequency of the nominal error
  dynamics of the backstepping design being compared (``E1_dot = -K1 E1 + E2``,
  ``E2_dot = -E1 - K2 E2``: ``s^2 + (K1 + K2) s + 1 + K1 K2``), 1.07 rad/s for Table 1, and
  damping ``zeta = 1`` (Fossen recommends 0.8-1 for heading autopilots).
* PID (Fossen, Handbook 2021, PID heading autopilot from pole placement on Nomoto):
  ``delta = (psi_d_ddot - a psi_d_dot) / B - Kp E1 - Kd (r - psi_d_dot) - Ki int E1``, the
  reference feed-forward being Nomoto's inverse. The closed loop ``s^3 + (B Kd - a) s^2 +
  B Kp s + B Ki`` is placed exactly at ``(s^2 + 2 zeta omega_n s + omega_n^2)(s + omega_n/10)``
  (Fossen's ``Ki = omega_n Kp / 10`` puts the integral pole near ``-omega_n/10``; here it is
  exact).
* ISMC (Fossen, Handbook 2021, integral sliding-mode heading autopilot on Nomoto; MSS
  ``ExSMC.m``): ``sigma = r_tilde + 2 lambda E1 + lambda^2 int E1``,
  ``r_r = r - sigma``, ``r_r_dot = psi_d_ddot - 2 lambda r_tilde - lambda^2 E1``,
  ``delta = (T_n r_r_dot + r_r)/K - K_sigma/K sat(sigma/phi)`` (written with a, B so that
  ``a = 0`` works). ``lambda = omega_n`` (the sliding surface's double pole at
  ``-omega_n``); the switching amplitude ``K_sigma/K = delta_max / 2`` (half the rudder;
  Fossen's example has 0.33 rad on a 35 deg rudder); ``phi`` puts the boundary-layer pole of
  ``sigma`` at ``-5 lambda`` on the nominal model (``phi = B delta_sigma / (5 lambda + a)``).
  Inside the layer the nominal closed-loop poles are ``-lambda, -lambda, -5 lambda``.
* Anti-windup (both): conditional integration, the integral of E1 is frozen at a sample
  where the command is saturated and integrating would push it further into the limit (the
  direction from the CasADi derivative of the command in the integral).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from srwnn.symbolic.design import Design
from srwnn.symbolic.laws.control_law import saturate
from srwnn.symbolic.networks.inputs import wrap_angle
from srwnn.symbolic.plants.model import N_HEADING, PlantModel

#: Integral pole of the PID as a fraction of omega_n (Fossen's omega_n / 10).
PID_INTEGRAL_RATIO = 0.1
#: Reaching (boundary-layer) rate of the ISMC as a multiple of lambda.
ISMC_REACHING_RATIO = 5.0
#: The ISMC's switching amplitude as a fraction of the rudder limit.
ISMC_SWITCH_FRACTION = 0.5


@dataclass(frozen=True)
class Nomoto:
    """First-order nominal yaw model ``r_dot = a r + B delta``."""

    a: float
    B: float

    @property
    def T(self) -> float:
        """Nomoto time constant ``-1/a`` (s); inf for ``a = 0``, negative if unstable."""
        return math.inf if self.a == 0 else -1.0 / self.a

    @property
    def K(self) -> float:
        """Nomoto gain ``B T`` (1/s); inf for ``a = 0``."""
        return math.inf if self.a == 0 else self.B * self.T


def nomoto_model(plant: PlantModel) -> Nomoto:
    """The plant's nominal ``F_bar``, ``B_bar`` linearised at ``psi = r = 0``.

    Raises
    ------
    ValueError
        If ``B_bar(0) <= 0`` (Assumption 3) or a figure is not finite.
    """
    y = ca.SX.sym("y", N_HEADING)
    a = float(ca.evalf(ca.substitute(ca.jacobian(plant.nominal_F(y), y)[1], y, ca.DM.zeros(2))))
    B = float(plant.nominal_B(ca.DM.zeros(2)))
    if not (math.isfinite(a) and math.isfinite(B)) or B <= 0:
        raise ValueError(f"plant {plant.name!r}: nominal model must have finite dF_bar/dr and "
                         f"B_bar > 0 at r = 0, got {a!r}, {B!r}")
    return Nomoto(a, B)


def bandwidth(design: Design) -> tuple[float, float]:
    """``(omega_n, zeta)`` of the rule: ``sqrt(1 + K1 K2)`` of the design, and 1."""
    p = design.params
    return math.sqrt(1.0 + p.k1 * p.k2), 1.0


def pid_gains(nomoto: Nomoto, omega_n: float, zeta: float = 1.0) -> dict[str, float]:
    """``Kp, Kd, Ki`` placing the poles at ``(s^2 + 2 zeta w s + w^2)(s + w/10)``."""
    p = PID_INTEGRAL_RATIO * omega_n
    c2 = 2 * zeta * omega_n + p
    c1 = omega_n**2 + 2 * zeta * omega_n * p
    c0 = omega_n**2 * p
    B, a = nomoto.B, nomoto.a
    return {"Kp": c1 / B, "Kd": (c2 + a) / B, "Ki": c0 / B}


def ismc_gains(nomoto: Nomoto, omega_n: float, delta_max: float) -> dict[str, float]:
    """``lambda, delta_sigma (= K_sigma/K), phi`` of the ISMC rule.

    Raises
    ------
    ValueError
        If the nominal model is so unstable that the reaching rate cannot be placed.
    """
    lam = omega_n
    rho = ISMC_REACHING_RATIO * lam
    if rho + nomoto.a <= 0:
        raise ValueError(f"ismc: reaching rate {rho:g} does not exceed the open-loop "
                         f"instability {nomoto.a:g}")
    dsig = ISMC_SWITCH_FRACTION * (delta_max if math.isfinite(delta_max) else math.pi / 4)
    return {"lambda": lam, "delta_sigma": dsig, "phi": nomoto.B * dsig / (rho + nomoto.a)}


@dataclass(frozen=True, eq=False)
class Baseline:
    """A non-backstepping heading controller with the same sampled interface.

    Attributes
    ----------
    name : str
    signals : casadi.Function
        ``(x[2] = [psi, r], ref[3], state[k]) -> (delta, delta_unsat, E1, state_rate,
        state_next)``; ``state_rate`` is the continuous-time rate (for pole checks),
        ``state_next`` the sampled update with anti-windup.
    state0 : tuple of float
        Initial controller state.
    plant : PlantModel
        The plant it runs on (the design's).
    disturbance : callable or None
        As ``Design.disturbance``.
    T, delta_max : float
        Sampling period and rudder limit (the design's).
    gains : dict
        The gains of the rule, and the Nomoto figures they came from.
    """

    name: str
    signals: ca.Function
    state0: tuple[float, ...]
    plant: PlantModel
    disturbance: object
    T: float
    delta_max: float
    gains: dict[str, float] = field(default_factory=dict)

    @property
    def n_state(self) -> int:
        """Length of the controller state."""
        return self.signals.numel_in(2)

    def step(self) -> ca.Function:
        """``(x[2], ref[3], state[k]) -> (delta, state_next)``, the one sample to export."""
        x, ref, st = (ca.SX.sym(n, self.signals.numel_in(i))
                      for i, n in enumerate(("x", "ref", "state")))
        out = self.signals(x, ref, st)
        return ca.Function(f"{self.name}_step", [x, ref, st], [out[0], out[4]],
                           ["x", "ref", "state"], ["delta", "state_next"])


def _finish(name: str, x: ca.SX, ref: ca.SX, z: ca.SX, E1: ca.SX, delta_unsat: ca.SX,
            design: Design, gains: dict[str, float]) -> Baseline:
    """Saturation, conditional integration of ``z_dot = E1`` and the packaged Baseline."""
    p = design.params
    delta = saturate(delta_unsat, p.delta_max)
    grow = ca.jacobian(delta_unsat, z) * E1  # how integrating moves the command
    if p.saturated:
        windup = ca.logic_and(ca.fabs(delta_unsat) > p.delta_max, delta_unsat * grow > 0)
        z_next = ca.if_else(windup, z, z + p.T * E1)
    else:
        z_next = z + p.T * E1
    f = ca.Function(f"{name}_signals", [x, ref, z],
                    [delta, delta_unsat, E1, E1, z_next],
                    ["x", "ref", "state"],
                    ["delta", "delta_unsat", "E1", "state_rate", "state_next"])
    return Baseline(name=name, signals=f, state0=(0.0,), plant=design.plant,
                    disturbance=design.disturbance, T=p.T, delta_max=p.delta_max,
                    gains=gains)


def _symbols(design: Design) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
    x, ref, z = ca.SX.sym("x", N_HEADING), ca.SX.sym("ref", 3), ca.SX.sym("z", 1)
    E1 = x[0] - ref[0]
    if design.plant.wrap_heading:
        E1 = wrap_angle(E1)
    return x, ref, z, E1


def pid_baseline(design: Design, omega_n: float | None = None, zeta: float | None = None
                 ) -> Baseline:
    """The PID heading autopilot of the rule (module docstring) for ``design``'s plant."""
    nom = nomoto_model(design.plant)
    w0, z0 = bandwidth(design)
    w, zeta = (w0 if omega_n is None else omega_n), (z0 if zeta is None else zeta)
    g = pid_gains(nom, w, zeta)
    x, ref, z, E1 = _symbols(design)
    ff = (ref[2] - nom.a * ref[1]) / nom.B  # Nomoto's inverse on the reference
    u = ff - g["Kp"] * E1 - g["Kd"] * (x[1] - ref[1]) - g["Ki"] * z
    gains = {**g, "omega_n": w, "zeta": zeta, "nomoto_a": nom.a, "nomoto_B": nom.B,
             "nomoto_T": nom.T, "nomoto_K": nom.K}
    return _finish("pid", x, ref, z, E1, u, design, gains)


def ismc_baseline(design: Design, omega_n: float | None = None) -> Baseline:
    """Fossen's integral sliding-mode heading autopilot of the rule for ``design``'s plant."""
    nom = nomoto_model(design.plant)
    w = bandwidth(design)[0] if omega_n is None else omega_n
    g = ismc_gains(nom, w, design.params.delta_max)
    lam, dsig, phi = g["lambda"], g["delta_sigma"], g["phi"]
    x, ref, z, E1 = _symbols(design)
    r_tilde = x[1] - ref[1]
    sigma = r_tilde + 2 * lam * E1 + lam**2 * z[0]
    r_r = x[1] - sigma
    r_r_dot = ref[2] - 2 * lam * r_tilde - lam**2 * E1
    sat = ca.fmin(ca.fmax(sigma / phi, -1), 1)
    u = (r_r_dot - nom.a * r_r) / nom.B - dsig * sat
    gains = {**g, "omega_n": w, "K_sigma": dsig * nom.K, "nomoto_a": nom.a,
             "nomoto_B": nom.B, "nomoto_T": nom.T, "nomoto_K": nom.K}
    return _finish("ismc", x, ref, z, E1, u, design, gains)


def nominal_poles(baseline: Baseline) -> np.ndarray:
    """Poles of the baseline on its own nominal Nomoto model, linearised at the origin.

    The loop ``psi_dot = r``, ``r_dot = a r + B delta_unsat(x, 0, z)``, ``z_dot = E1``
    (reference at rest, no saturation, inside the ISMC's boundary layer), its Jacobian by
    CasADi. The gain rules are checked against this.
    """
    nom = nomoto_model(baseline.plant)
    x, z = ca.SX.sym("x", N_HEADING), ca.SX.sym("z", baseline.n_state)
    out = dict(zip(baseline.signals.name_out(), baseline.signals(x, ca.SX.zeros(3), z),
                   strict=True))
    s = ca.vertcat(x, z)
    rate = ca.vertcat(x[1], nom.a * x[1] + nom.B * out["delta_unsat"], out["state_rate"])
    J = ca.Function("J", [s], [ca.jacobian(rate, s)])(np.zeros(s.numel()))
    return np.linalg.eigvals(np.asarray(J, dtype=float))
