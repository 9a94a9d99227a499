"""Derive adaptation laws from a Lyapunov candidate and any approximator (issue 3, item 4).

With the weight rates ``A_hat_dot`` and ``theta_u_hat_dot`` left as unknown symbols, V3_dot
along the closed loop (:func:`srwnn.symbolic.laws.error_dynamics.closed_loop`) is affine in them.
Assumption 4 (``|alpha| <= delta_u = theta_u*^T Lambda_u``, eq. 23) is applied by its worst
case: V3_dot is affine in alpha, so over the admissible alphas

    max V3_dot = V3_dot|_{alpha=0} + |dV3_dot/dalpha| delta_u.

The laws are the rates that make the coefficients of A_tilde (``d/dA*``) and of
theta_u_tilde (``-d/dtheta_u*``, since theta_u_tilde = theta_u_hat - theta_u*) vanish; both
coefficients are affine in the unknown rates, so one linear solve each gives them. For the
paper's V3 (eq. 27) and SRWNN this recovers eqs. (25)-(26); for another network or another
candidate it gives that design's laws, or says why there are none.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.affine import DerivationError, solve_affine
from srwnn.symbolic.laws.error_dynamics import (
    ClosedLoop,
    LyapunovCandidate,
    build_closed_loop,
    hook_rates,
)
from srwnn.symbolic.laws.strict_feedback.derivation import derive_strict_feedback_laws


@dataclass(frozen=True)
class DerivedLaws:
    """Adaptation laws derived from a Lyapunov candidate.

    Attributes
    ----------
    closed : ClosedLoop
        The closed loop with the rates as free symbols ``rate_A``, ``rate_theta``.
    rate_A, rate_theta : casadi.SX
        The unknown-rate symbols that were solved for.
    A_hat_dot, theta_u_hat_dot : casadi.SX
        The derived laws, expressions of the closed-loop symbols (no unknowns left).
    worst_case_vdot : casadi.SX
        V3_dot at the worst admissible alpha, with the rates still free.
    coef_A_tilde, coef_theta_tilde : casadi.SX
        The coefficients that the laws make vanish.
    residual : casadi.SX
        ``worst_case_vdot`` with the derived laws inserted: what V3_dot is bounded by.
    """

    closed: ClosedLoop
    rate_A: ca.SX
    rate_theta: ca.SX
    A_hat_dot: ca.SX
    theta_u_hat_dot: ca.SX
    worst_case_vdot: ca.SX
    coef_A_tilde: ca.SX
    coef_theta_tilde: ca.SX
    residual: ca.SX

    def function(self) -> ca.Function:
        """The laws as a Function of ``(x, ref, A_hat, mem, theta_u_hat[, dmem_dA][, aux])``."""
        s = self.closed.symbols
        syms = [s.x, s.ref, s.A_hat, s.mem, s.theta_u_hat]
        names = ["x", "ref", "A_hat", "mem", "theta_u_hat"]
        for name in ("dmem_dA", "aux"):
            if getattr(s, name) is not None:
                syms.append(getattr(s, name))
                names.append(name)
        free = [v for v in self.closed.gains.values() if isinstance(v, ca.SX)]
        return ca.Function(
            "derived_laws", syms + free, [self.A_hat_dot, self.theta_u_hat_dot],
            names + [str(v) for v in free], ["A_hat_dot", "theta_u_hat_dot"],
        )


def derive_adaptation_laws(design: Design, **options: object) -> object:
    """Derive the adaptation laws of ``design`` from its Lyapunov candidate.

    For the paper's law :func:`derive_heading_laws` (``options``: ``lyapunov``, ``gains``),
    a :class:`DerivedLaws`; for the strict-feedback law, from V_n
    (:func:`srwnn.symbolic.laws.strict_feedback.derivation.derive_strict_feedback_laws`;
    ``gains``, ``derivative``). :data:`DERIVATIONS` finds it by the design's law.
    """
    design = require_design(design)
    return DERIVATIONS[design.law.kind](design, **options)


def derive_heading_laws(
    design: Design,
    *,
    lyapunov: LyapunovCandidate | None = None,
    gains: Mapping[str, object] | None = None,
) -> DerivedLaws:
    """Derive the adaptation laws that cancel the parameter-error terms of V_dot.

    Parameters
    ----------
    design : Design
        The design: its network, nominal model and Lyapunov candidate.
    lyapunov : callable, optional
        ``(E1, E2, A_tilde, theta_u_tilde, lambda1=, lambda2=) -> V`` instead of the
        design's (eq. 27 by default).
    gains : mapping, optional
        Gain overrides, possibly SX symbols (see :func:`closed_loop`).

    Returns
    -------
    DerivedLaws

    Raises
    ------
    DerivationError
        If the candidate leaves no unique rate (e.g. it has no A_tilde term), if the law
        would need the unknown A* or theta_u*, or if V_dot is not affine in alpha.
    """
    design = require_design(design)
    holder: dict[str, ca.SX] = {}

    def unknown_rates(grad, E2, lam, *, lambda1, lambda2):
        holder["A"] = ca.SX.sym("A_hat_dot", grad.numel())
        holder["theta"] = ca.SX.sym("theta_u_hat_dot", lam.numel())
        return holder["A"], holder["theta"]

    cl = build_closed_loop(design, hook_rates(unknown_rates), gains=gains, lyapunov=lyapunov)
    U, W = holder["A"], holder["theta"]
    s = cl.symbols
    c_alpha = ca.jacobian(cl.vdot3, s.alpha)
    if ca.depends_on(c_alpha, s.alpha):
        raise DerivationError("V_dot is not affine in alpha; Assumption 4 cannot be applied")
    # worst case of |alpha| <= delta_u (eq. 23) for an affine dependence
    worst = ca.substitute(cl.vdot3, s.alpha, 0) + ca.fabs(c_alpha) * cl.delta_u
    coef_A = ca.jacobian(worst, s.A_star).T  # d/dA_tilde at fixed A_hat
    coef_theta = -ca.jacobian(worst, s.theta_u_star).T  # d/dtheta_tilde at fixed theta_hat
    A_dot = solve_affine(coef_A, U, "A_tilde")
    th_dot = solve_affine(coef_theta, W, "theta_u_tilde")
    for name, law in (("A_hat_dot", A_dot), ("theta_u_hat_dot", th_dot)):
        if ca.depends_on(law, ca.vertcat(s.A_star, s.theta_u_star)):
            raise DerivationError(f"the derived {name} needs the unknown A* or theta_u*")
        if ca.depends_on(law, ca.vertcat(U, W)):
            raise DerivationError(f"the derived {name} couples the two laws")
        if s.delta_applied is not None and ca.depends_on(law, s.delta_applied):
            raise DerivationError(f"the derived {name} needs the applied command, which the "
                                  "controller does not know before it applies it")
    residual = ca.substitute(worst, ca.vertcat(U, W), ca.vertcat(A_dot, th_dot))
    return DerivedLaws(
        closed=cl, rate_A=U, rate_theta=W, A_hat_dot=A_dot, theta_u_hat_dot=th_dot,
        worst_case_vdot=worst, coef_A_tilde=coef_A, coef_theta_tilde=coef_theta,
        residual=residual,
    )


#: The derivation of each law, by the law's kind.
DERIVATIONS: dict[str, Callable[..., object]] = {
    "heading": derive_heading_laws,
    "strict-feedback": derive_strict_feedback_laws,
}
