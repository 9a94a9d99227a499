"""The proved ultimate bounds of the robust modifications (issue 9, item 2) and their failures."""

from __future__ import annotations

import json

import pytest

import srwnn.symbolic.laws.adaptation as adaptation
from srwnn.symbolic.laws.modifications import modify_rates
from srwnn.symbolic.params import ControllerParams
from srwnn.verification.proofs import ultimate_bound as ub


@pytest.mark.parametrize("mod", ["none", "sigma", "e", "projection", "deadzone"])
def test_every_modification_passes_its_checks(mod):
    checks = ub.ultimate_bound_checks(ControllerParams(modification=mod), quick=True)
    assert checks and all(c.passed for c in checks), [c for c in checks if not c.passed]
    json.dumps([c.to_dict() for c in checks], allow_nan=False)


def test_sigma_and_projection_give_finite_bounds_the_others_none():
    for mod in ub.BOUNDED:
        r = ub.ultimate_bound(ControllerParams(modification=mod))
        assert r["proved"] and r["c"] > 0 and r["b"] > 0 and r["E1_max"] > 0
    for mod in ("none", "e", "deadzone"):
        r = ub.ultimate_bound(ControllerParams(modification=mod))
        assert not r["proved"] and r["c"] is None and r["counterexample"]["violation"] > 0


def test_sigma1_zero_is_not_a_bound():
    p = ControllerParams(modification="sigma", sigma1=0.0)
    r = ub.ultimate_bound(p)
    assert not r["proved"] and r["c"] is None
    assert r["counterexample"]["violation"] > 0
    final = ub.ultimate_bound_checks(p, quick=True)[-1]
    assert not final.passed and "conditions fail" in final.detail


def test_sigma2_below_the_condition_is_not_a_bound():
    r = ub.ultimate_bound(ControllerParams(modification="sigma", sigma2=0.5))
    assert not r["proved"]


@pytest.mark.parametrize("mod", ["sigma", "e"])
def test_a_flipped_modification_sign_fails_the_structure_step(mod, monkeypatch):
    def flipped(params, A_dot, th_dot, A_hat, th_hat, E2, **kw):
        Am, tm = modify_rates(params, A_dot, th_dot, A_hat, th_hat, E2, **kw)
        return 2 * A_dot - Am, 2 * th_dot - tm  # leakage with the wrong sign

    monkeypatch.setattr(adaptation, "modify_rates", flipped)
    p = ControllerParams(modification=mod, sigma1=0.123)  # a fresh cache key
    assert not ub.structure_check(p).passed
    assert not all(c.passed for c in ub.ultimate_bound_checks(p, quick=True))


def test_a_flipped_projection_fails_the_operator_step(monkeypatch):
    def flipped(params, A_dot, th_dot, A_hat, th_hat, E2, **kw):
        Am, tm = modify_rates(params, A_dot, th_dot, A_hat, th_hat, E2, **kw)
        return 2 * A_dot - Am, 2 * th_dot - tm

    monkeypatch.setattr(adaptation, "modify_rates", flipped)
    p = ControllerParams(modification="projection", weight_bound=9.0)
    assert not ub.rate_operator_check(p).passed


def test_the_algebra_steps_reject_a_wrong_claim():
    assert ub.sigma_identities(3) and ub.young_sigma()[0] and ub.young_projection()
    assert ub.projection_lemma() and ub.triangle_lemma() and ub.robust_term_steps()
    # a wrong Young constant is not a sum of squares
    ok, Y = ub.young_sigma()
    assert not ub._zero(Y / 2 - Y) and ok
    assert ub.final_identity("sigma") and ub.final_identity("projection")
