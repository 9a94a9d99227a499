"""The sigma-modification (Ioannou & Sun, Robust Adaptive Control, 8.4.1): a constant leakage.

    A_hat_dot = lambda1 (g E2 - sigma1 A_hat),
    theta_u_hat_dot = lambda2 (|E2| Lambda_u - sigma2 theta_u_hat).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.laws.modifications.base import Modification, RateContext


@dataclass(frozen=True)
class SigmaModification(Modification):
    """Leakage ``- lambda sigma theta_hat`` on both laws.

    Parameters
    ----------
    sigma1, sigma2 : float
        Leakage of A_hat and theta_u_hat, >= 0. The default sigma2 = 5 meets the proof's
        condition ``sigma2 >= 4 beta^2 max(1/K1, K1 + 1/(2 K2))`` at Table 1 (4.25).
    """

    sigma1: float = 0.1
    sigma2: float = 5.0

    name = "sigma"
    title = "sigma-modification"
    reference = "Ioannou & Sun, Robust Adaptive Control, 8.4.1"
    bound = "sigma"
    help = {"sigma1": "leakage of A_hat in the sigma/e modification (default 0.1)",
            "sigma2": "leakage of theta_u_hat in the sigma/e modification (default 5)"}

    def rates(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
              ) -> tuple[ca.SX, ca.SX]:
        s1, s2 = self.setting("sigma1", ctx), self.setting("sigma2", ctx)
        return (A_dot - ctx.lambda1 * s1 * ctx.A_hat,
                theta_dot - ctx.lambda2 * s2 * ctx.theta_u_hat)

    def stated_change(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
                      ) -> tuple[ca.SX, ca.SX]:
        # the leakage as Ioannou & Sun state it: -lambda sigma times the estimate
        return (-(self.setting("sigma1", ctx) * ctx.lambda1) * ctx.A_hat,
                -(self.setting("sigma2", ctx) * ctx.lambda2) * ctx.theta_u_hat)
