"""verification.checks: the derived-law and certificate checks fail on wrong designs."""

from __future__ import annotations

import casadi as ca
import pytest

import srwnn.verification.certificate as certificate
import srwnn.verification.checks as checks
from srwnn.symbolic.params import ControllerParams


def test_derived_law_check_passes_on_the_design() -> None:
    r = checks.derived_law_check(ControllerParams())
    assert r.passed, r.detail
    assert r.figure == "0/12 entries differ"


def _flipped(grad, E2, lam, *, lambda1, lambda2):
    return -lambda1 * grad * E2, lambda2 * ca.fabs(E2) * lam


def _signed_theta(grad, E2, lam, *, lambda1, lambda2):
    return lambda1 * grad * E2, lambda2 * E2 * lam  # E2 instead of |E2| in eq. (26)


@pytest.mark.parametrize(("law", "figure"), [(_flipped, "9/12"), (_signed_theta, "3/12")])
def test_derived_law_check_fails_when_the_product_law_is_wrong(
    monkeypatch: pytest.MonkeyPatch, law, figure: str,
) -> None:
    # the reference eqs. (25)-(26) replaced by a wrong law: the laws derived from V3 differ
    monkeypatch.setattr(checks, "paper_adaptation_laws", law)
    r = checks.derived_law_check(ControllerParams())
    assert not r.passed
    assert r.figure == f"{figure} entries differ"


def test_certificate_checks_fail_on_a_wrong_bound(monkeypatch: pytest.MonkeyPatch) -> None:
    """A V3_dot 'bound' that is positive everywhere certifies nothing."""
    def positive(params=None, *, gains=None):
        E1, E2, dh = ca.SX.sym("E1"), ca.SX.sym("E2"), ca.SX.sym("delta_u_hat")
        return ca.Function("wrong", [E1, E2, dh], [1 + E1**2 + E2**2 + dh**2])

    good = checks._certificate_checks(ControllerParams(), quick=True)
    assert [c.passed for c in good] == [True, True, True]
    monkeypatch.setattr(certificate, "vdot3_bound_function", positive)
    bad = checks._certificate_checks(ControllerParams(), quick=True)
    assert [c.passed for c in bad[:2]] == [False, False]


def test_all_passed_needs_at_least_one_check() -> None:
    assert not checks.all_passed([])
    ok = checks.CheckResult("a", True, "1", "d")
    assert checks.all_passed([ok])
    assert not checks.all_passed([ok, checks.CheckResult("b", False, "0", "d")])
