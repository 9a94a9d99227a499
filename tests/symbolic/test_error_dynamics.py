"""Closed-loop error dynamics and V3_dot by AD, against the paper's hand algebra (oracle)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.laws.closed_loop import closed_loop, vdot3_function
from srwnn.symbolic.laws.error_dynamics import symbolic_gains, vdot3_bound_function

DESIGNS = [
    paper_design(),
    paper_design(n_wavelets=2),
    paper_design(gradient="recurrent"),
    paper_design("exact", beta=0.0),
]


def _label(d: Design) -> str:
    net = d.approximator
    return f"{net.options['n_wavelets']}-{net.gradient}-{d.params.beta}"


def _random_args(f: ca.Function, rng: np.random.Generator) -> list[np.ndarray]:
    return [rng.normal(size=f.size_in(i)) for i in range(f.n_in())]


def _hand_vdot3(d: Design, cl, args) -> float:
    """V3_dot as the paper's proof writes it before the bound (eq. 28 with eq. 24 inserted)."""
    sig = ca.Function(
        "sig", cl.symbols.inputs()[0],
        [cl.E1, cl.E2, cl.domega_dA, cl.law.delta_u_hat, cl.law.Lambda_u],
    )(*args)
    E1, E2, grad, dh, lam = (np.asarray(a, dtype=float).ravel() for a in sig)
    E1, E2, dh = E1[0], E2[0], dh[0]
    A_tilde = args[5].ravel() - args[2].ravel()
    theta_tilde = args[4].ravel() - args[6].ravel()
    alpha = float(args[7].ravel()[0])
    p = d.params
    robust = dh * E2 / (abs(E2) + p.beta) if p.beta else dh * np.sign(E2)
    # eq. (28) keeps E2 A~^T grad - A~^T A_hat_dot / lambda1; with eq. (25) typed here it is
    # E2 A~^T grad - A~^T (lambda1 grad E2) / lambda1, written out so that the oracle holds
    # the terms whose cancellation the product must reproduce
    a_tilde_terms = E2 * A_tilde @ grad - A_tilde @ (p.lambda1 * grad * E2) / p.lambda1
    return (
        -p.k1 * E1**2 - p.k2 * E2**2 + E2 * alpha - E2 * robust + theta_tilde @ lam * abs(E2)
        + a_tilde_terms
    )


@pytest.mark.parametrize("d", DESIGNS, ids=_label)
def test_vdot3_matches_the_hand_algebra(d: Design) -> None:
    f = vdot3_function(d)
    cl = closed_loop(d)
    rng = np.random.default_rng(3)
    for _ in range(5):
        args = _random_args(f, rng)
        _, vdot = f(*args)
        assert float(vdot) == pytest.approx(_hand_vdot3(d, cl, args), rel=1e-10, abs=1e-12)


def test_vdot3_function_interface() -> None:
    f = vdot3_function(paper_design())
    assert f.name_in() == [
        "x", "ref", "A_hat", "mem", "theta_u_hat", "A_star", "theta_u_star", "alpha"
    ]
    assert f.name_out() == ["v3", "vdot3"]
    rec = vdot3_function(paper_design(gradient="recurrent"))
    assert rec.name_in()[-1] == "dmem_dA"


def test_error_rates_follow_the_backstepping_steps() -> None:
    # eq. (13) with v = x2: E1_dot = E2 - K1 E1; A*, theta* constant: A~_dot = -A_hat_dot
    d = paper_design()
    p = d.params
    cl = closed_loop(d)
    syms, _ = cl.symbols.inputs()
    f = ca.Function(
        "r", syms,
        [cl.E1_dot - (cl.E2 - p.k1 * cl.E1), cl.A_tilde_dot + cl.A_hat_dot,
         cl.theta_u_tilde_dot - cl.theta_u_hat_dot,
         cl.vdot2 - (cl.vdot1 + cl.E2 * cl.E2_dot)],
    )
    rng = np.random.default_rng(5)
    for out in f(*_random_args(f, rng)):
        assert np.max(np.abs(np.asarray(out))) < 1e-10


def test_flipped_adaptation_sign_leaves_an_A_tilde_term() -> None:
    """A wrong law must show up in V3_dot: the derived rate is not the hand one any more."""
    p = paper_design()

    def flipped(grad, E2, lam, *, lambda1, lambda2):
        return -lambda1 * grad * E2, lambda2 * ca.fabs(E2) * lam

    good = closed_loop(p)
    bad = closed_loop(p, adaptation=flipped)
    dA_good = ca.jacobian(good.vdot3, good.symbols.A_star)
    dA_bad = ca.jacobian(bad.vdot3, bad.symbols.A_star)
    rng = np.random.default_rng(7)
    fg = ca.Function("g", good.symbols.inputs()[0], [dA_good])
    fb = ca.Function("b", bad.symbols.inputs()[0], [dA_bad])
    args = _random_args(fg, rng)
    assert np.max(np.abs(np.asarray(fg(*args)))) < 1e-12
    assert np.max(np.abs(np.asarray(fb(*args)))) > 1e-6


def test_symbolic_gains_stay_free() -> None:
    g = symbolic_gains()
    cl = closed_loop(paper_design(), gains=g)
    free = {str(s) for s in ca.symvar(cl.vdot3)}
    assert {"k1", "k2", "lambda1", "lambda2", "beta"} <= free
    with pytest.raises(ValueError, match="gain name"):
        symbolic_gains(("k3",))


def test_bound_function() -> None:
    d = paper_design()
    p = d.params
    f = vdot3_bound_function(d)
    E1, E2, dh = 0.2, -0.3, 0.4
    expected = -p.k1 * E1**2 - p.k2 * E2**2 + dh * p.beta * abs(E2) / (abs(E2) + p.beta)
    assert float(f(E1, E2, dh)) == pytest.approx(expected, rel=1e-14)
    f0 = vdot3_bound_function(d.replace(beta=0.0))
    assert float(f0(E1, 0.0, dh)) == pytest.approx(-p.k1 * E1**2)


def test_bad_approximator_is_rejected() -> None:
    x, m, a = ca.SX.sym("x", 3), ca.SX.sym("m", 1), ca.SX.sym("a", 2)
    bad = ca.Function("bad", [x, m, a], [x[0] * a[0], m, a])
    with pytest.raises(ValueError, match="input x"):
        closed_loop(paper_design().replace(approximator=bad))
