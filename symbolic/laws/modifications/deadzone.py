"""A continuous dead zone on |E2| (Peterson & Narendra; Ioannou & Sun 8.4.4): no adaptation
for small errors.

Both rates are multiplied by ``kappa(E2) = min(max(|E2| / e0 - 1, 0), 1)``: 0 for ``|E2| <=
e0``, rising linearly to 1 at ``|E2| = 2 e0`` (Lipschitz, so the flow stays well posed).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.laws.modifications.base import Modification, RateContext


def deadzone_factor(E2: ca.SX, width: object) -> ca.SX:
    """``kappa = min(max(|E2| / e0 - 1, 0), 1)``: 0 inside the dead zone, 1 past ``2 e0``."""
    return ca.fmin(ca.fmax(ca.fabs(E2) / width - 1, 0), 1)


@dataclass(frozen=True)
class DeadZone(Modification):
    """Both laws scaled by :func:`deadzone_factor`.

    Parameters
    ----------
    deadzone : float
        Width e0 on ``|E2|`` (rad/s), > 0.
    """

    deadzone: float = 0.01

    name = "deadzone"
    title = "continuous dead zone"
    reference = "Ioannou & Sun, Robust Adaptive Control, 8.4.4"
    help = {"deadzone": "dead-zone width e0 on |E2| in rad/s (default 0.01)"}
    positive_settings = ("deadzone",)

    def rates(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
              ) -> tuple[ca.SX, ca.SX]:
        kappa = deadzone_factor(ctx.E2, self.setting("deadzone", ctx))
        return kappa * A_dot, kappa * theta_dot

    def stated_change(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
                      ) -> tuple[ca.SX, ca.SX]:
        e0 = self.setting("deadzone", ctx)
        # (kappa - 1) y, with kappa piecewise: 0 below e0, (|E2| - e0)/e0 up to 2 e0, 1 above
        a = ca.fabs(ctx.E2)
        kappa = ca.if_else(a <= e0, 0, ca.if_else(a >= 2 * e0, 1, (a - e0) / e0))
        return (kappa - 1) * A_dot, (kappa - 1) * theta_dot
