"""Independent NumPy oracles of the paper's equations, for tests only.

These are hand-written on purpose: the product derives everything with CasADi, and the tests
compare it against formulas typed from the paper.
"""

from __future__ import annotations

import numpy as np


def numpy_srwnn(x, mem, a, m, d, theta, w):
    """Eqs. (6)-(8): return ``(y, phi)``; ``m, d, theta, mem`` are ``(N_w, N_i)`` arrays."""
    x = np.asarray(x, float)
    u = x[None, :] + theta * mem  # eq. (7)
    z = (u - m) / d  # eq. (6)
    phi = -z * np.exp(-0.5 * z**2)
    Phi = np.prod(phi, axis=1)
    return float(w @ Phi + a @ x), phi  # eq. (8)


def remus_F(r, f_lin=-0.36975, f_quad=-11.2845):
    """REMUS yaw drift typed from the reference file: ``-0.370 r - 11.28 r|r|``."""
    return f_lin * r + f_quad * r * abs(r)


def paper_reference(t):
    """``psi_d`` and its two derivatives differentiated by hand."""
    return np.array([
        np.sin(0.7 * t) + 2 * np.cos(0.3 * t),
        0.7 * np.cos(0.7 * t) - 0.6 * np.sin(0.3 * t),
        -0.49 * np.sin(0.7 * t) - 0.18 * np.cos(0.3 * t),
    ])


def eq24(x, ref, omega_hat, theta_u, *, k1, k2, beta, f_bar, b_bar):
    """Eq. (24) with the nominal F_bar(r), B_bar and psi_d_ddot, typed by hand."""
    E1 = x[0] - ref[0]
    E1_dot = x[1] - ref[1]
    E2 = x[1] - (-k1 * E1 + ref[1])
    du = theta_u[0] + theta_u[1] * abs(x[0]) + theta_u[2] * abs(x[1])
    robust = du * (np.sign(E2) if beta == 0 else E2 / (abs(E2) + beta))
    return (-f_bar(x[1]) - omega_hat - robust - k1 * E1_dot + ref[2] - k2 * E2 - E1) / b_bar
