"""Interval certificate of V3_dot < 0 outside the ultimate-bound set (issue 9, item 3)."""

from __future__ import annotations

import pytest

from srwnn.symbolic.params import ControllerParams
from srwnn.verification.certificates import bound as bc


@pytest.mark.parametrize("mod", ["sigma", "projection"])
def test_certified_outside_the_set(mod):
    cert = bc.certify_ultimate_bound(ControllerParams(modification=mod), max_evaluations=6000)
    assert cert.certified and cert.certified_fraction > 0.2
    assert cert.counterexample is None
    [check] = bc.certificate_checks(ControllerParams(modification=mod), quick=True)
    assert check.passed


def test_a_too_small_set_gives_a_counterexample():
    cert = bc.certify_ultimate_bound(ControllerParams(modification="sigma"), rho=1.0,
                                     max_evaluations=3000)
    assert not cert.certified
    ce = cert.counterexample
    assert ce is not None and ce["B"] >= 0


def test_identities_and_bad_boxes():
    assert bc.cauchy_schwarz_identity() and bc.completing_square_identity()
    with pytest.raises(ValueError, match="box"):
        bc.certify_ultimate_bound(ControllerParams(modification="sigma"), ((0, 1),))
    with pytest.raises(ValueError, match="modification"):
        bc.certify_ultimate_bound(ControllerParams(modification="e"))
    assert bc.certificate_checks(ControllerParams()) == []
