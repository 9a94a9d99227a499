# %%
"""Derive the adaptation laws for your own approximator, from the Lyapunov function alone.

srwnn builds the closed-loop error dynamics around any network with the signature
``(x, mem, A) -> (y, mem_next, dy_dA)``, differentiates V3 (eq. 27) along them with the
weight rates left unknown, and solves for the rates that cancel every parameter-error term.
Here: a two-centre RBF network instead of the SRWNN.

Run: python examples/derive_laws_for_your_network.py
"""

import casadi as ca
import numpy as np

import srwnn

# %%
# An RBF net on x = (psi, r): y = a1 exp(-(psi - c1)^2) + a2 exp(-(r - c2)^2), no memory.
x, mem, A = ca.SX.sym("x", 2), ca.SX.sym("mem", 0), ca.SX.sym("A", 4)
y = A[0] * ca.exp(-((x[0] - A[1]) ** 2)) + A[2] * ca.exp(-((x[1] - A[3]) ** 2))
rbf = ca.Function("rbf", [x, mem, A], [y, mem, ca.jacobian(y, A).T])

params = srwnn.ControllerParams()
laws = srwnn.derive_adaptation_laws(params, approximator=rbf)

# %%
# Read the laws as sympy expressions (exact translation of the CasADi graph).
import sympy as sp  # noqa: E402

from srwnn.verification.proofs.sympy_bridge import function_to_sympy  # noqa: E402

a_dot_sym, th_dot_sym = function_to_sympy(laws.function())
print("A_hat_dot       =", [sp.simplify(e) for e in a_dot_sym])
print("theta_u_hat_dot =", [sp.simplify(e) for e in th_dot_sym])

# %%
# The derived law is lambda1 * dy/dA * E2 (eq. 25 for this network): check at one point.
f = laws.function()
xv, ref, Av = np.array([0.3, -0.2]), np.array([0.1, 0.5, 0.0]), np.array([0.5, 0.1, -0.4, 0.2])
a_dot, th_dot = f(xv, ref, Av, np.zeros(0), np.zeros(3))
E2 = xv[1] + params.k1 * (xv[0] - ref[0]) - ref[1]
grad = np.asarray(rbf(xv, np.zeros(0), Av)[2]).ravel()
np.testing.assert_allclose(np.asarray(a_dot).ravel(), params.lambda1 * grad * E2, rtol=1e-12)
print("derived law equals lambda1 * dy/dA * E2 at a test point")
