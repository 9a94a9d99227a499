"""Property tests (hypothesis): the ideal-case Lyapunov decrease of Theorem 1.

Ideal case: matched teacher plant (theta* = 0, exact nominal), beta = 0, no saturation,
theta_u* chosen so that delta_u* = |alpha| (Assumption 4 with equality). Then along the
*actual* plant V3_dot <= -K1 E1^2 - K2 E2^2 at every state, for all gains, lambdas, teacher
weights and estimates; and along short continuous trajectories V3 never increases.
260 examples in total, plus a search that must find a counterexample for a flipped law.
The same decrease, along the derived error dynamics (eq. 22 with alpha free), for designs
drawn around the paper's and around a user's (3-state plant, SRWNN or RBF network), with
its own must-fail search.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from designs import actuator_design, rbf_approximator
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from srwnn.symbolic.controller import controller_graph
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.laws.closed_loop import closed_loop, vdot3_function
from srwnn.symbolic.laws.lyapunov import v3
from srwnn.symbolic.networks.approximator import srwnn_approximator
from srwnn.symbolic.plants.matched import matched_plant, taylor_remainder
from srwnn.verification.trajectory.lyapunov import (
    check_continuous_decrease,
    flipped_adaptation_graph,
)
from srwnn.verification.trajectory.strategies import (
    controller_params,
    designs,
    estimator_weights,
    memories,
    network_weights,
    references,
    seeds,
    teacher_weights,
    theta_u_estimates,
    yaw_states,
)

FAST = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow], database=None)


def vdot3_plant_function(design, plant, controller=None) -> ca.Function:
    """Oracle: V3 (eq. 27) and its rate along the *actual* teacher plant, chain rule here.

    Unlike the product's ``vdot3_function`` the plant is not modelled by eq. (22):
    ``x_dot = plant.rhs`` with the unsaturated eq. (24) of ``controller`` (the design's own by
    default), and Omega is read off the plant (``r_dot - F_bar`` at ``delta = 0``). Returns
    ``(x, ref, A_hat, mem, theta_u_hat, A_star, theta_u_star) -> (v3, vdot3, alpha)``.
    """
    d_inf = design.replace(delta_max=math.inf)
    g = controller_graph(d_inf) if controller is None else controller(d_inf)
    s = g.symbols
    p = design.params
    A_star = ca.SX.sym("A_star", design.approximator.n_A)
    th_star = ca.SX.sym("theta_u_star", 3)
    x_dot = plant.rhs(s.x, g.law.delta_unsat, 0)
    ref_dot = ca.vertcat(s.ref[1], s.ref[2], 0)
    V = v3(g.law.E1, g.law.E2, A_star - s.A, s.theta_u - th_star,
           lambda1=p.lambda1, lambda2=p.lambda2)
    state = ca.vertcat(s.x, s.ref, s.A, s.theta_u)
    rate = ca.vertcat(x_dot, ref_dot, g.A_dot, g.theta_u_dot)
    Vdot = ca.mtimes(ca.jacobian(V, state), rate)
    omega = plant.rhs(s.x, 0, 0)[1] - plant.nominal_F(s.x)
    alpha = taylor_remainder(omega, g.omega_hat, g.domega_dA, s.A, A_star)
    return ca.Function("vdot3_plant", [s.x, s.ref, s.A, s.mem, s.theta_u, A_star, th_star],
                       [V, Vdot, alpha])


def _point(params, x, ref, A_star, A_hat, th_hat, mem, controller=None):
    design = paper_design(params=params)
    plant = matched_plant(design, A_star)
    f = vdot3_plant_function(design, plant, controller)
    _, _, alpha = f(x, ref, A_hat, mem, th_hat, A_star, np.zeros(3))
    th_star = np.array([abs(float(alpha)), 0.0, 0.0])  # delta_u* = |alpha|
    v, vd, alpha = (float(q) for q in f(x, ref, A_hat, mem, th_hat, A_star, th_star))
    E1 = x[0] - ref[0]
    E2 = x[1] + params.k1 * E1 - ref[1]
    return v, vd, alpha, E1, E2, th_star


mems = st.tuples(st.floats(-1, 1), st.floats(-1, 1)).map(np.array)


@settings(FAST, max_examples=150)
@given(controller_params(), yaw_states(), references(), teacher_weights(),
       estimator_weights(), theta_u_estimates(), mems)
def test_ideal_case_vdot3_is_negative_semidefinite(params, x, ref, A_star, A_hat, th_hat,
                                                   mem) -> None:
    v, vd, _, E1, E2, _ = _point(params, x, ref, A_star, A_hat, th_hat, mem)
    assert v >= 0
    rhs = -params.k1 * E1**2 - params.k2 * E2**2
    assert vd <= rhs + 1e-9 * (1 + abs(v) + abs(vd))


@settings(FAST, max_examples=80)
@given(controller_params(beta=None), yaw_states(), references(), teacher_weights(),
       estimator_weights(), theta_u_estimates(), mems)
def test_eq22_model_matches_the_actual_plant(params, x, ref, A_star, A_hat, th_hat,
                                             mem) -> None:
    """The derived V3_dot (plant written as eq. 22 with alpha) equals V3_dot along the
    actual teacher plant, with or without a boundary layer."""
    v, vd, alpha, *_ , th_star = _point(params, x, ref, A_star, A_hat, th_hat, mem)
    v2, vd2 = (float(q) for q in vdot3_function(paper_design(params=params))(
        x, ref, A_hat, mem, th_hat, A_star, th_star, alpha))
    assert v2 == v
    assert abs(vd2 - vd) <= 1e-8 * (1 + abs(vd) + abs(v))


@settings(FAST, max_examples=30)
@given(controller_params(), st.floats(-1.0, 1.0), st.floats(-0.5, 0.5), seeds(),
       teacher_weights())
def test_ideal_case_v3_never_increases_along_trajectories(params, dpsi, r0, seed,
                                                          A_star) -> None:
    from dataclasses import replace

    from srwnn.symbolic.scenarios.catalog import paper_scenario

    sc = replace(paper_scenario(False), psi0=2.0 + dpsi, r0=r0)
    res = check_continuous_decrease(paper_design(params=params), seed=seed % 10_000,
                                    A_star=A_star, scenario=sc, horizon=1.0, h=2e-3)
    assert res.figure <= res.data["allowed"], res.detail
    assert res.passed, res.detail  # and the measured V3_dot matches the derived one


def test_the_property_fails_for_a_flipped_law() -> None:
    """The property above is not vacuous: for the flipped eq. (25) hypothesis finds states
    where V3_dot > -K1 E1^2 - K2 E2^2 (no shrinking, to stay fast)."""

    @settings(FAST, max_examples=200, phases=(Phase.generate,))
    @given(controller_params(), yaw_states(), references(), teacher_weights(),
           estimator_weights(), theta_u_estimates(), mems)
    def flipped(params, x, ref, A_star, A_hat, th_hat, mem) -> None:
        v, vd, _, E1, E2, _ = _point(params, x, ref, A_star, A_hat, th_hat, mem,
                                      controller=flipped_adaptation_graph)
        assert vd <= -params.k1 * E1**2 - params.k2 * E2**2 + 1e-9 * (1 + abs(v) + abs(vd))

    with pytest.raises(AssertionError):
        flipped()


BASES = {
    "paper": lambda: paper_design(),
    "actuator-srwnn": lambda: actuator_design(srwnn_approximator()),
    "actuator-rbf": lambda: actuator_design(rbf_approximator()),
}


def _flipped_eq25(domega_dA, E2, Lambda_u, *, lambda1, lambda2):
    """Oracle of a wrong law: eqs. (25)-(26) typed here with the sign of eq. (25) flipped."""
    return -lambda1 * domega_dA * E2, lambda2 * ca.fabs(E2) * Lambda_u


def _design_point(data, base, adaptation=None):
    design = data.draw(designs(base), label="design")
    x, ref = data.draw(yaw_states(), label="x"), data.draw(references(), label="ref")
    A_hat = data.draw(network_weights(design), label="A_hat")
    A_star = data.draw(network_weights(design), label="A_star")
    mem = data.draw(memories(design), label="mem")
    th_hat = data.draw(theta_u_estimates(), label="theta_u_hat")
    alpha = data.draw(st.floats(-2.0, 2.0), label="alpha")
    loop = closed_loop(design, adaptation=adaptation)
    f = loop.function(("v3", "vdot3"))
    th_star = np.array([abs(alpha), 0.0, 0.0])  # delta_u* = |alpha| (Assumption 4)
    v, vd = (float(q) for q in f(x, ref, A_hat, mem, th_hat, A_star, th_star, alpha))
    p = design.params
    E1 = x[0] - ref[0]  # eq. (12); the oracle of eq. (14) below
    E2 = x[1] + p.k1 * E1 - ref[1]
    return v, vd, -p.k1 * E1**2 - p.k2 * E2**2


@pytest.mark.parametrize("key", list(BASES))
def test_ideal_case_decrease_holds_for_designs_drawn_around_any_base(key: str) -> None:
    base = BASES[key]()

    @settings(FAST, max_examples=40)
    @given(st.data())
    def check(data) -> None:
        v, vd, bound = _design_point(data, base)
        assert v >= 0
        assert vd <= bound + 1e-9 * (1 + abs(v) + abs(vd))

    check()


@pytest.mark.parametrize("key", ["actuator-srwnn", "actuator-rbf"])
def test_the_design_property_fails_for_a_flipped_law(key: str) -> None:
    base = BASES[key]()

    @settings(FAST, max_examples=200, phases=(Phase.generate,))
    @given(st.data())
    def flipped(data) -> None:
        v, vd, bound = _design_point(data, base, adaptation=_flipped_eq25)
        assert vd <= bound + 1e-9 * (1 + abs(v) + abs(vd))

    with pytest.raises(AssertionError):
        flipped()
