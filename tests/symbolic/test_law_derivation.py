"""Adaptation laws derived from V3 alone recover eqs. (25)-(26); other designs get theirs."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.controller import controller_rates_function
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.law_derivation import DerivationError, derive_adaptation_laws
from srwnn.symbolic.laws.error_dynamics import symbolic_gains, vdot3_bound_function
from srwnn.symbolic.laws.lyapunov import v2
from srwnn.verification.proofs.sympy_bridge import sx_to_sympy
from srwnn.verification.proofs.theorem1 import vanishes


def _args(f: ca.Function, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.normal(size=f.size_in(i)) for i in range(f.n_in())]


@pytest.mark.parametrize("n_wavelets", [1, 2])
@pytest.mark.parametrize("gradient", ["truncated", "recurrent"])
def test_derived_laws_equal_the_controllers(n_wavelets: int, gradient: str) -> None:
    p = paper_design(n_wavelets=n_wavelets, gradient=gradient)
    laws = derive_adaptation_laws(p).function()
    rates = controller_rates_function(p)
    args = _args(laws)
    a_dot, th_dot = laws(*args)
    out = rates(*args)
    np.testing.assert_allclose(np.asarray(a_dot), np.asarray(out[1]), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(np.asarray(th_dot), np.asarray(out[2]), rtol=1e-12, atol=1e-15)


def test_derived_laws_are_eqs_25_26_exactly() -> None:
    """Hand-written (25)-(26) as the oracle; sympy decides equality for every gain value."""
    g = symbolic_gains(("k1", "k2", "lambda1", "lambda2", "beta"))
    d = derive_adaptation_laws(paper_design(), gains=g)
    cl = d.closed
    E2 = cl.law.E2
    hand_A = g["lambda1"] * cl.domega_dA * E2  # eq. (25)
    hand_th = g["lambda2"] * ca.fabs(E2) * cl.law.Lambda_u  # eq. (26)
    s = cl.symbols
    syms = [s.x, s.ref, s.A_hat, s.mem, s.theta_u_hat, *g.values()]
    [diff_A, diff_th, e2] = sx_to_sympy(
        [d.A_hat_dot - hand_A, d.theta_u_hat_dot - hand_th, E2], syms
    )
    import sympy as sp

    E2s = sp.Symbol("E2", real=True)
    for expr in list(diff_A) + list(diff_th):
        assert vanishes(expr, E2s)


def test_residual_is_the_proved_bound() -> None:
    p = paper_design()
    d = derive_adaptation_laws(p)
    cl = d.closed
    syms, _ = cl.symbols.inputs()
    f = ca.Function("f", syms, [d.residual, cl.E1, cl.E2, cl.law.delta_u_hat])
    bound = vdot3_bound_function(p)
    for seed in range(4):
        r, E1, E2, dh = f(*_args(f, seed))
        assert float(r) == pytest.approx(float(bound(E1, E2, dh)), rel=1e-10, abs=1e-12)


def test_rbf_network_gets_its_own_law() -> None:
    x, mem, A = ca.SX.sym("x", 2), ca.SX.sym("mem", 0), ca.SX.sym("A", 4)
    y = A[0] * ca.exp(-((x[0] - A[1]) ** 2)) + A[2] * ca.exp(-((x[1] - A[3]) ** 2))
    net = ca.Function("rbf", [x, mem, A], [y, mem, ca.jacobian(y, A).T])
    design = paper_design().replace(approximator=net)
    p = design.params
    d = derive_adaptation_laws(design)
    cl = d.closed
    syms, _ = cl.symbols.inputs()
    f = ca.Function("f", syms, [d.A_hat_dot, cl.E2])
    args = _args(f, 3)
    a_dot, E2 = f(*args)
    x0, A0 = args[0].ravel(), args[2].ravel()
    grad = np.array([
        np.exp(-((x0[0] - A0[1]) ** 2)),
        A0[0] * np.exp(-((x0[0] - A0[1]) ** 2)) * 2 * (x0[0] - A0[1]),
        np.exp(-((x0[1] - A0[3]) ** 2)),
        A0[2] * np.exp(-((x0[1] - A0[3]) ** 2)) * 2 * (x0[1] - A0[3]),
    ])
    np.testing.assert_allclose(np.asarray(a_dot).ravel(), p.lambda1 * grad * float(E2),
                               rtol=1e-12)


def test_another_lyapunov_candidate() -> None:
    # weights Gamma = 3 lambda1 in the candidate: the law must carry 3 lambda1
    def weighted(E1, E2, At, tt, *, lambda1, lambda2):
        return v2(E1, E2) + ca.dot(At, At) / (6 * lambda1) + ca.dot(tt, tt) / (2 * lambda2)

    p = paper_design()
    d = derive_adaptation_laws(p.replace(lyapunov=weighted))  # the design's own candidate
    base = derive_adaptation_laws(p)
    args = _args(d.function(), 5)
    np.testing.assert_allclose(np.asarray(d.function()(*args)[0]),
                               3 * np.asarray(base.function()(*args)[0]), rtol=1e-12)
    given = derive_adaptation_laws(p, lyapunov=weighted)  # or one given for this derivation
    np.testing.assert_allclose(np.asarray(given.function()(*args)[0]),
                               np.asarray(d.function()(*args)[0]), rtol=1e-14)


def test_candidate_without_a_weight_error_term_has_no_law() -> None:
    def no_weights(E1, E2, At, tt, *, lambda1, lambda2):
        return v2(E1, E2) + ca.dot(tt, tt) / (2 * lambda2)

    with pytest.raises(DerivationError, match="A_tilde"):
        derive_adaptation_laws(paper_design(), lyapunov=no_weights)


def test_full_weighting_matrix_goes_through_the_linear_solve() -> None:
    # V = V2 + A~^T P A~ / 2 + ...: the law is P^{-1} dOmega_hat/dA_hat E2
    rng = np.random.default_rng(8)
    M = rng.normal(size=(9, 9))
    P = M @ M.T + 9 * np.eye(9)

    def weighted(E1, E2, At, tt, *, lambda1, lambda2):
        return v2(E1, E2) + 0.5 * ca.mtimes([At.T, ca.DM(P), At]) + ca.dot(tt, tt) / (
            2 * lambda2)

    p = paper_design()
    d = derive_adaptation_laws(p, lyapunov=weighted)
    base = derive_adaptation_laws(p)
    args = _args(d.function(), 9)
    grad_E2 = np.asarray(base.function()(*args)[0]).ravel() / p.params.lambda1
    got = np.asarray(d.function()(*args)[0]).ravel()
    np.testing.assert_allclose(got, np.linalg.solve(P, grad_E2), rtol=1e-9, atol=1e-14)


def test_law_that_needs_the_unknown_weights_is_refused() -> None:
    def quartic(E1, E2, At, tt, *, lambda1, lambda2):
        return v2(E1, E2) + ca.dot(At, At) ** 2 / 4 + ca.dot(tt, tt) / (2 * lambda2)

    with pytest.raises(DerivationError, match="unknown A"):
        derive_adaptation_laws(paper_design(), lyapunov=quartic)
