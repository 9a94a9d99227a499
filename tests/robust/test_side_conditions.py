"""The sigma bound's side conditions, proved against step 7's identity (issue 20, hole 1)."""

from __future__ import annotations

import pytest

import srwnn.verification.proofs.side_conditions as side
import srwnn.verification.proofs.ultimate_bound as ub
from srwnn.symbolic.design import paper_design


def _dropped_term(k1, k2, l1, l2, s1, s2, beta, *, max_=max, min_=min):
    # the planted bug of issue 20: q = max(1/k1, k1) instead of max(1/k1, k1 + 1/(2 k2))
    return min_(k1, k2, l1 * s1, l2 * s2), 4 * beta**2 * max_(1 / k1, k1)


def test_the_typed_conditions_are_the_identitys() -> None:
    ok, why = side.side_conditions_hold()
    assert ok, why
    need = side.identity_conditions()
    assert not need["unsigned"]


def test_a_dropped_term_in_q_fails(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(side, "sigma_conditions", _dropped_term)
    ok, why = side.side_conditions_hold()
    assert not ok and "differ" in why, why


def test_the_bound_checks_of_verify_fail_on_it(monkeypatch: pytest.MonkeyPatch) -> None:
    design = paper_design(modification="sigma")
    ub.proof_steps.cache_clear()
    names = {r.name: r.passed for r in ub.proof_steps(design, (design,))}
    assert names["ultimate bound: side conditions = step 7's coefficients (sigma)"]
    monkeypatch.setattr(side, "sigma_conditions", _dropped_term)
    ub.proof_steps.cache_clear()
    bad = [r for r in ub.ultimate_bound_checks(design, quick=True) if not r.passed]
    ub.proof_steps.cache_clear()
    assert {r.name for r in bad} == {
        "ultimate bound: side conditions = step 7's coefficients (sigma)",
        "ultimate bound proved (sigma)"}  # a failed step: the bound is not proved
