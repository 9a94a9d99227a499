"""verification.checks: one result type, the registry, and checks that fail on wrong designs."""

from __future__ import annotations

import json
import math

import casadi as ca
import pytest

import srwnn.verification.certificates.region as certificate
import srwnn.verification.design_checks as design_checks
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.params import ControllerParams
from srwnn.verification.checks import CheckList, CheckResult, all_passed, registry, run_checks


def test_derived_law_check_passes_on_the_design() -> None:
    r = design_checks.derived_law_check(ControllerParams())
    assert r.passed, r.detail
    assert r.figure == 0.0
    assert r.detail.startswith("0/12 entries differ")


def _flipped(grad, E2, lam, *, lambda1, lambda2):
    return -lambda1 * grad * E2, lambda2 * ca.fabs(E2) * lam


def _signed_theta(grad, E2, lam, *, lambda1, lambda2):
    return lambda1 * grad * E2, lambda2 * E2 * lam  # E2 instead of |E2| in eq. (26)


@pytest.mark.parametrize(("law", "figure"), [(_flipped, 9), (_signed_theta, 3)])
def test_derived_law_check_fails_when_the_product_law_is_wrong(
    monkeypatch: pytest.MonkeyPatch, law, figure: int,
) -> None:
    # the reference eqs. (25)-(26) replaced by a wrong law: the laws derived from V3 differ
    monkeypatch.setattr(design_checks, "paper_adaptation_laws", law)
    r = design_checks.derived_law_check(ControllerParams())
    assert not r.passed
    assert r.figure == figure
    assert r.detail.startswith(f"{figure}/12 entries differ")


def test_certificate_checks_fail_on_a_wrong_bound(monkeypatch: pytest.MonkeyPatch) -> None:
    """A V3_dot 'bound' that is positive everywhere certifies nothing."""
    def positive(params=None, *, gains=None):
        E1, E2, dh = ca.SX.sym("E1"), ca.SX.sym("E2"), ca.SX.sym("delta_u_hat")
        return ca.Function("wrong", [E1, E2, dh], [1 + E1**2 + E2**2 + dh**2])

    good = design_checks.certificate_results(paper_design(), quick=True)
    assert [c.passed for c in good] == [True, True, True]
    assert 0 < good[0].figure < 1 and good[1].figure == 1.0
    monkeypatch.setattr(certificate, "vdot3_bound_function", positive)
    bad = design_checks.certificate_results(paper_design(), quick=True)
    assert [c.passed for c in bad[:2]] == [False, False]


def test_all_passed_needs_at_least_one_check() -> None:
    assert not all_passed([])
    ok = CheckResult("a", True, 1, "d", "m:f")
    assert all_passed([ok])
    assert not all_passed([ok, CheckResult("b", False, 0, "d", "m:f")])


def test_check_result_is_strict_json() -> None:
    r = CheckResult("a", True, math.nan, "d", "m:f")
    assert json.loads(json.dumps(r.to_dict(), allow_nan=False))["figure"] is None
    assert r.figure_text() == "—"
    assert CheckResult("b", True, None, "d", "m:f").figure_text() == "—"
    assert CheckResult("c", True, 3, "d", "m:f").figure_text() == "3"
    assert set(r.to_dict()) == {"name", "passed", "figure", "detail", "source"}
    with pytest.raises(ValueError, match="figure"):
        CheckResult("d", True, "1/9", "d", "m:f")


def test_sampled_update_check_fails_when_T_is_ignored(monkeypatch: pytest.MonkeyPatch) -> None:
    """A step that always advances by the default 0.1 s fails at T = 0.05 and 0.2 s."""
    import srwnn.symbolic.controller as controller

    good = design_checks.sampled_update_results(paper_design(), quick=True)
    assert [r.passed for r in good] == [True, True]
    assert all(r.figure <= 1e-12 for r in good)
    monkeypatch.setattr(controller, "sampled_update", lambda v, rate, T: v + 0.1 * rate)
    bad = design_checks.sampled_update_results(paper_design(), quick=True)
    assert [r.passed for r in bad] == [False, False]
    assert all(r.figure > 1e-6 for r in bad)


def test_a_failing_cancellation_says_how_many_and_which() -> None:
    from srwnn.verification.proofs.theorem1 import adaptation_hooks

    res = design_checks.cancellation_check(
        paper_design(), adaptation=adaptation_hooks()["dropped_component"])
    assert not res.passed and res.value == 1.0
    assert "(those of a_1)" in res.detail


def test_registry_decides_what_applies_and_lists_the_rest() -> None:
    names = [c.name for c in registry()]
    assert len(names) == len(set(names))
    # a crash inside one check is a failed result, the others still run
    from srwnn.verification import checks

    boom = checks.Check("boom", lambda d: True, lambda d, q: 1 / 0)
    skip = checks.Check("never", lambda d: False, lambda d, q: [], "because")
    orig = checks.registry
    try:
        checks.registry = lambda: [boom, skip]
        out = run_checks(paper_design())
    finally:
        checks.registry = orig
    assert isinstance(out, CheckList)
    assert [r.passed for r in out] == [False]
    assert "ZeroDivisionError" in out[0].detail
    assert out.skipped == [("never", "because")]


def test_run_checks_refuses_a_wrong_design_type() -> None:
    with pytest.raises(ValueError, match="design"):
        run_checks("paper")


def test_trajectory_checks_can_be_left_to_the_caller() -> None:
    from srwnn.verification import checks

    traj = [c for c in registry() if c.trajectory]
    assert len(traj) == 2
    fake = [checks.Check("t", lambda d: True, lambda d, q: 1 / 0, trajectory=True)]
    orig = checks.registry
    try:
        checks.registry = lambda: fake
        out = run_checks(paper_design(), trajectory=False)
    finally:
        checks.registry = orig
    assert list(out) == [] and out.skipped == [("t", "not requested (trajectory=False)")]
