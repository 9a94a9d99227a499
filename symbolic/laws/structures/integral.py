"""Integral action by an augmented error (an integral-augmented backstepping law).

With ``chi = int E1 dt`` (a controller state) and the integral gain ``k_I``:

    e1 = E1 + k_I chi,     s = -K1 e1 + psi_d_dot - k_I E1,     E2 = r - s,

so ``e1_dot = E1_dot + k_I E1 = -K1 e1 + E2``; the command
``delta = (-F_bar - Omega_hat - robust(E2) + s_dot - K2 E2 - e1) / B_bar`` gives
``E2_dot = -K2 E2 - e1 + Omega - Omega_hat - robust``: eq. (24)'s error dynamics in
``(e1, E2)``. ``s_dot`` is derived by CasADi from ``s(psi, chi, psi_d, psi_d_dot)`` along
``psi_dot = r``, ``chi_dot = E1`` (``s`` does not depend on ``r``, so no unknown ``r_dot``
enters). V3 is written in ``(e1, E2)``; :mod:`srwnn.verification.proofs.law_structures`
proves ``V3_dot <= -K1 e1^2 - K2 E2^2 + delta_u_hat beta |E2| / (|E2| + beta)``. What that
gives for the heading error: ``E1 = e1 - k_I chi`` with ``chi_dot = -k_I chi + e1``, a
stable first-order filter of ``e1`` (input-to-state stable), so ``E1`` is bounded by the
bound on ``e1`` times ``2``, and tends to 0 where ``e1`` does. What the integral adds over
eq. (24): a constant Omega the network does not learn is rejected at steady state.

The sampled controller integrates ``chi`` by explicit Euler and holds it at a sample where
the command is saturated and integrating would push it further into the limit (conditional
integration, the rule of the PID and ISMC baselines); the proof is of the unsaturated law.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.laws.control_law import (
    ControlLaw,
    boundary_layer,
    regressor,
    saturate,
    tracking_errors,
)
from srwnn.symbolic.laws.structures.base import Law, LawContext, LawSignals


@dataclass(frozen=True)
class IntegralLaw(Law):
    """Integral-augmented backstepping (module docstring).

    Parameters
    ----------
    integral_gain : float
        ``k_I`` of the augmented error ``e1 = E1 + k_I int E1``, 1/s.
    """

    integral_gain: float = 0.1

    name = "integral"
    title = "backstepping with integral action (augmented error)"
    citation = "integral-augmented backstepping; Fossen 2021, integral action in autopilots"
    help = {"integral_gain": "integral law: gain k_I of the augmented error e1 = E1 + k_I "
                             "int E1, 1/s (default 0.1)"}
    states = ("chi",)
    integrals = ("chi",)

    def build(self, ctx: LawContext) -> LawSignals:
        x, ref, k1 = ctx.x, ctx.ref, ctx.k1
        kI = self.setting("integral_gain", ctx)
        chi = ctx.aux[0]
        E1, _ = tracking_errors(x, ref, k1, ctx.wrap)  # eq. (12)
        e1 = E1 + kI * chi
        s = -k1 * e1 + ref[1] - kI * E1
        if ca.depends_on(s, x[1]):  # pragma: no cover - the formula above has no r
            raise ValueError("the integral law's s must not depend on r")
        # s_dot along psi_dot = r, chi_dot = E1, and the reference's own derivatives
        s_dot = (ca.jacobian(s, x)[0] * x[1] + ca.jacobian(s, chi) * E1
                 + ca.mtimes(ca.jacobian(s, ref), ca.vertcat(ref[1], ref[2], 0)))
        E2 = x[1] - s
        Lambda_u = regressor(x)
        delta_u_hat = ca.dot(ctx.theta_u, Lambda_u)
        robust = delta_u_hat * boundary_layer(E2, ctx.beta)
        unsat = (-ctx.F_bar - ctx.omega_hat - robust + s_dot - ctx.k2 * E2 - e1) / ctx.B_bar
        delta = saturate(unsat, ctx.delta_max)
        windup = None
        if isinstance(ctx.delta_max, float) and ctx.delta_max != float("inf"):
            push = ca.jacobian(unsat, chi) * E1  # how integrating moves the command
            windup = ca.logic_and(ca.fabs(unsat) > ctx.delta_max, unsat * push > 0)
        law = ControlLaw(E1=E1, E1_dot=x[1] - ref[1], s=s, E2=E2, Lambda_u=Lambda_u,
                         delta_u_hat=delta_u_hat, robust=robust, delta_unsat=unsat,
                         delta=delta, e1=e1, e2=E2)
        return LawSignals(law=law, rates=lambda applied: ca.vertcat(E1), windup=windup)
