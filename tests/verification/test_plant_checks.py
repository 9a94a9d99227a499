"""The plant checks pass on Prestero's plants and fail on a flipped damping sign."""

import numpy as np
import pytest

from srwnn.verification.plants.checks import (
    REFERENCE_ZERO_RUDDER_TURN,
    eigenvalue_check,
    energy_check,
    linear_modes,
    plant_report,
    steady_turn,
    trim,
    zigzag_test,
)


@pytest.mark.parametrize("plant", ["sway-yaw", "6dof"])
def test_unforced_energy_does_not_increase(plant: str) -> None:
    check = energy_check(plant, n_samples=4000)
    assert check.passed and check.max_rate <= check.tol


@pytest.mark.parametrize(
    ("plant", "flip"),
    [("6dof", {"X_uu": 1.62}), ("6dof", {"Y_vv": 131.0}), ("6dof", {"M_qq": 188.0}),
     ("6dof", {"K_pp": 0.13}), ("sway-yaw", {"N_rr": 94.0}), ("sway-yaw", {"Y_vv": 131.0})],
)
def test_energy_check_fails_for_a_flipped_damping_sign(plant: str, flip: dict) -> None:
    check = energy_check(plant, flip, n_samples=4000)
    assert not check.passed and check.max_rate > 0


def test_sway_yaw_eigenvalues_match_the_reference() -> None:
    check = eigenvalue_check()
    assert check.passed and check.unstable
    assert check.eigenvalues[1] == pytest.approx(1.022, abs=5e-4)


@pytest.mark.parametrize("flip", [{"N_ur": 2.0}, {"Y_uv": 28.6}, {"N_uudr": 6.15}])
def test_eigenvalue_check_fails_for_a_flipped_sign(flip: dict) -> None:
    assert not eigenvalue_check(coefficients=flip).passed


def test_zero_rudder_turn_matches_the_reference_for_both_yvv_readings() -> None:
    for yvv, ref in REFERENCE_ZERO_RUDDER_TURN.items():
        turn = steady_turn("sway-yaw", 0.0, {"Y_vv": yvv})
        assert turn.reference_r_deg_s == ref
        assert abs(turn.r_deg_s) == pytest.approx(ref, abs=0.05)


def test_ten_degree_turns_and_trim_are_reported() -> None:
    sway = steady_turn("sway-yaw", 10.0)
    six = steady_turn("6dof", 10.0, horizon=80.0)
    assert sway.r_deg_s > 0 and six.r_deg_s > 0  # a positive command turns to starboard
    t = trim()
    assert t.residual < 1e-9
    assert t.speed == pytest.approx(t.thrust_drag_speed, rel=0.06)
    assert t.thrust_drag_speed == pytest.approx(t.reference_speed, abs=5e-4)


def test_report_and_bad_names() -> None:
    rep = plant_report("sway-yaw")
    assert rep["passed"] and rep["eigenvalues"]["passed"]
    assert not plant_report("sway-yaw", {"N_ur": 2.0})["passed"]
    with pytest.raises(ValueError, match="plant must be one of"):
        energy_check("remus-yaw")


def test_depth_loop_meets_its_gain_rule_and_fails_without_pitch_damping() -> None:
    modes = linear_modes()
    assert modes.passed and modes.yaw_unstable
    from srwnn.symbolic.plants.remus6dof import DepthLoop, remus_6dof_plant

    assert not linear_modes(remus_6dof_plant(depth_loop=DepthLoop(k_q=0.0))).passed


def test_rudder_zigzag_switches_and_overshoots() -> None:
    z = zigzag_test("sway-yaw", 10.0, 10.0, horizon=30.0, dt=0.1)
    assert len(z.switch_times) >= 4 and all(np.diff(z.switch_times) > 0)
    assert all(o > 0 for o in z.overshoots_deg)  # the unstable vehicle overshoots
