"""The generalised cancellation (issue 15 item 3): the A_tilde and theta_tilde terms of
V3_dot are exactly the modification's stated terms; it holds for every correct
modification and fails for a wrong one."""

from __future__ import annotations

import sys
from pathlib import Path

import casadi as ca
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
from _user_design import load  # noqa: E402

from srwnn.symbolic.design import paper_design  # noqa: E402
from srwnn.symbolic.law_derivation import DerivationError  # noqa: E402
from srwnn.symbolic.plants.sway_yaw import sway_yaw_plant  # noqa: E402
from srwnn.verification.checks import run_checks  # noqa: E402
from srwnn.verification.proofs.cancellation import adaptation_hooks  # noqa: E402
from srwnn.verification.proofs.stated_exact import exact_proof  # noqa: E402
from srwnn.verification.proofs.stated_results import (  # noqa: E402
    flipped_rates,
    flipped_statement,
    stated_rejection_results,
    stated_terms_check,
)
from srwnn.verification.proofs.stated_terms import stated_terms  # noqa: E402

MODIFICATIONS = ["none", "sigma", "e", "projection", "deadzone"]


@pytest.mark.parametrize("mod", MODIFICATIONS)
def test_every_registry_modification_is_proved_exactly(mod: str) -> None:
    r = stated_terms_check(paper_design(modification=mod))
    assert r.passed and r.data["established_by"] == "exact proof", r.detail
    assert r.figure < 1e-12
    if mod != "none":
        assert r.data["active_points"] > 0  # the numeric points do reach where it acts
    if mod in ("projection", "deadzone"):  # branches: the loop step and the operator step
        assert set(r.data["steps"]) == {"loop", "operator"}


@pytest.mark.parametrize("mod", ["sigma", "projection", "deadzone"])
def test_a_flipped_sign_in_rates_or_in_the_statement_fails(mod: str) -> None:
    base = paper_design(modification=mod)
    for wrong in (flipped_rates(base.modification), flipped_statement(base.modification)):
        r = stated_terms_check(base.replace(modification=wrong))
        assert not r.passed and r.data["exact"] == "disproved", r.detail
        assert r.data["counterexample"] is not None  # the numeric side sees it too


def test_a_wrong_gradient_in_the_law_fails() -> None:
    r = stated_terms_check(paper_design(modification="e"),
                           adaptation=adaptation_hooks()["dropped_component"])
    assert not r.passed and r.data["exact"] == "disproved", r.detail


def test_a_user_network_with_a_negated_dy_dA_fails_verify() -> None:
    """The laws the controller runs are solved from V3 with the network's own derivative,
    so a wrong ``dy_dA`` output does not reach them (the stated-term check passes, rightly);
    the checks that read ``dy_dA`` fail: eq. (25) with it leaves A_tilde terms, the solved
    laws differ from eq. (25) with it, and it differs from finite differences."""
    example = load()
    wrong = example.user_design(negate_gradient=True)
    assert stated_terms_check(wrong).passed
    failed = [r.name for r in run_checks(wrong, quick=True, trajectory=False)
              if not r.passed]
    for name in ("A_tilde cancellation with the network's own dy_dA in eq. (25)",
                 "derived laws = eqs. (25)-(26)"):
        assert any(n.startswith(name) for n in failed), (name, failed)


def test_a_wrapping_plant_is_proved_on_its_chart() -> None:
    r = stated_terms_check(paper_design(modification="deadzone").replace(
        plant=sway_yaw_plant()))
    assert r.passed and "|E1| < pi" in r.name, r.detail


def test_an_undecided_proof_falls_back_to_the_numeric_check_which_can_fail() -> None:
    """A spent budget is "undecided", never a hang: the numeric evaluation then decides,
    and says so, and still rejects a wrong modification."""
    design = paper_design(modification="projection")
    r = stated_terms_check(design, budget=1e-3)
    assert r.passed and r.data["exact"] == "undecided", r.detail
    assert r.data["established_by"] == "numeric evaluation"
    assert "established by the numeric evaluation" in r.detail
    wrong = stated_terms_check(design.replace(modification=flipped_rates(design.modification)),
                               budget=1e-3)
    assert not wrong.passed and wrong.data["exact"] == "undecided"
    assert wrong.data["counterexample"] is not None and wrong.figure > 1e-3


def test_the_hessians_come_from_the_candidate() -> None:
    terms = stated_terms(paper_design(lambda1=2.0, lambda2=4.0))
    H_A, H_th = (ca.evalf(h) for h in terms.hessians)
    assert float(H_A[0, 0]) == pytest.approx(0.5) and float(H_th[2, 2]) == pytest.approx(0.25)

    def quartic(E1, E2, A_tilde, theta_u_tilde, *, lambda1, lambda2):
        return E1**2 + E2**2 + ca.dot(A_tilde, A_tilde)**2 + ca.dot(theta_u_tilde,
                                                                   theta_u_tilde)
    with pytest.raises(DerivationError):  # no law to state a change of: a failed check
        stated_terms(paper_design().replace(lyapunov=quartic))


@pytest.mark.parametrize("mod", ["none", "e"])
def test_the_registry_self_test_rejects_the_wrong_laws(mod: str) -> None:
    [r] = stated_rejection_results(paper_design(modification=mod), quick=True)
    assert r.passed and all(r.data.values()), r.detail


def test_exact_proof_reports_its_steps() -> None:
    out = exact_proof(paper_design(modification="sigma"))
    assert out["verdict"] == "proved" and out["steps"] == {"loop": "proved"}
