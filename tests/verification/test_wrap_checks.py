"""The heading wrap across +-pi on a wrapping plant (issue 20, holes 2 and 4): the short
turn, and the wrapped error in the law and in the modification's adaptation."""

from __future__ import annotations

import dataclasses

import pytest

import srwnn.symbolic.laws.adaptation as adaptation
import srwnn.symbolic.laws.control_law as control_law
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.plants.library import get_plant
from srwnn.verification.checks import registry
from srwnn.verification.trajectory.wrap import wrap_results


def _design(plant: str, mod: str = "none") -> Design:
    # a fresh plant object: no graph cached for another test's (patched) law is reused
    return paper_design(modification=mod).replace(plant=get_plant(plant).replace())


def _unwrapped(original):
    def tracking_errors(x, ref, k1, wrap=False):
        return original(x, ref, k1, False)  # the planted bug: the wrap dropped
    return tracking_errors


@pytest.mark.parametrize("plant", ["sway-yaw", "6dof"])
def test_the_design_turns_the_short_way(plant: str) -> None:
    turn, wrapped = wrap_results(_design(plant, "e"), quick=True)
    assert turn.passed and turn.figure < 1.0, turn.detail
    assert wrapped.passed, wrapped.detail


@pytest.mark.parametrize("plant", ["sway-yaw", "6dof"])
def test_a_law_without_the_wrap_takes_the_long_turn(plant: str,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(control_law, "tracking_errors",
                        _unwrapped(control_law.tracking_errors))
    turn, wrapped = wrap_results(_design(plant), quick=True)
    assert not turn.passed and turn.figure > 3.2, turn.detail
    assert not wrapped.passed, wrapped.detail


@pytest.mark.parametrize("mod", ["e", "deadzone"])
def test_a_modification_whose_E2_ignores_the_wrap_fails(mod: str,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    """The control law is right (the vehicle turns the short way), but the leakage or the
    dead zone acts on the unwrapped error: only the 2 pi shift shows it. (The modification's
    E2 is the law's own, built once with eq. (24)'s errors: the planted bug builds it on a
    plant that does not wrap.)"""
    original = adaptation.build_law

    def build_law(design, *args, **kwargs):
        flat = dataclasses.replace(design.plant, wrap_heading=False)
        return original(dataclasses.replace(design, plant=flat), *args, **kwargs)

    monkeypatch.setattr(adaptation, "build_law", build_law)
    turn, wrapped = wrap_results(_design("sway-yaw", mod), quick=True)
    assert turn.passed, turn.detail
    assert not wrapped.passed and wrapped.data["shift_difference"] > 1e-6, wrapped.detail


def test_it_applies_to_wrapping_plants_only() -> None:
    [check] = [c for c in registry() if c.name.startswith("heading wrap")]
    assert check.scope.reason(paper_design()).startswith("the plant does not wrap")
    assert check.scope.reason(_design("6dof")) == ""


# ---- every heading law and input map (the unified law object) ----------------------------

def _law_design(case: str) -> Design:
    from srwnn.symbolic.networks.inputs import with_input_map

    base = _design("sway-yaw")
    if case in ("command-filtered", "integral"):
        return base.replace(law=case)
    return with_input_map(base, case)


@pytest.mark.parametrize("case", ["command-filtered", "integral", "r-delta_prev", "v-r"])
def test_laws_with_states_and_input_maps_with_extras_are_checked(case: str) -> None:
    """These raised (the rates were fed no aux and a [psi, r] measurement); eq. (14)'s E2 is
    compared only for eq. (24), another structure's E2 being its own."""
    turn, wrapped = wrap_results(_law_design(case), quick=True)
    assert turn.passed, turn.detail
    assert wrapped.passed and wrapped.data["samples"] > 0, wrapped.detail


@pytest.mark.parametrize("law", ["command-filtered", "integral"])
def test_a_law_structure_without_the_wrap_fails(law: str,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    import srwnn.symbolic.laws.structures.command_filtered as cf
    import srwnn.symbolic.laws.structures.integral as integral

    module = cf if law == "command-filtered" else integral
    monkeypatch.setattr(module, "tracking_errors", _unwrapped(module.tracking_errors))
    turn, wrapped = wrap_results(_law_design(law), quick=True)
    assert not (turn.passed and wrapped.passed), (turn.detail, wrapped.detail)
