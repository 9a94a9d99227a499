"""Robust modifications of the adaptation laws (issue 9): a stated term on the derived laws.

The laws solved from V3 (:func:`srwnn.symbolic.laws.adaptation.design_adaptation`, eqs. 25-26 for
the SRWNN) are the input here, ``A_dot = lambda1 g E2`` and ``theta_dot = lambda2 |E2|
Lambda_u`` with ``g = dOmega_hat/dA_hat``; what this module adds is written in terms of
them, of ``A_hat``, ``theta_u_hat`` and ``E2``:

- ``sigma``: ``A_hat_dot = lambda1 (g E2 - sigma1 A_hat)``,
  ``theta_u_hat_dot = lambda2 (|E2| Lambda_u - sigma2 theta_u_hat)``
  (Ioannou & Sun, Robust Adaptive Control, 8.4.1);
- ``e``: ``A_hat_dot = lambda1 (g E2 - sigma1 |E2| A_hat)``,
  ``theta_u_hat_dot = lambda2 |E2| (Lambda_u - sigma2 theta_u_hat)`` (Narendra & Annaswamy);
- ``projection``: the smooth projection operator of Lavretsky & Gibson (Lavretsky & Wise,
  Robust and Adaptive Control, 11.4), ``Proj(theta, y) = y - grad f grad f^T y f /
  ||grad f||^2`` when ``f(theta) > 0`` and ``y^T grad f > 0``, else ``y``, with
  ``f(theta) = ((1 + eps) ||theta - c||^2 - h^2) / (eps h^2)`` (``f = 0`` on the ball of
  radius ``h / sqrt(1 + eps)``, ``f = 1`` on radius ``h``). It is applied to three convex
  sets whose product is the projection set: the ball ``||A_hat without d|| <= M_A``
  (``weight_bound``), each dilation ``d_jk`` in ``[d_min, M_A]`` (a 1-D ball, so d stays
  positive) and each ``theta_u_hat_i`` in ``[-theta_u_max, theta_u_max]``. Each acts on its
  own coordinates, so each set stays invariant;
- ``deadzone``: both rates multiplied by the continuous factor
  ``kappa(E2) = min(max(|E2| / e0 - 1, 0), 1)``: 0 for ``|E2| <= e0``, rising linearly to 1
  at ``|E2| = 2 e0`` (Lipschitz, so the flow stays well posed).

Everything is branch-free (``fmax``/``fmin``), so the CasADi C export takes it as it is.
"""

from __future__ import annotations

from collections.abc import Mapping

import casadi as ca

from srwnn.symbolic.params import MODIFICATIONS, PROJECTION_D_MIN, ControllerParams

#: Width of the projection's boundary layer: f goes from 0 to 1 between radius
#: h / sqrt(1 + eps) and h. A stated choice (Lavretsky & Wise use a small positive eps).
PROJECTION_EPS = 0.1

#: Guard of ||grad f||^2 in the projection's quotient. Where the quotient matters (f > 0)
#: ||grad f||^2 >= 4 (1 + eps) / (eps^2 h^2) is far above it; elsewhere the numerator is 0.
_GRAD_FLOOR = 1e-300


def tracking_errors(x: ca.SX, ref: ca.SX, k1: object, wrap: bool = False) -> ca.SX:
    """``E2 = x2 - s`` with ``s = -K1 E1 + psi_d_dot`` (eqs. 12-14), as the law forms it."""
    E1 = x[0] - ref[0]
    if wrap:
        E1 = ca.atan2(ca.sin(E1), ca.cos(E1))
    return x[1] - (-k1 * E1 + ref[1])


def convex_ball(theta: ca.SX, center: object, radius: object, eps: float = PROJECTION_EPS
                ) -> tuple[ca.SX, ca.SX]:
    """Lavretsky & Gibson's convex function of a ball and its gradient.

    Returns
    -------
    f, grad : casadi.SX
        ``f = ((1 + eps) ||theta - c||^2 - h^2) / (eps h^2)`` and ``df/dtheta`` (by AD).
    """
    u = theta - center
    f = ((1 + eps) * ca.dot(u, u) - radius**2) / (eps * radius**2)
    return f, ca.gradient(f, theta)


def smooth_projection(theta: ca.SX, y: ca.SX, center: object, radius: object,
                      eps: float = PROJECTION_EPS) -> ca.SX:
    """``Proj(theta, y)`` of Lavretsky & Gibson for the ball ``||theta - c|| <= radius``.

    Branch-free: ``y - max(f, 0) max(y^T u, 0) / ||u||^2 u`` with ``u = theta - c``. As
    ``grad f = 2 (1 + eps) u / (eps h^2)`` is parallel to ``u``, this is the operator's
    ``grad f grad f^T y f / ||grad f||^2`` exactly, and the correction vanishes unless
    ``f > 0`` and ``y^T grad f > 0`` (written with ``u`` it costs a third of the AD form in
    the generated C).
    """
    u = theta - center
    uu = ca.dot(u, u)
    f = (1 + eps) / (eps * radius**2) * uu - 1 / eps  # constants folded here, not in C
    return y - ca.fmax(f, 0) * ca.fmax(ca.dot(y, u), 0) / ca.fmax(uu, _GRAD_FLOOR) * u


def componentwise_projection(theta: ca.SX, y: ca.SX, lower: object, upper: object,
                             eps: float = PROJECTION_EPS) -> ca.SX:
    """:func:`smooth_projection` on each entry for the interval ``[lower, upper]``.

    In one dimension ``grad f grad f^T / ||grad f||^2 = 1``, so the operator is
    ``y (1 - max(f, 0) [y u > 0])``, computed for all entries at once.
    """
    center, half = (lower + upper) / 2, (upper - lower) / 2
    u = theta - center
    f = (1 + eps) / (eps * half**2) * (u * u) - 1 / eps
    return y - y * ca.fmax(f, 0) * (y * u > 0)


def dilation_indices(params: ControllerParams, n_A: int, is_srwnn: bool) -> list[int]:
    """Entries of A holding the dilations ``d_jk`` (none for a user approximator)."""
    if not is_srwnn:
        return []
    from srwnn.symbolic.networks.wavelet import ParameterLayout

    sl = ParameterLayout(2, params.n_wavelets).slices["d"]
    return list(range(n_A))[sl]


def project_weights(A_hat: ca.SX, rate: ca.SX, params: ControllerParams, d_index: list[int]
                    ) -> ca.SX:
    """The projected A_hat rate: ball on the non-dilation entries, interval on each d_jk."""
    n = A_hat.numel()
    rest = [i for i in range(n) if i not in d_index]
    out = [None] * n
    ball = smooth_projection(A_hat[rest], rate[rest], 0, params.weight_bound)
    for k, i in enumerate(rest):
        out[i] = ball[k]
    if d_index:
        box = componentwise_projection(A_hat[d_index], rate[d_index], PROJECTION_D_MIN,
                                       params.weight_bound)
        for k, i in enumerate(d_index):
            out[i] = box[k]
    return ca.vertcat(*out)


def deadzone_factor(E2: ca.SX, width: object) -> ca.SX:
    """``kappa = min(max(|E2| / e0 - 1, 0), 1)``: 0 inside the dead zone, 1 past ``2 e0``."""
    return ca.fmin(ca.fmax(ca.fabs(E2) / width - 1, 0), 1)


def modify_rates(
    params: ControllerParams,
    A_dot: ca.SX,
    theta_dot: ca.SX,
    A_hat: ca.SX,
    theta_u_hat: ca.SX,
    E2: ca.SX,
    *,
    gains: Mapping[str, object] | None = None,
    is_srwnn: bool = True,
) -> tuple[ca.SX, ca.SX]:
    """Apply ``params.modification`` to the derived rates (eqs. 25-26).

    Parameters
    ----------
    params : ControllerParams
        The modification and its settings.
    A_dot, theta_dot : casadi.SX
        The laws solved from V3: ``lambda1 g E2`` and ``lambda2 |E2| Lambda_u``.
    A_hat, theta_u_hat, E2 : casadi.SX
        Where they are evaluated.
    gains : mapping, optional
        ``lambda1``, ``lambda2``, ``sigma1``, ``sigma2`` overrides, possibly SX symbols (the
        proofs keep them free).
    is_srwnn : bool
        Whether ``A_hat`` is the SRWNN's (the projection then keeps ``d_jk >= d_min``).

    Returns
    -------
    A_hat_dot, theta_u_hat_dot : casadi.SX
    """
    mod = params.modification
    if mod not in MODIFICATIONS:
        raise ValueError(f"modification must be one of {MODIFICATIONS}, got {mod!r}")
    g = {n: getattr(params, n) for n in ("lambda1", "lambda2", "sigma1", "sigma2")}
    g.update({k: v for k, v in (gains or {}).items() if k in g})
    if mod == "none":
        return A_dot, theta_dot
    if mod == "sigma":  # leakage: - lambda sigma theta_hat
        return (A_dot - g["lambda1"] * g["sigma1"] * A_hat,
                theta_dot - g["lambda2"] * g["sigma2"] * theta_u_hat)
    if mod == "e":  # leakage scaled by |E2|
        a = ca.fabs(E2)
        return (A_dot - g["lambda1"] * g["sigma1"] * a * A_hat,
                theta_dot - g["lambda2"] * g["sigma2"] * a * theta_u_hat)
    if mod == "projection":
        d_index = dilation_indices(params, A_hat.numel(), is_srwnn)
        return (project_weights(A_hat, A_dot, params, d_index),
                componentwise_projection(theta_u_hat, theta_dot, -params.theta_u_max,
                                         params.theta_u_max))
    kappa = deadzone_factor(E2, params.deadzone)
    return kappa * A_dot, kappa * theta_dot
