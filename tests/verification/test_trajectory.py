"""Lyapunov checks along trajectories: they pass on the design and FAIL on wrong designs."""

from __future__ import annotations

import math
from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.controller import controller_graph
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.laws.closed_loop import vdot3_function
from srwnn.symbolic.networks.approximator import srwnn_parameter_layout
from srwnn.symbolic.networks.wavelet import draw_initial_weights
from srwnn.symbolic.plants.remus_yaw import remus_split
from srwnn.verification.trajectory.cases import run_trajectory_checks
from srwnn.verification.trajectory.lyapunov import (
    check_boundary_layer_bound,
    check_continuous_decrease,
    continuous_matched_run,
    flipped_adaptation_graph,
)
from srwnn.verification.trajectory.sampled import (
    CAUSES,
    check_sampling_remainder,
    sampled_attribution,
)

H = 5.0  # s of simulated time per check in the tests
PAPER = paper_design()


def _no_theta_u_adaptation(design: Design):
    """Wrong controller: eq. (26) dropped (the error-bound estimate never grows)."""
    g = controller_graph(design)
    zero = 0 * g.theta_u_dot
    return replace(g, theta_u_dot=zero, theta_u_next=g.symbols.theta_u + zero)


def _wrong_gradient(design: Design):
    """Wrong controller: eq. (25) with the gradient of the weights reversed in order."""
    g = controller_graph(design)
    wrong = g.domega_dA[::-1]
    A_dot = design.params.lambda1 * wrong * g.law.E2
    return replace(g, A_dot=A_dot, A_next=g.symbols.A + design.params.T * A_dot)


def _missing_term(term: str):
    """Wrong controller: eq. (24) without one of its terms (``"E1"`` or ``"robust"``)."""

    def controller(design: Design):
        g = controller_graph(design)
        b = design.plant.nominal_B(g.symbols.x)
        back = g.law.E1 if term == "E1" else g.law.robust
        d = g.law.delta_unsat + back / b  # undo "- term" of eq. (24)
        return replace(g, law=replace(g.law, delta_unsat=d, delta=d))

    return controller


def test_case_a_passes_on_the_design() -> None:
    res = check_continuous_decrease(PAPER, horizon=H)
    assert res.passed, res.detail
    assert res.figure <= res.data["allowed"]
    assert res.data["V3_end"] < res.data["V3_start"]
    assert res.data["vdot_mismatch_median"] < 1e-3
    assert res.source == "srwnn.verification.trajectory.lyapunov:check_continuous_decrease"


@pytest.mark.parametrize("controller", [flipped_adaptation_graph, _wrong_gradient,
                                        _missing_term("E1"), _missing_term("robust"),
                                        _no_theta_u_adaptation])
def test_case_a_fails_on_a_wrong_design(controller) -> None:
    res = check_continuous_decrease(PAPER, horizon=H, controller=controller)
    assert not res.passed
    # either V3 rises or its measured rate leaves the derived one
    assert (res.figure > res.data["allowed"]
            or res.data["vdot_mismatch_median"] > 1e-3)


@pytest.mark.parametrize("controller", [None, flipped_adaptation_graph, _wrong_gradient,
                                        _missing_term("E1"), _missing_term("robust"),
                                        _no_theta_u_adaptation])
def test_case_b_bound(controller) -> None:
    res = check_boundary_layer_bound(PAPER, horizon=H, controller=controller)
    assert res.passed is (controller is None), res.detail


def test_case_b_rejects_beta_zero() -> None:
    with pytest.raises(ValueError, match="beta"):
        check_boundary_layer_bound(paper_design(beta=0.0), horizon=1.0)


def test_the_checks_refuse_params() -> None:
    with pytest.raises(ValueError, match="design must be a Design"):
        check_continuous_decrease(PAPER.params, horizon=1.0)


def test_v3_at_start_matches_eq_27_by_hand() -> None:
    design = paper_design(beta=0.0, delta_max=math.inf)
    tr = continuous_matched_run(design, seed=4, horizon=0.1)
    A0 = draw_initial_weights(srwnn_parameter_layout(design.approximator), 4)
    E1 = 2.0 - 2.0  # psi(0) = psi_d(0) = 2
    E2 = 0.0 + 0.5 * E1 - 0.7  # r(0) + K1 E1 - psi_d_dot(0)
    expected = (0.5 * E1**2 + 0.5 * E2**2 + np.sum((tr.A_star - A0) ** 2) / (2 * 0.001)
                + np.sum(tr.theta_u_star**2) / (2 * 0.01))
    assert tr.V3[0] == pytest.approx(expected, rel=1e-12)


def test_derived_vdot3_matches_the_papers_algebra() -> None:
    """Oracle: eqs. (28)-(30) with the laws (25)-(26) substituted, typed by hand:
    V3_dot = -K1 E1^2 - K2 E2^2 + E2 alpha - du_hat E2^2/(|E2|+beta) + th~^T Lambda |E2|."""
    f = vdot3_function(PAPER)
    rng = np.random.default_rng(3)
    for _ in range(20):
        x = rng.uniform(-2, 2, 2)
        ref = rng.uniform(-2, 2, 3)
        A = rng.uniform(-1, 1, 9)
        A[4:6] = rng.uniform(0.2, 1, 2)
        A_star = rng.uniform(-1, 1, 9)
        mem, th, th_star = rng.uniform(-1, 1, 2), rng.uniform(0, 1, 3), rng.uniform(0, 1, 3)
        alpha = rng.uniform(-1, 1)
        _, vd = f(x, ref, A, mem, th, A_star, th_star, alpha)
        E1 = x[0] - ref[0]
        E2 = x[1] + 0.5 * E1 - ref[1]
        lam = np.array([1.0, abs(x[0]), abs(x[1])])
        du = th @ lam
        oracle = (-0.5 * E1**2 - 0.3 * E2**2 + E2 * alpha - du * E2**2 / (abs(E2) + 0.7)
                  + (th - th_star) @ lam * abs(E2))
        assert float(vd) == pytest.approx(oracle, rel=1e-9, abs=1e-12)


def test_derived_vdot3_sees_a_flipped_law() -> None:
    """The derived V3_dot of a flipped design keeps the uncancelled cross term."""
    design = paper_design(beta=0.0)
    g = controller_graph(design)
    s = g.symbols
    f = vdot3_function(design)
    layout = srwnn_parameter_layout(design.approximator)
    x, ref, A = [2.1, 0.1], [2.0, 0.7, -0.2], draw_initial_weights(layout, 0)
    A_star = draw_initial_weights(layout, 1)
    grad = np.asarray(ca.Function("g", [s.x, s.mem, s.A], [g.domega_dA])(x, [0, 0], A)).ravel()
    _, vd = f(x, ref, A, [0, 0], [0, 0, 0], A_star, [0, 0, 0], 0.0)
    E1 = 0.1
    E2 = 0.1 + 0.5 * E1 - 0.7
    # correct design: no A~ term survives
    assert float(vd) == pytest.approx(-0.5 * E1**2 - 0.3 * E2**2, rel=1e-9)
    assert abs(E2 * (A_star - A) @ grad) > 1e-3  # the term a flipped law would double


def test_case_c_attributes_rises_to_saturation_when_the_rudder_is_tiny() -> None:
    att = sampled_attribution(paper_design(delta_max=math.radians(0.5)), scenario=None)
    assert att.samples_by_cause["saturation"] > 0
    assert att.rise_by_cause["saturation"] == max(att.rise_by_cause.values())
    assert set(att.rise_by_cause) == set(CAUSES)
    total = sum(iv.increase for iv in att.intervals)
    assert total == pytest.approx(sum(att.rise_by_cause.values()), rel=1e-9)


def test_case_c_boundary_layer_only_with_beta() -> None:
    att0 = sampled_attribution(paper_design(beta=0.0, delta_max=math.inf))
    assert att0.rise_by_cause["boundary layer"] == 0.0
    assert att0.rise_by_cause["saturation"] == 0.0
    att = sampled_attribution(paper_design(delta_max=math.inf))
    assert att.rise_by_cause["boundary layer"] > 0.0


def test_case_c_alpha_cause_when_the_bound_is_too_small() -> None:
    att = sampled_attribution(paper_design(beta=0.0, delta_max=math.inf),
                              theta_u_star=[0.0, 0.0, 0.0])
    assert att.samples_by_cause["|alpha| > delta_u"] > 0


def test_case_c_flipped_design_rises_far_more() -> None:
    good = sampled_attribution(PAPER)
    bad = sampled_attribution(PAPER, controller=flipped_adaptation_graph)
    assert sum(bad.rise_by_cause.values()) > 100 * sum(good.rise_by_cause.values())
    assert bad.trace.V3[-1] > bad.trace.V3[0] > good.trace.V3[-1]


@pytest.mark.parametrize("delta_max", [0.5, math.radians(0.5)])
def test_case_c_check_passes_on_the_design(delta_max: float) -> None:
    res = check_sampling_remainder(paper_design(delta_max=delta_max))
    assert res.passed and res.figure > 1.5  # remainder halves with T: a sampling effect


@pytest.mark.parametrize("controller", [flipped_adaptation_graph, _wrong_gradient,
                                        _missing_term("E1")])
def test_case_c_check_fails_on_a_wrong_design(controller) -> None:
    res = check_sampling_remainder(PAPER, controller=controller)
    assert not res.passed and res.figure < 1.5


def test_run_trajectory_checks_quick() -> None:
    res = run_trajectory_checks(PAPER, quick=True)
    assert [r.passed for r in res] == [True, True, True]
    assert all(set(r.to_dict()) == {"name", "passed", "figure", "detail", "source", "data"}
               for r in res)


def test_case_b_fails_when_the_closed_form_bound_is_wrong(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The derived worst-case V3_dot must equal the proved closed form along the run: a
    closed form with beta doubled (a wrong bound) makes case (b) fail."""
    import srwnn.verification.trajectory.lyapunov as trajectory
    from srwnn.symbolic.laws.error_dynamics import vdot3_bound_function

    def doubled(design, *, gains=None):
        return vdot3_bound_function(design.replace(beta=2 * design.params.beta), gains=gains)

    monkeypatch.setattr(trajectory, "vdot3_bound_function", doubled)
    res = check_boundary_layer_bound(PAPER, horizon=1.0)
    assert not res.passed
    assert res.data["bound_closed_form_max_difference"] > res.data[
        "bound_closed_form_tolerance"]


def test_case_c_parts_match_the_papers_algebra() -> None:
    """Oracle, typed here: the derived parts of case (c) equal the closed forms
    T delta_u_hat |E2| beta/(|E2|+beta), T (E2 alpha - delta_u* |E2|) and
    T E2 B_bar (delta - delta_unsat)."""
    design = paper_design(delta_max=math.radians(0.5))
    att = sampled_attribution(design)
    tr, T, b = att.trace, design.params.T, design.params.beta
    E2 = tr.E2[:-1]
    B = remus_split(design.plant).nominal.b
    traj = tr.trajectory
    oracle = [
        T * tr.delta_u_hat[:-1] * np.abs(E2) * b / (np.abs(E2) + b),
        T * (E2 * tr.alpha[:-1] - tr.delta_u_star[:-1] * np.abs(E2)),
        T * E2 * B * (traj.log("delta") - traj.log("delta_unsat")),
    ]
    for got, want in zip(att.parts[:3], oracle, strict=True):
        assert np.max(np.abs(got - want)) <= 1e-12 * (1 + np.max(np.abs(want)))
    assert np.max(np.abs(oracle[2])) > 1e-3  # the rudder does saturate in this run


@pytest.mark.parametrize("check", [check_continuous_decrease, check_boundary_layer_bound,
                                   sampled_attribution])
def test_recurrent_gradient_is_refused_by_name(check) -> None:
    with pytest.raises(ValueError, match="gradient must be 'truncated'.*'recurrent'"):
        check(paper_design(gradient="recurrent"))


def test_case_a_accepts_a_converging_discretisation_mismatch_only() -> None:
    """Fast adaptation with strong self-feedback: the V3_dot mismatch exceeds vdot_rtol at
    a coarse step but halves with h, so the check passes; a flipped law does not converge."""
    design = paper_design(k1=1.0, k2=1.0, lambda1=1.0, lambda2=1.0, beta=0.0,
                          delta_max=math.inf)
    res = check_continuous_decrease(design, seed=0, horizon=2.0, h=4e-3)
    assert res.data["vdot_mismatch_median"] > 1e-3  # the plain tolerance alone would fail
    assert res.data["vdot_mismatch_converging"] and res.passed, res.detail
    wrong = check_continuous_decrease(design, seed=0, horizon=2.0, h=4e-3,
                                      controller=flipped_adaptation_graph)
    assert not wrong.data["vdot_mismatch_converging"] and not wrong.passed, wrong.detail
