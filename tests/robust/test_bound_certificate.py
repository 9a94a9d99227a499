"""Interval certificate of V3_dot < 0 outside the ultimate-bound set (issue 9, item 3)."""

from __future__ import annotations

import pytest

from srwnn.symbolic.design import paper_design
from srwnn.verification.certificates import bound as bc


@pytest.mark.parametrize("mod", ["sigma", "projection"])
def test_certified_outside_the_set(mod):
    design = paper_design(modification=mod)
    cert = bc.certify_ultimate_bound(design, max_evaluations=6000)
    assert cert.certified and cert.certified_fraction > 0.2
    assert cert.counterexample is None
    [check] = bc.certificate_checks(design, quick=True)
    assert check.passed
    assert check.source == "srwnn.verification.certificates.bound:certify_ultimate_bound"


def test_a_too_small_set_gives_a_counterexample():
    cert = bc.certify_ultimate_bound(paper_design(modification="sigma"), rho=1.0,
                                     max_evaluations=3000)
    assert not cert.certified
    ce = cert.counterexample
    assert ce is not None and ce["B"] >= 0


def test_identities_and_bad_boxes():
    assert bc.cauchy_schwarz_identity() and bc.completing_square_identity()
    with pytest.raises(ValueError, match="box"):
        bc.certify_ultimate_bound(paper_design(modification="sigma"), ((0, 1),))
    with pytest.raises(ValueError, match="modification"):
        bc.certify_ultimate_bound(paper_design(modification="e"))
    with pytest.raises(ValueError, match="no proved bound for modification 'deadzone'"):
        bc.certify_ultimate_bound(paper_design(modification="deadzone"))
    assert bc.certificate_checks(paper_design()) == []
    assert bc.certificate_checks(paper_design(modification="deadzone")) == []


def test_no_certificate_without_a_bound():
    with pytest.raises(ValueError, match="no proved ultimate bound"):
        bc.certify_ultimate_bound(paper_design(modification="sigma", sigma1=0.0))
