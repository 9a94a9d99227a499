"""The adaptive backstepping control law of eqs. (12)-(14) and (24)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca


@dataclass(frozen=True)
class ControlLaw:
    """The signals of one evaluation of the control law (all CasADi expressions).

    Attributes
    ----------
    E1, E1_dot : tracking error (eq. 12) and its derivative (eq. 13).
    s : stabilising function (eq. 14).
    E2 : ``x2 - s``, the error of the virtual control.
    Lambda_u : regressor ``[1, |x1|, |x2|]`` of Assumption 4.
    delta_u_hat : robust-term gain ``theta_u_hat^T Lambda_u``.
    robust : the robust term ``delta_u_hat E2 / (|E2| + beta)``.
    delta_unsat : eq. (24) before the rudder limit.
    delta : the rudder command after saturation.
    e1, e2 : the errors the Lyapunov candidate and the adaptation laws are written in:
        E1 and E2 for eq. (24); the compensated tracking errors of command-filtered
        backstepping, the augmented error of the integral law
        (:mod:`srwnn.symbolic.laws.structures`). ``None`` means E1, E2.
    """

    E1: ca.SX
    E1_dot: ca.SX
    s: ca.SX
    E2: ca.SX
    Lambda_u: ca.SX
    delta_u_hat: ca.SX
    robust: ca.SX
    delta_unsat: ca.SX
    delta: ca.SX
    e1: ca.SX | None = None
    e2: ca.SX | None = None

    @property
    def errors(self) -> tuple[ca.SX, ca.SX]:
        """``(e1, e2)``: the errors of the Lyapunov candidate (E1, E2 unless stated)."""
        return (self.E1 if self.e1 is None else self.e1,
                self.E2 if self.e2 is None else self.e2)


def regressor(x: ca.SX) -> ca.SX:
    """The bounding regressor ``Lambda_u = [1, |x1|, |x2|]`` of eq. (23)."""
    return ca.vertcat(1, ca.fabs(x[0]), ca.fabs(x[1]))


def boundary_layer(E2: ca.SX, beta: object) -> ca.SX:
    """``E2 / (|E2| + beta)`` of eq. (24); ``sign(E2)`` when ``beta`` is the number 0.

    A numeric zero is special-cased because ``E2/|E2|`` is 0/0 at ``E2 = 0``; a symbolic
    ``beta`` keeps the quotient.
    """
    if isinstance(beta, (int, float)) and beta == 0:
        return ca.sign(E2)
    return E2 / (ca.fabs(E2) + beta)


def saturate(delta: ca.SX, delta_max: float) -> ca.SX:
    """Clip the rudder command to ``[-delta_max, delta_max]`` (no-op for ``inf``)."""
    if isinstance(delta_max, (int, float)) and not math.isfinite(delta_max):
        return delta
    return ca.fmin(ca.fmax(delta, -delta_max), delta_max)


def tracking_errors(x: ca.SX, ref: ca.SX, k1: object, wrap: bool = False
                    ) -> tuple[ca.SX, ca.SX]:
    """``E1 = x1 - psi_d`` (eq. 12; wrapped to (-pi, pi] if ``wrap``) and ``E2 = x2 - s``
    with ``s = -K1 E1 + psi_d_dot`` (eq. 14).

    The one place the heading error is formed: the control law and the robust
    modifications both take it from here.
    """
    E1 = x[0] - ref[0]  # eq. (12)
    if wrap:  # the shortest turn: atan2 of the error's sine and cosine
        E1 = ca.atan2(ca.sin(E1), ca.cos(E1))
    s = -k1 * E1 + ref[1]  # eq. (14)
    return E1, x[1] - s


def backstepping_law(
    x: ca.SX,
    ref: ca.SX,
    omega_hat: ca.SX,
    theta_u: ca.SX,
    *,
    k1: object,
    k2: object,
    beta: object,
    F_bar: object,
    B_bar: object,
    delta_max: float = math.inf,
    wrap: bool = False,
) -> ControlLaw:
    """Build the SRWNN adaptive backstepping law, eqs. (12)-(14) and (24).

    Eq. (24) as printed uses ``F``, ``B`` and ``psi_d_dot``; the derivation (eqs. 17-20)
    needs the nominal ``F_bar``, ``B_bar`` and ``psi_d_ddot``, which is what is built here
    (docs/paper-notes.md).

    Parameters
    ----------
    x : casadi.SX
        Measured state ``[psi, r]``.
    ref : casadi.SX
        ``[psi_d, psi_d_dot, psi_d_ddot]``.
    omega_hat : casadi.SX
        The SRWNN's estimate of the uncertainty Omega.
    theta_u : casadi.SX
        Estimate ``theta_u_hat`` (3) of the error-bound weights.
    k1, k2, beta : float or casadi.SX
        Gains; symbols are allowed so proofs can keep them free.
    F_bar, B_bar : casadi.SX
        The known drift and rudder gain of eq. (5) at the measured state (the design's
        ``plant.nominal_F(x)``, ``plant.nominal_B(x)``).
    delta_max : float
        Rudder limit (rad); ``inf`` for none.
    wrap : bool
        Wrap the heading error E1 to (-pi, pi] (a real compass); the paper's plant keeps
        the unwrapped error of eq. (12).

    Returns
    -------
    ControlLaw
    """
    dpsi_d, ddpsi_d = ref[1], ref[2]
    E1, E2 = tracking_errors(x, ref, k1, wrap)  # eqs. (12), (14)
    E1_dot = x[1] - dpsi_d  # eq. (13), v = x2
    s = -k1 * E1 + dpsi_d  # eq. (14)
    Lambda_u = regressor(x)
    delta_u_hat = ca.dot(theta_u, Lambda_u)
    robust = delta_u_hat * boundary_layer(E2, beta)
    delta_unsat = (  # eq. (24), nominal F_bar, B_bar and psi_d_ddot
        -F_bar - omega_hat - robust - k1 * E1_dot + ddpsi_d - k2 * E2 - E1
    ) / B_bar
    return ControlLaw(
        E1=E1, E1_dot=E1_dot, s=s, E2=E2, Lambda_u=Lambda_u, delta_u_hat=delta_u_hat,
        robust=robust, delta_unsat=delta_unsat, delta=saturate(delta_unsat, delta_max),
    )
