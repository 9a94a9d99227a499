"""No modification: the laws solved from V3 as they are (eqs. 25-26 for the SRWNN)."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.laws.modifications.base import Modification, RateContext


@dataclass(frozen=True)
class NoModification(Modification):
    """The paper's laws: ``A_hat_dot = lambda1 g E2``, ``theta_u_hat_dot = lambda2 |E2|
    Lambda_u``."""

    name = "none"
    title = "none (the paper's laws, eqs. 25-26)"
    reference = "the paper, Theorem 1"

    def rates(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
              ) -> tuple[ca.SX, ca.SX]:
        return A_dot, theta_dot

    def stated_change(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
                      ) -> tuple[ca.SX, ca.SX]:
        return ca.SX.zeros(A_dot.shape), ca.SX.zeros(theta_dot.shape)
