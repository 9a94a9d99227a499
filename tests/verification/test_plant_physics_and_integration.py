"""verify's plant physics and integration-order checks: they fail on the plant and
integrator bugs the mutation run found no other verify check to see."""

from __future__ import annotations

import casadi as ca
import pytest

import srwnn.numeric.simulate.rollout as rollout
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.plants.library import get_plant
from srwnn.symbolic.plants.sway_yaw import sway_yaw_plant
from srwnn.verification.checks import registry
from srwnn.verification.oracles.integration import integration_order_check
from srwnn.verification.plants.physics import plant_physics_results, yaw_dissipation_check


@pytest.mark.parametrize("plant", ["remus-yaw", "sway-yaw", "6dof"])
def test_the_library_plants_pass(plant: str) -> None:
    design = paper_design().replace(plant=get_plant(plant))
    assert all(r.passed for r in plant_physics_results(design, quick=True))
    r = integration_order_check(design, quick=True)
    assert r.passed and 3.5 <= r.figure <= 5, r.detail


def test_a_yaw_drag_that_pushes_fails() -> None:
    """``r|r|`` written ``r^2``: for r < 0 the 'drag' accelerates the turn."""
    d = paper_design()
    x, delta, t = ca.SX.sym("x", 2), ca.SX.sym("delta"), ca.SX.sym("t")
    wrong = ca.Function("rhs", [x, delta, t], [ca.vertcat(
        x[1], -0.370 * x[1] - 11.28 * x[1] ** 2 + 1.751 * delta)])
    r = yaw_dissipation_check(d.replace(plant=d.plant.replace(rhs=wrong)))
    assert not r.passed and r.data["worst_r"] < 0, r.detail


def test_a_flipped_sway_drag_coefficient_fails() -> None:
    d = paper_design().replace(plant=sway_yaw_plant(coefficients={"Y_vv": 1310.0}))
    results = plant_physics_results(d, quick=True)
    assert not all(r.passed for r in results)


def _wrong_rk4(rate, x, h, steps):
    for i in range(steps):
        k1 = rate(2 * i, x)
        k2 = rate(2 * i + 1, x + h * k1)  # the planted bug: a full step
        k3 = rate(2 * i + 1, x + h / 2 * k2)
        k4 = rate(2 * i + 2, x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def test_the_integration_order_applies_to_a_strict_feedback_design(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """It was scoped to the heading law; a strict-feedback design's rollout integrates its
    plant with the same RK4 (docs/verification.md: every design)."""
    import srwnn
    from srwnn.symbolic.plants.strict_feedback import chain_plant

    design = srwnn.backstepping_design(chain_plant(3, x0=[0.3, 0.2, -0.1]), [1.0] * 3)
    [check] = [c for c in registry() if c.name == "plant integration order (RK4)"]
    assert check.scope.reason(design) == ""
    r = integration_order_check(design, quick=True)
    assert r.passed and 3.5 <= r.figure <= 5, r.detail
    monkeypatch.setattr(rollout, "rk4", _wrong_rk4)
    r = integration_order_check(design, quick=True)
    assert not r.passed, r.detail


def test_a_wrong_rk4_stage_fails(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(rollout, "rk4", _wrong_rk4)
    r = integration_order_check(paper_design(), quick=True)
    assert not r.passed and r.figure < 2, r.detail


def test_physics_applies_to_the_library_plants_only() -> None:
    [check] = [c for c in registry() if c.name.startswith("plant physics")]
    user = paper_design().replace(plant=paper_design().plant.replace(kind="user"))
    assert check.scope.reason(user).startswith("plant kind is 'user'")
    assert check.scope.reason(paper_design()) == ""
