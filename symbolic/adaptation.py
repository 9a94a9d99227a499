"""The adaptation laws of Theorem 1, eqs. (25)-(26), continuous and sampled.

These are the laws as the design uses them. That they are the ones V3 asks for is derived, not
assumed, by :mod:`srwnn.verification` from the Lyapunov function (eq. 27).
"""

from __future__ import annotations

import casadi as ca


def adaptation_rates(
    domega_dA: ca.SX, E2: ca.SX, Lambda_u: ca.SX, *, lambda1: object, lambda2: object
) -> tuple[ca.SX, ca.SX]:
    """Right-hand sides of the adaptation laws.

    Parameters
    ----------
    domega_dA : casadi.SX
        Gradient ``dOmega_hat/dA_hat`` (column).
    E2 : casadi.SX
        Second backstepping error.
    Lambda_u : casadi.SX
        Regressor ``[1, |x1|, |x2|]``.
    lambda1, lambda2 : float or casadi.SX
        Adaptation gains.

    Returns
    -------
    A_dot : casadi.SX
        ``lambda1 dOmega_hat/dA_hat E2``, eq. (25).
    theta_u_dot : casadi.SX
        ``lambda2 |E2| Lambda_u``, eq. (26).
    """
    A_dot = lambda1 * domega_dA * E2  # eq. (25)
    theta_u_dot = lambda2 * ca.fabs(E2) * Lambda_u  # eq. (26)
    return A_dot, theta_u_dot


def sampled_update(value: ca.SX, rate: ca.SX, T: float) -> ca.SX:
    """One explicit-Euler step of an adaptation law over the sampling period ``T``."""
    return value + T * rate
