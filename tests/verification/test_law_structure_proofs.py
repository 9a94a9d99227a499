"""The proofs of the law structures (issue 17, item 2) hold, and fail on wrong structures."""

import pytest

from srwnn.symbolic.design import paper_design
from srwnn.symbolic.plants.library import get_plant
from srwnn.verification.checks import registry, run_checks
from srwnn.verification.proofs.law_structures import (
    law_proof,
    law_rejection_results,
    law_structure_results,
    passed,
    wrong_laws,
)


@pytest.mark.parametrize("law", ["command-filtered", "integral"])
def test_v3_dot_of_the_law_holds_exactly(law):
    d = paper_design().replace(law=law)
    results = law_structure_results(d, True)
    assert len(results) == 2 and all(r.passed for r in results)  # beta symbolic and 0
    assert "holds exactly" in results[0].detail
    if law == "command-filtered":
        assert results[0].data["command_free"] is True
        assert "does not enter" in results[0].detail


@pytest.mark.parametrize("law", ["command-filtered", "integral"])
def test_wrong_structures_fail_the_proof(law):
    d = paper_design().replace(law=law)
    wrong = wrong_laws(d)
    assert wrong
    for name, bad in wrong.items():
        assert not passed(law_proof(d, law=bad)), name
    assert law_rejection_results(d, True)[0].passed


def test_proof_on_a_wrapping_plant():
    d = paper_design().replace(plant=get_plant("sway-yaw"), law="command-filtered")
    p = law_proof(d)
    assert passed(p) and p.command_free


def test_registry_scopes_the_paper_checks_to_eq24():
    cfb = paper_design().replace(law="command-filtered")
    applies = {c.name for c in registry() if not c.scope.reason(cfb)}
    assert "V3_dot of the law structure (closed form, bound, command-free)" in applies
    assert "V3_dot bound and Theorem 1" not in applies
    assert "A_tilde cancellation (design's laws)" not in applies
    paper = {c.name for c in registry() if not c.scope.reason(paper_design())}
    assert "V3_dot bound and Theorem 1" in paper
    assert "V3_dot of the law structure (closed form, bound, command-free)" not in paper


# ---- a robust modification on a law structure: its stated terms are checked ----------------

@pytest.mark.parametrize("law", ["command-filtered", "integral"])
def test_a_modified_law_structure_gets_the_stated_term_checks(law: str) -> None:
    """Without them a modification on a structure had no proof at all (the structure's own
    proof is of the laws without one, the stated terms and the bound were eq. 24's)."""
    names = ("A_tilde and theta_tilde terms = the modification's stated terms",
             "stated-term check rejects wrong laws")
    checks = [c for c in registry() if c.name in names]
    design = paper_design(modification="sigma").replace(law=law)
    results = run_checks(design, quick=True, checks=checks)
    assert not results.skipped and len(results) >= 2
    assert all(r.passed for r in results), [(r.name, r.detail[:200]) for r in results]
    plain = paper_design().replace(law=law)  # its own proof covers the cancellation
    assert all(c.scope.reason(plain).startswith("the law structure's own proof")
               for c in checks)
