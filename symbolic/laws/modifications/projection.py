"""Smooth projection (Lavretsky & Gibson; Lavretsky & Wise, Robust and Adaptive Control, 11.4).

``Proj(theta, y) = y - grad f grad f^T y f / ||grad f||^2`` when ``f(theta) > 0`` and
``y^T grad f > 0``, else ``y``, with ``f(theta) = ((1 + eps) ||theta - c||^2 - h^2) /
(eps h^2)`` (``f = 0`` on the ball of radius ``h / sqrt(1 + eps)``, ``f = 1`` on radius
``h``). It is applied to three convex sets whose product is the projection set: the ball
``||A_hat without the positive entries|| <= M_A`` (``weight_bound``), each entry the network
needs positive (the SRWNN's dilations ``d_jk``) in ``[d_min, M_A]`` (a 1-D ball, so it stays
positive) and each ``theta_u_hat_i`` in ``[-theta_u_max, theta_u_max]``. Each acts on its own
coordinates, so each set stays invariant.

:meth:`Projection.rates` is branch-free (``fmax``), which the CasADi C export takes as it is;
:meth:`Projection.stated_change` is the operator as Lavretsky & Gibson write it, with
``grad f`` by AD, so the two are independent statements of one operator.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.laws.modifications.base import Modification, RateContext

#: Width of the projection's boundary layer: f goes from 0 to 1 between radius
#: h / sqrt(1 + eps) and h. A stated choice (Lavretsky & Wise use a small positive eps).
PROJECTION_EPS = 0.1

#: Lower end of the entries kept positive: below the 0.1 of the SRWNN's initial draw
#: (networks/wavelet.py D_MIN), so a drawn A0 starts inside the projection set.
PROJECTION_D_MIN = 0.05

#: Guard of ||u||^2 in the projection's quotient. Where the quotient matters (f > 0)
#: ||u||^2 >= h^2 / (1 + eps) is far above it; elsewhere the numerator is 0. A normal float
#: (float's smallest normal is 1.2e-38): the 1e-300 it was rounds to 0 in single precision,
#: where the update at A_hat = 0 was then 0 / 0 and the C refused the step.
_FLOOR = 1e-30


def smooth_projection(theta: ca.SX, y: ca.SX, center: object, radius: object,
                      eps: float = PROJECTION_EPS) -> ca.SX:
    """``Proj(theta, y)`` for the ball ``||theta - c|| <= radius``, branch-free.

    ``y - max(f, 0) max(y^T u, 0) / ||u||^2 u`` with ``u = theta - c``: as ``grad f = 2 (1 +
    eps) u / (eps h^2)`` is parallel to ``u`` this is the operator exactly (written with ``u``
    it costs a third of the AD form in the generated C).
    """
    u = theta - center
    uu = ca.dot(u, u)
    f = (1 + eps) / (eps * radius**2) * uu - 1 / eps  # constants folded here, not in C
    return y - ca.fmax(f, 0) * ca.fmax(ca.dot(y, u), 0) / ca.fmax(uu, _FLOOR) * u


def interval_projection(theta: ca.SX, y: ca.SX, lower: object, upper: object,
                        eps: float = PROJECTION_EPS) -> ca.SX:
    """:func:`smooth_projection` on each entry for the interval ``[lower, upper]``.

    In one dimension ``grad f grad f^T / ||grad f||^2 = 1``, so the operator is
    ``y (1 - max(f, 0) [y u > 0])``, computed for all entries at once.
    """
    center, half = (lower + upper) / 2, (upper - lower) / 2
    u = theta - center
    f = (1 + eps) / (eps * half**2) * (u * u) - 1 / eps
    return y - y * ca.fmax(f, 0) * (y * u > 0)


def lavretsky_correction(theta: ca.SX, y: ca.SX, center: object, radius: object,
                         eps: float = PROJECTION_EPS) -> ca.SX:
    """``Proj(theta, y) - y`` as Lavretsky & Gibson state it, ``grad f`` by AD.

    ``- [f > 0] [y^T grad f > 0] grad f grad f^T y f / ||grad f||^2``, the quotient taken
    only where the condition holds (there ``||grad f|| > 0``: f > 0 puts theta off the
    centre), so the statement carries no numerical guard that an exact proof would have
    to argue away.
    """
    theta_s = ca.SX.sym("theta", theta.numel())
    c_s, h_s = ca.SX.sym("center"), ca.SX.sym("radius")  # symbols in a proof, or numbers
    u = theta_s - c_s
    f_s = ((1 + eps) * ca.dot(u, u) - h_s**2) / (eps * h_s**2)
    g_s = ca.gradient(f_s, theta_s)
    fg = ca.Function("convex_ball", [theta_s, c_s, h_s], [f_s, g_s])
    f, g = fg(theta, center, radius)
    gy = ca.dot(g, y)
    active = (f > 0) * (gy > 0)
    return ca.if_else(active, -g * gy * f / ca.dot(g, g), ca.SX.zeros(g.shape))


@dataclass(frozen=True)
class Projection(Modification):
    """The smooth projection onto the ball, the positive entries' intervals and the box.

    Parameters
    ----------
    weight_bound : float
        Projection radius M_A, > d_min = 0.05. The default 3 contains every initial SRWNN
        draw (``||A0 without d|| <= sqrt(7) = 2.65``, ``d_jk`` in [0.1, 1]).
    theta_u_max : float
        The box ``|theta_u_hat_i| <= theta_u_max``, > 0. The default 2 holds the assumed
        ``||theta_u*|| <= 1`` inside the inner box (1.91).
    """

    weight_bound: float = 3.0
    theta_u_max: float = 2.0

    name = "projection"
    title = "smooth projection"
    reference = "Lavretsky & Wise, Robust and Adaptive Control, 11.4"
    bound = "projection"
    help = {"weight_bound": "projection radius M_A on A_hat, d_jk kept in [0.05, M_A] "
                            "(default 3)",
            "theta_u_max": "projection box |theta_u_hat_i| <= X (default 2)"}
    positive_settings = ("weight_bound", "theta_u_max")
    lower_bounds = {"weight_bound": PROJECTION_D_MIN}

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.weight_bound <= PROJECTION_D_MIN:
            raise ValueError(f"weight_bound must exceed d_min = {PROJECTION_D_MIN}, got "
                             f"{self.weight_bound!r}")

    def _split(self, ctx: RateContext) -> tuple[list[int], list[int]]:
        n = ctx.A_hat.numel()
        return [i for i in range(n) if i not in ctx.positive], list(ctx.positive)

    def rates(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
              ) -> tuple[ca.SX, ca.SX]:
        M, tmax = self.setting("weight_bound", ctx), self.setting("theta_u_max", ctx)
        rest, pos = self._split(ctx)
        out: list[ca.SX] = [ca.SX(0)] * ctx.A_hat.numel()
        if rest:
            ball = smooth_projection(ctx.A_hat[rest], A_dot[rest], 0, M)
            for k, i in enumerate(rest):
                out[i] = ball[k]
        if pos:
            box = interval_projection(ctx.A_hat[pos], A_dot[pos], PROJECTION_D_MIN, M)
            for k, i in enumerate(pos):
                out[i] = box[k]
        return ca.vertcat(*out), interval_projection(ctx.theta_u_hat, theta_dot, -tmax, tmax)

    def stated_change(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
                      ) -> tuple[ca.SX, ca.SX]:
        M, tmax = self.setting("weight_bound", ctx), self.setting("theta_u_max", ctx)
        rest, pos = self._split(ctx)
        out: list[ca.SX] = [ca.SX(0)] * ctx.A_hat.numel()
        if rest:
            ball = lavretsky_correction(ctx.A_hat[rest], A_dot[rest], 0, M)
            for k, i in enumerate(rest):
                out[i] = ball[k]
        c, h = (PROJECTION_D_MIN + M) / 2, (M - PROJECTION_D_MIN) / 2
        for i in pos:  # each positive entry is its own 1-D ball
            out[i] = lavretsky_correction(ctx.A_hat[i], A_dot[i], c, h)
        theta = ca.vertcat(*[lavretsky_correction(ctx.theta_u_hat[i], theta_dot[i], 0, tmax)
                             for i in range(ctx.theta_u_hat.numel())])
        return ca.vertcat(*out), theta
