"""Exact sympy proofs of what Theorem 1 gives, and their failure on wrong designs."""

from __future__ import annotations

import casadi as ca
import pytest
import sympy as sp

from srwnn.symbolic.design import paper_design
from srwnn.symbolic.networks.wavelet import srwnn_function
from srwnn.verification.proofs.cancellation import (
    adaptation_hooks,
    cancellation_check,
    paper_adaptation_laws,
)
from srwnn.verification.proofs.sympy_loop import vanishes
from srwnn.verification.proofs.theorem1 import alpha_lemma, bound_proofs, theorem1_verdict

PAPER = paper_design()


@pytest.mark.parametrize("n_wavelets", [1, 2])
@pytest.mark.parametrize("gradient", ["truncated", "recurrent"])
@pytest.mark.parametrize("beta", [0.7, 0.0])
def test_cancellation_proof_passes(n_wavelets: int, gradient: str, beta: float) -> None:
    r = cancellation_check(paper_design(n_wavelets=n_wavelets, gradient=gradient, beta=beta))
    assert r.passed, r.detail
    assert r.figure == 0 and r.detail.startswith("0/")
    assert r.data["closed_form"] and r.data["casadi_agrees"]
    assert r.source == "srwnn.verification.proofs.cancellation:cancellation_check"


def test_cancellation_proof_covers_the_exact_split() -> None:
    # F_bar = F contains r|r|: the translator's Abs must cancel with the law's
    assert cancellation_check(paper_design("exact")).passed


# Wrong designs written here, independently of the product's own mutants.
def _flipped(grad, E2, lam, *, lambda1, lambda2):
    return -lambda1 * grad * E2, lambda2 * ca.fabs(E2) * lam


def _doubled(grad, E2, lam, *, lambda1, lambda2):
    return 2 * lambda1 * grad * E2, lambda2 * ca.fabs(E2) * lam


def _dropped(grad, E2, lam, *, lambda1, lambda2):
    g = ca.vertcat(grad[:3], 0, grad[4:])  # the m_12 component
    return lambda1 * g * E2, lambda2 * ca.fabs(E2) * lam


@pytest.mark.parametrize(
    ("hook", "left"), [(_flipped, 9), (_doubled, 9), (_dropped, 1)],
    ids=["flipped_sign", "double_lambda1", "dropped_component"],
)
def test_cancellation_check_fails_on_wrong_designs(hook, left: int) -> None:
    r = cancellation_check(PAPER, adaptation=hook)
    assert not r.passed
    assert r.figure == left and r.detail.startswith(f"{left}/9 A_tilde terms left")
    assert "not identically 0" in r.detail


def test_product_mutants_are_rejected_too() -> None:
    for name, hook in adaptation_hooks().items():
        assert not cancellation_check(PAPER, adaptation=hook).passed, name


def test_wrong_theta_law_breaks_the_closed_form() -> None:
    def wrong_theta(grad, E2, lam, *, lambda1, lambda2):
        return lambda1 * grad * E2, lambda2 * E2 * lam  # E2 instead of |E2|

    r = cancellation_check(PAPER, adaptation=wrong_theta)
    assert not r.passed
    assert r.figure == 0 and not r.data["closed_form"]
    assert "closed form does not hold" in r.detail


def test_user_approximator_rbf() -> None:
    # a plain RBF net with no memory: y = sum_i w_i exp(-|x - c_i|^2)
    x, mem, A = ca.SX.sym("x", 2), ca.SX.sym("mem", 1), ca.SX.sym("A", 6)
    y = sum(A[2 * i] * ca.exp(-((x[0] - A[2 * i + 1]) ** 2) - x[1] ** 2) for i in range(3))
    net = ca.Function("rbf", [x, mem, A], [y, mem, ca.jacobian(y, A).T])
    design = PAPER.replace(approximator=net)
    assert cancellation_check(design).passed
    assert not cancellation_check(design, adaptation=_flipped).passed


def test_srwnn_function_as_approximator() -> None:
    assert cancellation_check(PAPER.replace(approximator=srwnn_function(2, 1))).passed


def test_alpha_lemma_and_bounds() -> None:
    assert alpha_lemma().passed
    results = bound_proofs(PAPER)
    assert [r.passed for r in results] == [True, True, True], [r.detail for r in results]


def test_vanishes_can_fail() -> None:
    E2 = sp.Symbol("E2", real=True)
    b = sp.Symbol("b", positive=True)
    assert vanishes(E2 * sp.sign(E2) - sp.Abs(E2), E2)
    assert vanishes(E2**2 / (sp.Abs(E2) + b) + b * sp.Abs(E2) / (sp.Abs(E2) + b) - sp.Abs(E2), E2)
    assert not vanishes(E2 * sp.sign(E2) + sp.Abs(E2), E2)
    assert not vanishes(E2**2 / (sp.Abs(E2) + b) - sp.Abs(E2), E2)


def test_theorem1_verdict() -> None:
    v = theorem1_verdict(PAPER)
    assert v["proved"] is True
    assert {"beta_zero", "beta_positive", "bound", "proved"} <= set(v)
    assert "uniform ultimate boundedness" in v["beta_positive"]
    assert r"\beta" in v["bound"]
    assert "0.7" in v["applies"]


def test_theorem1_verdict_does_not_claim_a_modified_law() -> None:
    """Theorem 1 is about eqs. (25)-(26): a sigma design gets no verdict of it."""
    v = theorem1_verdict(paper_design(modification="sigma"))
    assert v["proved"] is False and "sigma-modification" in v["applies"]


def test_theorem1_verdict_refuses_params() -> None:
    with pytest.raises(ValueError, match="design must be a Design"):
        theorem1_verdict(PAPER.params)


def test_bound_proofs_fail_on_a_wrong_bound(monkeypatch: pytest.MonkeyPatch) -> None:
    """Claiming Theorem 1's bound for beta > 0 (no boundary-layer term) must not prove."""
    import srwnn.verification.proofs.theorem1 as proofs

    def theorem_only(design, *, gains=None):
        E1, E2, dh = ca.SX.sym("E1"), ca.SX.sym("E2"), ca.SX.sym("delta_u_hat")
        free = [gains[n] for n in ("k1", "k2", "beta") if n in gains]
        expr = -gains["k1"] * E1**2 - gains["k2"] * E2**2 + 0 * dh
        return ca.Function("wrong", [E1, E2, dh, *free], [expr])

    monkeypatch.setattr(proofs, "vdot3_bound_function", theorem_only)
    results = proofs.bound_proofs(PAPER)
    by_name = {r.name.split(" (")[0]: r for r in results}
    assert not by_name["V3_dot bound"].passed
    assert not by_name["Theorem 1, beta > 0"].passed


def test_user_approximator_with_a_wrong_gradient_fails() -> None:
    """eq. (22) differentiates the user's network itself: eq. (25) run on a dy_dA output that
    is not the gradient (one component off by a factor 2) leaves that A_tilde term
    uncancelled. The law srwnn derives from V3 uses the true gradient and cancels."""
    x, mem, A = ca.SX.sym("x", 2), ca.SX.sym("mem", 1), ca.SX.sym("A", 4)
    y = A[0] * ca.exp(-((x[0] - A[1]) ** 2)) + A[2] * ca.exp(-((x[1] - A[3]) ** 2))
    grad = ca.jacobian(y, A).T
    wrong = ca.vertcat(grad[0], 2 * grad[1], grad[2:])
    design = PAPER.replace(approximator=ca.Function("rbf_wrong", [x, mem, A],
                                                    [y, mem, wrong]))
    r = cancellation_check(design, adaptation=paper_adaptation_laws)
    assert not r.passed
    assert r.figure == 1 and r.detail.startswith("1/4 A_tilde terms left")
    assert cancellation_check(design).passed  # the derived law


def test_bound_proofs_fail_on_a_flipped_law() -> None:
    """The bound identities are decided where A_tilde = 0; with a flipped eq. (25) that
    slice says nothing about V3_dot, and the proofs must say so instead of passing."""
    results = bound_proofs(PAPER, adaptation=_flipped)
    assert [r.passed for r in results] == [False, False, False]
    assert results[0].detail.startswith("A_tilde terms left: no bound")
