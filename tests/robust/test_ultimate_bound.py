"""The proved ultimate bounds of the robust modifications (issue 9, item 2) and their failures."""

from __future__ import annotations

import json

import pytest

from srwnn.symbolic.design import paper_design
from srwnn.symbolic.plants.sway_yaw import sway_yaw_plant
from srwnn.verification.checks import registry, run_checks
from srwnn.verification.oracles.modification_rates import rate_operator_check
from srwnn.verification.proofs import bound_algebra as algebra
from srwnn.verification.proofs import ultimate_bound as ub
from srwnn.verification.proofs.bound_forms import ARGUMENTS, missing_argument
from srwnn.verification.proofs.bound_structure import structure_check
from tests.robust.flips import flipped

UB_CHECK = "ultimate bound of the robust modification (issue 9)"


@pytest.mark.parametrize("mod", ["sigma", "e", "projection"])
def test_every_argument_passes_its_checks(mod):
    checks = ub.ultimate_bound_checks(paper_design(modification=mod), quick=True)
    assert checks and all(c.passed for c in checks), [c for c in checks if not c.passed]
    json.dumps([c.to_dict() for c in checks], allow_nan=False)
    assert all(c.source.startswith("srwnn.verification.") and ":" in c.source
               for c in checks)


@pytest.mark.parametrize("mod", ["none", "deadzone"])
def test_no_argument_is_no_proved_bound_not_a_key_error(mod):
    """A modification that names no argument: said, skipped by the registry, never raised
    as a KeyError or counted as a failure."""
    design = paper_design(modification=mod)
    res = ub.ultimate_bound(design)
    assert not res["proved"] and res["c"] is None and res["argument"] is None
    assert res["text"].startswith(f"no proved bound for modification {mod!r}")
    json.dumps(ub.ultimate_bound_json(res), allow_nan=False)
    with pytest.raises(ValueError, match=f"no proved bound for modification '{mod}'"):
        ub.ultimate_bound_checks(design, quick=True)
    assert missing_argument(design).startswith("no proved bound")


def test_the_registry_skips_a_modification_without_an_argument():
    """deadzone has no ultimate-bound argument: skipped with the reason, not failed."""
    bound_only = [c for c in registry() if c.name == UB_CHECK]
    out = run_checks(paper_design(modification="deadzone"), checks=bound_only)
    assert list(out) == []
    assert out.skipped == [(UB_CHECK, "no proved bound for modification 'deadzone' (it names "
                                      "no ultimate-bound argument)")]


def test_an_unknown_argument_name_is_said_too():
    from srwnn.symbolic.laws.modifications.deadzone import DeadZone

    class Named(DeadZone):
        bound = "mystery"

    design = paper_design(modification=Named())
    assert "names the argument 'mystery', which is not known" in missing_argument(design)
    assert not ub.ultimate_bound(design)["proved"]


def test_sigma_and_projection_give_finite_bounds_e_none():
    for mod, arg in ARGUMENTS.items():
        r = ub.ultimate_bound(paper_design(modification=mod))
        if arg.proves:
            assert r["proved"] and r["c"] > 0 and r["b"] > 0 and r["E1_max"] > 0
        else:
            assert not r["proved"] and r["c"] is None and r["counterexample"]["violation"] > 0


def test_sigma1_zero_is_not_a_bound():
    design = paper_design(modification="sigma", sigma1=0.0)
    r = ub.ultimate_bound(design)
    assert not r["proved"] and r["c"] is None
    assert r["counterexample"]["violation"] > 0
    final = ub.ultimate_bound_checks(design, quick=True)[-1]
    assert not final.passed and "conditions fail" in final.detail


def test_sigma2_below_the_condition_is_not_a_bound():
    assert not ub.ultimate_bound(paper_design(modification="sigma", sigma2=0.5))["proved"]


def test_the_bound_is_proved_on_a_wrapping_plant_too():
    design = paper_design(modification="sigma").replace(plant=sway_yaw_plant())
    assert ub.ultimate_bound(design)["proved"]


@pytest.mark.parametrize("mod", ["sigma", "e"])
def test_a_flipped_modification_sign_fails_the_structure_step(mod):
    design = paper_design(modification=flipped(mod, sigma1=0.123))
    assert not structure_check(design).passed
    assert not all(c.passed for c in ub.ultimate_bound_checks(design, quick=True))


def test_a_flipped_projection_fails_the_operator_step():
    design = paper_design(modification=flipped("projection", weight_bound=9.0))
    assert not rate_operator_check(design).passed
    assert not ub.ultimate_bound(design)["proved"]


def test_a_flipped_dead_zone_fails_its_operator_check():
    assert rate_operator_check(paper_design(modification="deadzone")).passed
    assert not rate_operator_check(paper_design(modification=flipped("deadzone"))).passed


def test_the_algebra_steps_reject_a_wrong_claim():
    assert algebra.sigma_identities(3) and algebra.young_sigma()[0]
    assert algebra.young_projection() and algebra.projection_lemma()
    assert algebra.triangle_lemma() and algebra.robust_term_steps()
    # a wrong Young constant is not a sum of squares
    ok, Y = algebra.young_sigma()
    assert not algebra.expands_to_zero(Y / 2 - Y) and ok
    assert algebra.final_identity("sigma") and algebra.final_identity("projection")


def test_ultimate_bound_refuses_params():
    with pytest.raises(ValueError, match="design must be a Design"):
        ub.ultimate_bound(paper_design().params)


@pytest.mark.parametrize("mod", ["sigma", "deadzone"])
def test_verify_fails_on_a_flipped_modification_and_passes_the_right_one(mod):
    """What `srwnn verify --modification M` runs: every check that applies passes for the
    registry's modification and at least one fails when its sign is flipped."""
    right = run_checks(paper_design(modification=mod), quick=True, trajectory=False)
    assert right and all(r.passed for r in right), [r.name for r in right if not r.passed]
    wrong = run_checks(paper_design(modification=flipped(mod)), quick=True, trajectory=False)
    assert not all(r.passed for r in wrong)
