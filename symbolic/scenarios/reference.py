"""Reference headings and their derivatives, derived symbolically; Fossen's reference model."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca


def paper_reference(t: ca.SX) -> ca.SX:
    """The paper's reference heading ``psi_d = sin(0.7 t) + 2 cos(0.3 t)`` (Section IV)."""
    return ca.sin(0.7 * t) + 2 * ca.cos(0.3 * t)


def reference_triple(t: ca.SX, heading: Callable[[ca.SX], ca.SX] = paper_reference) -> ca.SX:
    """Return ``[psi_d, psi_d_dot, psi_d_ddot]`` at ``t``, differentiated by CasADi.

    Parameters
    ----------
    t : casadi.SX
        Scalar time symbol (or expression).
    heading : callable
        Builds ``psi_d`` from a scalar SX time; must be twice differentiable.
    """
    tau = ca.SX.sym("tau")
    psi = heading(tau)
    dpsi = ca.jacobian(psi, tau)
    ddpsi = ca.jacobian(dpsi, tau)
    f = ca.Function("psi_d", [tau], [ca.vertcat(psi, dpsi, ddpsi)])
    return f(t)


def reference_derivatives(t: ca.SX, heading: Callable[[ca.SX], ca.SX], order: int) -> ca.SX:
    """Return ``[y_d, y_d', ..., y_d^(order)]`` at ``t``, each differentiated by CasADi.

    The order-n strict-feedback law needs ``order = n`` (its last virtual control's time
    derivative reads ``y_d^(n)``); :func:`reference_triple` is ``order = 2``, kept as it is
    for the paper's law.

    Raises
    ------
    ValueError
        If ``order`` is not an integer >= 1.
    """
    if isinstance(order, bool) or not isinstance(order, int) or order < 1:
        raise ValueError(f"order must be an integer >= 1, got {order!r}")
    tau = ca.SX.sym("tau")
    terms = [ca.SX(heading(tau))]
    for _ in range(order):
        terms.append(ca.jacobian(terms[-1], tau))
    f = ca.Function("y_d", [tau], [ca.vertcat(*terms)])
    return f(t)


def reference_function(heading: Callable[[ca.SX], ca.SX] = paper_reference) -> ca.Function:
    """Return ``t -> ref = [psi_d, psi_d_dot, psi_d_ddot]`` as a CasADi Function."""
    t = ca.SX.sym("t")
    return ca.Function("reference", [t], [reference_triple(t, heading)], ["t"], ["ref"])


# --- Fossen's third-order reference model, in closed form -------------------------------------
#
# Fossen (Handbook of Marine Craft Hydrodynamics and Motion Control, 2021, sec. 15.1) filters a
# heading command r through psi_d / r = omega^3 / ((s + omega)(s^2 + 2 zeta omega s + omega^2));
# with zeta = 1 (critically damped) this is omega^3 / (s + omega)^3. Fossen's rate and
# acceleration limits saturate the filter's internal states, which needs a reference state in
# the closed-loop vector. Here the command is a sum of steps (or a ramp), and the response of
# each is written in closed form; each step gets the largest bandwidth <= omega for which its
# peak rate and acceleration stay within the limits. The reference stays a function of t alone
# (the Scenario, the rollout and the C export are unchanged; CasADi differentiates it).

#: Peak rate of the unit-step response of omega^3/(s+omega)^3, per omega: 2 e^-2 (at omega t = 2).
STEP_RATE_PEAK = 2.0 * math.exp(-2.0)

#: Peak |acceleration| of that response, per omega^2: (sqrt 2 - 1) e^-(2 - sqrt 2).
STEP_ACCEL_PEAK = (math.sqrt(2.0) - 1.0) * math.exp(-(2.0 - math.sqrt(2.0)))


def third_order_step(tau: ca.SX, omega: float) -> ca.SX:
    """Unit-step response ``1 - e^(-w tau) (1 + w tau + (w tau)^2 / 2)`` (0 for ``tau <= 0``).

    It is C^2 at ``tau = 0`` (value, rate and acceleration start at zero), so the reference's
    second derivative stays continuous.
    """
    s = omega * ca.fmax(tau, 0)
    return ca.if_else(tau > 0, 1 - ca.exp(-s) * (1 + s + s**2 / 2), 0)


def third_order_ramp(tau: ca.SX, omega: float) -> ca.SX:
    """Unit-ramp response ``tau - 3/w + e^(-w tau) (3/w + 2 tau + w tau^2 / 2)`` (0 before)."""
    tp = ca.fmax(tau, 0)
    s = omega * tp
    return ca.if_else(tau > 0, tp - 3 / omega + ca.exp(-s) * (3 / omega + 2 * tp + s * tp / 2),
                      0)


@dataclass(frozen=True)
class ReferenceModel:
    """Fossen's critically damped third-order reference model with rate and accel limits.

    Parameters
    ----------
    omega : float
        Bandwidth, rad/s.
    rate_max, accel_max : float
        Limits on ``|psi_d_dot|`` (rad/s) and ``|psi_d_ddot|`` (rad/s^2).
    """

    omega: float = 0.5
    rate_max: float = math.radians(5.0)
    accel_max: float = math.radians(2.0)

    def __post_init__(self) -> None:
        for name in ("omega", "rate_max", "accel_max"):
            val = getattr(self, name)
            if isinstance(val, bool) or not isinstance(val, (int, float)) or not (
                    math.isfinite(val) and val > 0):
                raise ValueError(f"reference model {name} must be a positive number, got "
                                 f"{val!r}")

    def step_bandwidth(self, size: float) -> float:
        """Largest bandwidth ``<= omega`` keeping a step of ``size`` rad within the limits."""
        a = abs(size)
        if a == 0:
            return self.omega
        return min(self.omega, self.rate_max / (STEP_RATE_PEAK * a),
                   math.sqrt(self.accel_max / (STEP_ACCEL_PEAK * a)))

    def ramp_bandwidth(self, rate: float) -> float:
        """Largest bandwidth ``<= omega`` keeping a ramp's start within the accel limit."""
        a = abs(rate)
        return self.omega if a == 0 else min(self.omega, self.accel_max / (STEP_RATE_PEAK * a))


@dataclass(frozen=True)
class StepSequence:
    """``psi_d(t) = psi0 + sum_k size_k g(t - t_k)``: heading steps through the model.

    Parameters
    ----------
    psi0 : float
        Heading before the first step, rad.
    steps : tuple of (float, float)
        ``(time s, size rad)`` of each heading change.
    model : ReferenceModel
    """

    psi0: float = 0.0
    steps: tuple[tuple[float, float], ...] = ()
    model: ReferenceModel = ReferenceModel()

    def __call__(self, t: ca.SX) -> ca.SX:
        out = ca.SX(self.psi0)
        for tk, size in self.steps:
            out = out + size * third_order_step(t - tk, self.model.step_bandwidth(size))
        return out


@dataclass(frozen=True)
class Sinusoid:
    """``psi_d(t) = psi0 + amplitude sin(2 pi t / period)``: a slow heading sweep."""

    amplitude: float = math.radians(30.0)
    period: float = 60.0
    psi0: float = 0.0

    def __call__(self, t: ca.SX) -> ca.SX:
        return self.psi0 + self.amplitude * ca.sin(2 * math.pi / self.period * t)


@dataclass(frozen=True)
class SteadyTurn:
    """A turning circle: from ``psi0``, a constant heading rate ``rate`` ordered at ``start``.

    The rate command passes through the reference model (its ramp response), so the rate
    builds up smoothly and the acceleration limit holds.
    """

    rate: float = math.radians(5.0)
    psi0: float = 0.0
    start: float = 5.0
    model: ReferenceModel = ReferenceModel()

    def __call__(self, t: ca.SX) -> ca.SX:
        return self.psi0 + self.rate * third_order_ramp(t - self.start,
                                                        self.model.ramp_bandwidth(self.rate))
