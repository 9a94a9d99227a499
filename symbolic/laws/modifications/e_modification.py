"""The e-modification (Narendra & Annaswamy): a leakage scaled by the tracking error |E2|.

    A_hat_dot = lambda1 (g E2 - sigma1 |E2| A_hat),
    theta_u_hat_dot = lambda2 |E2| (Lambda_u - sigma2 theta_u_hat).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.laws.modifications.base import Modification, RateContext


@dataclass(frozen=True)
class EModification(Modification):
    """Leakage ``- lambda sigma |E2| theta_hat`` on both laws.

    Parameters
    ----------
    sigma1, sigma2 : float
        Leakage of A_hat and theta_u_hat, >= 0 (the sigma-modification's settings).
    """

    sigma1: float = 0.1
    sigma2: float = 5.0

    name = "e"
    title = "e-modification"
    reference = "Narendra & Annaswamy, IEEE TAC 32(2), 1987"
    bound = "e"
    help = {"sigma1": "leakage of A_hat in the sigma/e modification (default 0.1)",
            "sigma2": "leakage of theta_u_hat in the sigma/e modification (default 5)"}

    def rates(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
              ) -> tuple[ca.SX, ca.SX]:
        a = ca.fabs(ctx.E2)
        s1, s2 = self.setting("sigma1", ctx), self.setting("sigma2", ctx)
        return (A_dot - ctx.lambda1 * s1 * a * ctx.A_hat,
                theta_dot - ctx.lambda2 * s2 * a * ctx.theta_u_hat)

    def stated_change(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
                      ) -> tuple[ca.SX, ca.SX]:
        scale = ca.sqrt(ctx.E2 * ctx.E2)  # |E2|, written another way than rates() does
        return (-(self.setting("sigma1", ctx) * ctx.lambda1) * scale * ctx.A_hat,
                -(self.setting("sigma2", ctx) * ctx.lambda2) * scale * ctx.theta_u_hat)
