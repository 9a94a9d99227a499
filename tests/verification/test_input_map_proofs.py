"""The proofs of eq. (24) on a network that reads more than [psi, r] (issue 17 item 4): the
(r, delta_prev) map's kept rudder command (a controller state, ``aux``) and the (v, r) map's
measured sway velocity. The proofs raised on both (the sympy loop read x as [psi, r], the
stated-term solve was given no aux), so verify failed 5 and 9 checks of a right design."""

from __future__ import annotations

import pytest

from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.networks.inputs import with_input_map
from srwnn.symbolic.plants.library import get_plant
from srwnn.verification.checks import registry, run_checks

PROOFS = ("A_tilde and theta_tilde terms = the modification's stated terms",
          "stated-term check rejects wrong laws", "V3_dot bound and Theorem 1",
          "derived laws = eq. (25)-(26)", "attribution of positive V3_dot terms",
          "Theorem 1 verdict")


def _design(input_map: str, modification: str = "none") -> Design:
    base = paper_design(modification=modification).replace(plant=get_plant("sway-yaw"))
    return with_input_map(base, input_map)


@pytest.mark.parametrize("input_map", ["r-delta_prev", "v-r"])
def test_the_proofs_run_on_the_design_and_hold(input_map: str) -> None:
    design = _design(input_map)
    checks = [c for c in registry() if c.name in PROOFS]
    results = run_checks(design, quick=True, checks=checks)
    assert not results.skipped and results, results.skipped
    bad = [(r.name, r.detail[:200]) for r in results if not r.passed]
    assert not bad, bad
    assert not any("(raised)" in r.name for r in results)


@pytest.mark.parametrize("input_map", ["r-delta_prev", "v-r"])
def test_the_stated_terms_of_a_modification_are_checked(input_map: str) -> None:
    """The stated-term check on the modified laws (its rejection of wrong laws is in the
    registry's own check, run above)."""
    [check] = [c for c in registry() if c.name == PROOFS[0]]
    results = run_checks(_design(input_map, "sigma"), quick=True, checks=[check])
    assert results and all(r.passed for r in results), [r.detail[:200] for r in results]


@pytest.mark.parametrize("plant", ["remus-yaw", "sway-yaw"])
def test_every_result_names_the_input_map_it_was_proved_on(plant: str) -> None:
    """The N_w x gradient variants dropped the map from the name ('derived laws = eqs.
    (25)-(26) (SRWNN (N_w = 1), truncated gradient ...)' for an (r, delta_prev) design),
    and on the REMUS yaw plant the design's own results did too."""
    design = with_input_map(paper_design().replace(plant=get_plant(plant)), "r-delta_prev")
    [check] = [c for c in registry() if c.name == "derived laws = eq. (25)-(26)"]
    results = run_checks(design, quick=True, checks=[check])
    assert len(results) == 4 and all(r.passed for r in results)
    assert all("inputs (r, delta_prev)" in r.name for r in results), [r.name for r in results]
