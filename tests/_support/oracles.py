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


#: REMUS yaw-only coefficients typed from the reference sheet (I_zz - N_rdot = 8.33).
REMUS_F_LIN, REMUS_F_QUAD, REMUS_B = -2.0 * 1.54 / 8.33, -94.0 / 8.33, 6.15 * 1.54**2 / 8.33


def remus_F(r, f_lin=REMUS_F_LIN, f_quad=REMUS_F_QUAD):
    """REMUS yaw drift ``-0.370 r - 11.28 r|r|``."""
    return f_lin * r + f_quad * r * abs(r)


def python_loop_rollout(design, scenario, A0, step=None):
    """The sampled closed loop of ``design`` (a Design on the REMUS yaw plant, linear split)
    as a plain Python loop, sample by sample.

    The design's controller step Function (or ``step``), a NumPy RK4 of the REMUS plant with
    the rudder held, the reference differentiated by hand. Returns ``E1``, ``delta``, ``psi``
    arrays, the values at each sample time.
    """
    import math

    from srwnn.symbolic.controller import controller_step_function

    step = controller_step_function(design) if step is None else step
    params = design.params
    n_mem = design.approximator.n_mem

    def rhs(t, x, delta):
        d_r = x[1] * math.sin(5 * t) if scenario.disturbance else 0.0
        return np.array([x[1], remus_F(x[1]) + REMUS_B * delta + d_r])

    x = np.array([scenario.psi0, scenario.r0])
    A, mem, th = np.array(A0, float), np.zeros(n_mem), np.zeros(3)
    out = {"E1": [], "delta": [], "psi": []}
    h = params.T / scenario.substeps
    for i in range(scenario.n_samples(params.T)):
        t = i * params.T
        ref = paper_reference(t)
        delta, A, mem, th = (np.asarray(v).reshape(-1) for v in step(x, ref, A, mem, th))
        out["E1"].append(x[0] - ref[0])
        out["psi"].append(x[0])
        out["delta"].append(float(delta[0]))
        for k in range(scenario.substeps):
            s = t + k * h
            k1 = rhs(s, x, delta[0])
            k2 = rhs(s + h / 2, x + h / 2 * k1, delta[0])
            k3 = rhs(s + h / 2, x + h / 2 * k2, delta[0])
            k4 = rhs(s + h, x + h * k3, delta[0])
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return {k: np.asarray(v) for k, v in out.items()}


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
