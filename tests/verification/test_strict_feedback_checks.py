"""The strict-feedback law's checks pass for the right design and fail for a wrong one: a
virtual-control derivative with a term missing, a flipped weight law (issue 18 item 3)."""

from __future__ import annotations

import pytest

import srwnn
from srwnn.symbolic.plants.strict_feedback import chain_plant
from srwnn.verification.checks import registry, run_checks
from srwnn.verification.proofs.strict_feedback import (
    bound_check,
    identity_check,
    proof_chain_design,
    wrong_derivatives,
)
from srwnn.verification.trajectory.strict_feedback import sf_check_decrease


@pytest.mark.parametrize("n", [2, 3])
def test_identity_and_bound_proved(n) -> None:
    d = proof_chain_design(n)
    for r in (identity_check(d), identity_check(d, beta_zero=True), bound_check(d)):
        assert r.passed, r.detail


@pytest.mark.parametrize("name", sorted(wrong_derivatives()))
def test_wrong_derivative_fails_the_identity(name) -> None:
    d = proof_chain_design(3, steps=(2, 3))
    r = identity_check(d, derivative=wrong_derivatives()[name])
    assert not r.passed and "refuted" in r.detail


def test_flipped_law_fails_the_identity() -> None:
    def flipped(step, grad, z, lam, *, lambda1, lambda2):
        return -lambda1 * grad * z, lambda2 * abs(z) * lam

    assert not identity_check(proof_chain_design(2), adaptation=flipped).passed


def test_dsc_identity_has_the_stated_filter_term() -> None:
    d = proof_chain_design(3, derivatives="dsc")
    assert identity_check(d).passed and bound_check(d).passed


def _design(n: int) -> srwnn.Design:
    return srwnn.backstepping_design(
        chain_plant(n, x0=[0.3] + [0.0] * (n - 1)), [1.0] * n,
        {i: srwnn.srwnn_approximator(1, n_inputs=i) for i in range(2, n + 1)},
        params=srwnn.ControllerParams(lambda1=0.5, lambda2=0.5))


def test_trajectory_check_passes_and_fails_on_a_wrong_derivative() -> None:
    d = _design(3)
    assert sf_check_decrease(d, horizon=1.0).passed
    wrong = sf_check_decrease(d, horizon=1.0,
                              derivative=wrong_derivatives()["dropped_rates"])
    assert not wrong.passed


def test_registry_scopes_by_law() -> None:
    d = _design(2)
    quick = [c for c in registry() if c.name.startswith(("V_n identity rejects",
                                                         "sampled update", "Theorem 1"))]
    res = run_checks(d, quick=True, checks=quick)
    assert res and all(r.passed for r in res)
    assert any("law is 'strict-feedback'" in why for _, why in res.skipped)
    paper = run_checks(srwnn.paper_design(), quick=True,
                       checks=[c for c in registry() if c.name.startswith("V_n identity")])
    assert not list(paper) and "law is 'backstepping'" in paper.skipped[0][1]
