"""Attribution of the terms that can make V3_dot positive in a real run."""

from __future__ import annotations

import math

import pytest

from srwnn.symbolic.design import paper_design
from srwnn.verification.proofs.attribution import attribution, attribution_results

NAMES = [
    "boundary layer (beta > 0)",
    "alpha exceeding delta_u (Assumption 4 violated)",
    "rudder saturation",
    "sampling (T > 0)",
    "monotone growth of delta_u_hat",
]


def test_table1_names_every_term_with_evidence() -> None:
    terms = attribution(paper_design())
    assert [t.name for t in terms] == NAMES
    assert all(t.established for t in terms), [t.evidence for t in terms if not t.established]
    assert all(t.active for t in terms)
    assert "beta*delta_u_hat*Abs(E2)/(beta+Abs(E2))" in terms[0].enters_as.replace(" ", "")
    assert terms[3].figure == "9/9 A_tilde terms left"
    assert set(terms[0].to_dict()) == {"name", "active", "enters_as", "evidence",
                                       "established", "figure"}


def test_inactive_terms_for_beta_zero_and_no_limit() -> None:
    terms = attribution(paper_design(beta=0.0, delta_max=math.inf))
    by = {t.name: t for t in terms}
    assert not by["boundary layer (beta > 0)"].active
    assert not by["rudder saturation"].active
    assert by["sampling (T > 0)"].active
    assert all(t.established for t in terms)


def test_monotone_growth_proof_fails_for_a_signed_law() -> None:
    def signed(grad, E2, lam, *, lambda1, lambda2):
        return lambda1 * grad * E2, lambda2 * E2 * lam  # can decrease: not >= 0

    terms = attribution(paper_design(), adaptation=signed)
    growth = terms[-1]
    assert not growth.established
    assert growth.figure.startswith("0/3")


def test_the_registry_check_names_its_source_and_refuses_params() -> None:
    [r] = attribution_results(paper_design(), quick=True)
    assert r.passed and r.source == "srwnn.verification.proofs.attribution:attribution"
    with pytest.raises(ValueError, match="design must be a Design"):
        attribution(paper_design().params)
