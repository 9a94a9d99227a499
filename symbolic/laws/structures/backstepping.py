"""Eq. (24): the paper's adaptive backstepping law, as the default law structure."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.laws.control_law import backstepping_law
from srwnn.symbolic.laws.structures.base import Law, LawContext, LawSignals


@dataclass(frozen=True)
class Backstepping(Law):
    """The law of eqs. (12)-(14) and (24): no states of its own, E1 and E2 in V3."""

    name = "backstepping"
    title = "adaptive backstepping, eq. (24)"
    citation = "the paper, eqs. (12)-(14) and (24)"

    def build(self, ctx: LawContext) -> LawSignals:
        law = backstepping_law(
            ctx.x, ctx.ref, ctx.omega_hat, ctx.theta_u, k1=ctx.k1, k2=ctx.k2, beta=ctx.beta,
            F_bar=ctx.F_bar, B_bar=ctx.B_bar, delta_max=ctx.delta_max, wrap=ctx.wrap)
        return LawSignals(law=law, rates=lambda delta: ca.SX(0, 1))
