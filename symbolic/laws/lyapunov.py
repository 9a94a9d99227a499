"""Lyapunov candidates of the proof of Theorem 1: eqs. (15), (18) and (27)."""

from __future__ import annotations

import casadi as ca


def v1(E1: ca.SX) -> ca.SX:
    """``V1 = E1^2 / 2``, eq. (15)."""
    return 0.5 * ca.dot(E1, E1)


def v2(E1: ca.SX, E2: ca.SX) -> ca.SX:
    """``V2 = V1 + E2^2 / 2``, eq. (18)."""
    return v1(E1) + 0.5 * ca.dot(E2, E2)


def v3(
    E1: ca.SX,
    E2: ca.SX,
    A_tilde: ca.SX,
    theta_u_tilde: ca.SX,
    *,
    lambda1: object,
    lambda2: object,
) -> ca.SX:
    """``V3 = V2 + A~^T A~ / (2 lambda1) + theta~^T theta~ / (2 lambda2)``, eq. (27).

    With scalar gains the trace in eq. (27) is the plain inner product.

    Parameters
    ----------
    E1, E2 : casadi.SX
        Backstepping errors.
    A_tilde : casadi.SX
        ``A* - A_hat``.
    theta_u_tilde : casadi.SX
        ``theta_u_hat - theta_u*``.
    lambda1, lambda2 : float or casadi.SX
        Adaptation gains (> 0).
    """
    return (
        v2(E1, E2)
        + ca.dot(A_tilde, A_tilde) / (2 * lambda1)
        + ca.dot(theta_u_tilde, theta_u_tilde) / (2 * lambda2)
    )


def vn(E: ca.SX, A_tilde: ca.SX, theta_u_tilde: ca.SX, *, lambda1: object,
       lambda2: object) -> ca.SX:
    """``V_n = sum E_i^2 / 2 + A~^T A~ / (2 lambda1) + theta~^T theta~ / (2 lambda2)``.

    The order-n strict-feedback law's candidate (issue 18): eq. (27) with the n errors
    ``E = [z_1, ..., z_n]`` and every step's weight errors stacked. For n = 2 it is V3.
    """
    return (0.5 * ca.dot(E, E) + ca.dot(A_tilde, A_tilde) / (2 * lambda1)
            + ca.dot(theta_u_tilde, theta_u_tilde) / (2 * lambda2))
