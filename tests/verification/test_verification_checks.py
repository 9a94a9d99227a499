"""verification.checks: one result type, the registry's scopes, and checks that fail on wrong
designs."""

from __future__ import annotations

import json
import math

import casadi as ca
import pytest

import srwnn.verification.certificates.region as region
import srwnn.verification.proofs.derived_laws as derived_laws
from srwnn.symbolic.design import paper_design
from srwnn.verification.checks import (
    Check,
    CheckList,
    NoneOf,
    OneOf,
    Scope,
    all_passed,
    registry,
    run_checks,
)
from srwnn.verification.oracles.sampled_update import sampled_update_results
from srwnn.verification.proofs.cancellation import adaptation_hooks, cancellation_check
from srwnn.verification.result import CheckResult, source_of

PAPER = paper_design()


def test_derived_law_check_passes_on_the_design() -> None:
    r = derived_laws.derived_law_check(PAPER)
    assert r.passed, r.detail
    assert r.figure == 0.0
    assert r.detail.startswith("0/12 entries differ")
    assert r.source == "srwnn.verification.proofs.derived_laws:derived_law_check"


def _flipped(grad, E2, lam, *, lambda1, lambda2):
    return -lambda1 * grad * E2, lambda2 * ca.fabs(E2) * lam


def _signed_theta(grad, E2, lam, *, lambda1, lambda2):
    return lambda1 * grad * E2, lambda2 * E2 * lam  # E2 instead of |E2| in eq. (26)


@pytest.mark.parametrize(("law", "figure"), [(_flipped, 9), (_signed_theta, 3)])
def test_derived_law_check_fails_when_the_product_law_is_wrong(
    monkeypatch: pytest.MonkeyPatch, law, figure: int,
) -> None:
    # the reference eqs. (25)-(26) replaced by a wrong law: the laws derived from V3 differ
    monkeypatch.setattr(derived_laws, "paper_adaptation_laws", law)
    r = derived_laws.derived_law_check(PAPER)
    assert not r.passed
    assert r.figure == figure
    assert r.detail.startswith(f"{figure}/12 entries differ")


def test_certificate_checks_fail_on_a_wrong_bound(monkeypatch: pytest.MonkeyPatch) -> None:
    """A V3_dot 'bound' that is positive everywhere certifies nothing."""
    def positive(design, *, gains=None):
        E1, E2, dh = ca.SX.sym("E1"), ca.SX.sym("E2"), ca.SX.sym("delta_u_hat")
        return ca.Function("wrong", [E1, E2, dh], [1 + E1**2 + E2**2 + dh**2])

    good = region.region_results(PAPER, quick=True)
    assert [c.passed for c in good] == [True, True, True]
    assert 0 < good[0].figure < 1 and good[1].figure == 1.0
    monkeypatch.setattr(region, "vdot3_bound_function", positive)
    bad = region.region_results(PAPER, quick=True)
    assert [c.passed for c in bad[:2]] == [False, False]


def test_all_passed_needs_at_least_one_check() -> None:
    assert not all_passed([])
    ok = CheckResult("a", True, 1, "d", "m:f")
    assert all_passed([ok])
    assert not all_passed([ok, CheckResult("b", False, 0, "d", "m:f")])


def test_check_result_is_strict_json() -> None:
    r = CheckResult("a", True, math.nan, "d", "m:f", {"x": math.inf, "y": (1, 2.5)})
    out = json.loads(json.dumps(r.to_dict(), allow_nan=False))
    assert out["figure"] is None and out["data"] == {"x": None, "y": [1, 2.5]}
    # a non-finite figure is never a pass (issue 15 item 8: a NaN plant passed every check)
    assert not r.passed and "not a finite number" in r.detail
    assert not CheckResult("i", True, math.inf, "d", "m:f").passed
    assert CheckResult("f", True, 1e300, "d", "m:f").passed
    assert r.figure_text() == "—"
    assert CheckResult("b", True, None, "d", "m:f").figure_text() == "—"
    assert CheckResult("c", True, 3, "d", "m:f").figure_text() == "3"
    assert set(r.to_dict()) == {"name", "passed", "figure", "detail", "source", "data"}
    with pytest.raises(ValueError, match="figure"):
        CheckResult("d", True, "1/9", "d", "m:f")
    with pytest.raises(ValueError, match="data"):
        CheckResult("d", True, 1, "d", "m:f", data=[1])


def test_sources_are_the_functions_that_ran() -> None:
    """The source of a result names the function object, so it cannot go stale."""
    assert source_of(cancellation_check) == (
        "srwnn.verification.proofs.cancellation:cancellation_check")
    for r in sampled_update_results(PAPER, quick=True):
        module, name = r.source.split(":")
        mod = __import__(module, fromlist=[name])
        assert callable(getattr(mod, name))


def test_sampled_update_check_fails_when_T_is_ignored(monkeypatch: pytest.MonkeyPatch) -> None:
    """A step that always advances by the default 0.1 s fails at T = 0.05 and 0.2 s."""
    import srwnn.symbolic.controller as controller

    good = sampled_update_results(PAPER, quick=True)
    assert [r.passed for r in good] == [True, True]
    assert all(r.figure <= 1e-12 for r in good)
    monkeypatch.setattr(controller, "sampled_update", lambda v, rate, T: v + 0.1 * rate)
    bad = sampled_update_results(PAPER, quick=True)
    assert [r.passed for r in bad] == [False, False]
    assert all(r.figure > 1e-6 for r in bad)


def test_a_failing_cancellation_says_how_many_and_which() -> None:
    res = cancellation_check(PAPER, adaptation=adaptation_hooks()["dropped_component"])
    assert not res.passed and res.figure == 1.0
    assert "(those of a_1)" in res.detail


def test_registry_runs_what_applies_and_lists_the_rest() -> None:
    names = [c.name for c in registry()]
    assert len(names) == len(set(names))
    # a crash inside one check is a failed result, the others still run
    boom = Check("boom", lambda d, q: 1 / 0)
    skip = Check("never", lambda d, q: [], Scope(modification=OneOf("sigma", why="because")))
    out = run_checks(PAPER, checks=[boom, skip])
    assert isinstance(out, CheckList)
    assert [r.passed for r in out] == [False]
    assert "ZeroDivisionError" in out[0].detail
    assert out.skipped == [("never", "modification is 'none'; the check applies to 'sigma': "
                                     "because")]


def test_scopes_are_declared_in_terms_of_the_design_parts() -> None:
    toy = PAPER.replace(plant=PAPER.plant.replace(kind="toy"))
    assert Scope(plant=OneOf("remus-yaw")).reason(PAPER) == ""
    assert "plant kind is 'toy'" in Scope(plant=OneOf("remus-yaw")).reason(toy)
    assert Scope(approximator=NoneOf("srwnn")).reason(PAPER).startswith(
        "approximator family is 'srwnn'; the check applies to anything but 'srwnn'")
    recurrent = paper_design(gradient="recurrent")
    assert "gradient mode is 'recurrent'" in Scope(gradient=OneOf("truncated")).reason(
        recurrent)
    assert Scope(needs=(lambda d: "no",)).reason(PAPER) == "no"


@pytest.mark.parametrize("mod", ["sigma", "e", "projection", "deadzone"])
def test_the_papers_checks_do_not_apply_to_a_modified_law(mod: str) -> None:
    """Theorem 1, its bound and the attribution are about eqs. (25)-(26): for a robust
    modification they are skipped with a reason, not failed; the generalised cancellation
    (the stated terms) applies to every modification."""
    design = paper_design(modification=mod)
    reasons = {c.name: c.scope.reason(design) for c in registry()}
    for name in ("V3_dot bound and Theorem 1", "attribution of positive V3_dot terms",
                 "Theorem 1 verdict", "region certificates"):
        assert reasons[name].startswith("modification is"), name
        assert "eqs. (25)-(26)" in reasons[name]
    for name in ("A_tilde and theta_tilde terms = the modification's stated terms",
                 "stated terms, N_w in {1, 2} x both gradient modes",
                 "stated-term check rejects wrong laws", "the design's graphs are finite"):
        assert reasons[name] == "", name
    bound = reasons["ultimate bound of the robust modification (issue 9)"]
    if mod == "deadzone":  # it names no ultimate-bound argument
        assert bound == ("no proved bound for modification 'deadzone' (it names no "
                         "ultimate-bound argument)")
    else:
        assert bound == ""
    assert (reasons["modification rates = the typed operator"] == "") is (
        mod in ("projection", "deadzone"))


def test_the_paper_design_runs_the_papers_checks() -> None:
    reasons = {c.name: c.scope.reason(PAPER) for c in registry()}
    assert reasons["A_tilde and theta_tilde terms = the modification's stated terms"] == ""
    assert reasons["Theorem 1 verdict"] == ""
    assert reasons["ultimate bound of the robust modification (issue 9)"].startswith(
        "modification is 'none'")
    assert reasons["eq. (25) with the network's own dy_dA"].startswith(
        "approximator family is 'srwnn'")
    zero = paper_design(beta=0.0)
    case_b = "V3 within the boundary-layer bound (matched teacher, case b)"
    assert {c.name: c.scope.reason(zero) for c in registry()}[case_b] == (
        "needs beta > 0 (a boundary layer)")


def test_run_checks_refuses_a_wrong_design_type() -> None:
    with pytest.raises(ValueError, match="design must be a Design"):
        run_checks("paper")
    with pytest.raises(ValueError, match="design must be a Design"):
        run_checks(PAPER.params)


def test_trajectory_checks_can_be_left_to_the_caller() -> None:
    traj = [c for c in registry() if c.trajectory]
    # the paper's cases (a, c) and (b), their rejection of a flipped law, the heading wrap,
    # and the strict-feedback law's V_n along trajectories
    assert len(traj) == 5
    assert sum(c.scope.law.admits("strict-feedback") for c in traj) == 1
    fake = [Check("t", lambda d, q: 1 / 0, trajectory=True)]
    out = run_checks(PAPER, trajectory=False, checks=fake)
    assert list(out) == [] and out.skipped == [("t", "not requested (trajectory=False)")]
