"""Fossen's reference model in closed form, the named manoeuvres and the wrapped heading error."""

import dataclasses
import math

import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.design import Design
from srwnn.symbolic.laws.control_law import backstepping_law
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.sway_yaw import sway_yaw_plant
from srwnn.symbolic.scenarios.catalog import SCENARIOS, get_scenario
from srwnn.symbolic.scenarios.reference import (
    ReferenceModel,
    SteadyTurn,
    StepSequence,
    reference_function,
    third_order_step,
)


def _refs(heading, horizon: float, dt: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(0.0, horizon, dt)
    R = np.asarray(reference_function(heading).map(t.size)(t[None, :]))
    return t, R


def test_step_response_is_the_filter_of_the_step() -> None:
    # oracle: scipy's step response of omega^3 / (s + omega)^3
    from scipy import signal

    w = 0.7
    t = np.linspace(0, 20, 401)
    _, y = signal.step(signal.lti([w**3], np.poly([-w, -w, -w])), T=t)
    tau = ca.SX.sym("tau")
    g = ca.Function("g", [tau], [third_order_step(tau, w)])
    np.testing.assert_allclose(np.asarray(g.map(t.size)(t[None, :])).ravel(), y, atol=1e-6)
    assert float(g(-1.0)) == 0.0


@pytest.mark.parametrize("size_deg", [5.0, 40.0, 180.0])
def test_steps_respect_the_rate_and_acceleration_limits(size_deg: float) -> None:
    model = ReferenceModel(omega=0.8, rate_max=math.radians(4), accel_max=math.radians(1.5))
    size = math.radians(size_deg)
    t, R = _refs(StepSequence(0.0, ((1.0, size),), model), 300.0, dt=0.02)
    assert np.max(np.abs(R[1])) <= model.rate_max * (1 + 1e-9)
    assert np.max(np.abs(R[2])) <= model.accel_max * (1 + 1e-3)
    assert R[0, -1] == pytest.approx(size, rel=1e-3)
    # and one limit is reached (the bandwidth is the largest allowed)
    assert max(np.max(np.abs(R[1])) / model.rate_max, np.max(np.abs(R[2])) / model.accel_max,
               model.step_bandwidth(size) / model.omega) > 0.99


def test_reference_is_twice_continuously_differentiable_at_a_step() -> None:
    t, R = _refs(StepSequence(0.0, ((1.0, 0.5),)), 3.0, dt=1e-4)
    assert np.max(np.abs(np.diff(R[2]))) < 1e-5  # no jump in psi_d_ddot


def test_turn_reaches_the_ordered_rate_within_the_limits() -> None:
    turn = SteadyTurn(rate=math.radians(5))
    t, R = _refs(turn, 100.0)
    assert R[1, -1] == pytest.approx(math.radians(5), rel=1e-6)
    assert np.max(np.abs(R[2])) <= turn.model.accel_max * (1 + 1e-3)


def test_reference_model_validates() -> None:
    with pytest.raises(ValueError, match="omega"):
        ReferenceModel(omega=0.0)
    with pytest.raises(ValueError, match="rate_max"):
        ReferenceModel(rate_max=math.nan)


@pytest.mark.parametrize("name", SCENARIOS)
def test_scenarios_start_on_their_reference(name: str) -> None:
    sc = get_scenario(name)
    assert get_scenario(name) is sc  # shared: the rollout caches stay warm
    ref = np.asarray(reference_function(sc.heading)(0.0)).ravel()
    assert sc.psi0 == pytest.approx(ref[0], abs=1e-12)
    if name != "paper":  # the paper's choice is r(0) = 0 (docs/paper-notes.md)
        assert sc.r0 == pytest.approx(ref[1], abs=1e-12)
        assert sc.horizon == 200.0 and not sc.disturbance
    assert get_scenario(name, disturbance=True).disturbance


def test_zigzag_switches_between_plus_and_minus_twenty_degrees() -> None:
    t, R = _refs(get_scenario("zigzag").heading, 200.0, dt=0.1)
    deg = np.degrees(R[0])
    assert deg.max() == pytest.approx(20.0, abs=0.5) and deg.min() == pytest.approx(-20, abs=0.5)
    with pytest.raises(ValueError, match="scenario must be one of"):
        get_scenario("figure-eight")


def test_steps_cross_plus_minus_pi() -> None:
    _, R = _refs(get_scenario("steps").heading, 60.0, dt=0.1)
    assert R[0].min() < math.pi < R[0].max()


def test_heading_error_is_wrapped_to_the_short_way() -> None:
    x, ref = ca.SX.sym("x", 2), ca.SX.sym("ref", 3)
    kw = dict(k1=0.5, k2=0.3, beta=0.7, F_bar=0, B_bar=1.7)
    e = ca.Function("e", [x, ref], [
        backstepping_law(x, ref, 0, ca.DM.zeros(3), wrap=True, **kw).E1,
        backstepping_law(x, ref, 0, ca.DM.zeros(3), wrap=False, **kw).E1])
    wrapped, raw = e([math.pi - 0.05, 0], [-math.pi + 0.05, 0, 0])
    assert float(wrapped) == pytest.approx(-0.1) and float(raw) == pytest.approx(2 * math.pi - 0.1)
    assert float(e([math.pi, 0], [0, 0, 0])[0]) == pytest.approx(math.pi)  # (-pi, pi]


def test_closed_loop_takes_the_short_way_across_pi() -> None:
    from srwnn.numeric.simulate.run import simulate

    # start on the reference of the steps scenario, but with the heading 2 pi lower: the same
    # compass heading. Wrapped, nothing happens; unwrapped, the vehicle turns a full circle.
    sc = dataclasses.replace(get_scenario("steps"), horizon=20.0)
    sc = dataclasses.replace(sc, psi0=sc.psi0 - 2 * math.pi)
    params = ControllerParams(delta_max=math.radians(15))
    wrapped = simulate(Design(params=params, plant=sway_yaw_plant()), sc)
    raw = simulate(Design(params=params, plant=sway_yaw_plant().replace(wrap_heading=False)), sc)
    assert abs(wrapped.E1[0]) < 1e-9 and np.max(np.abs(wrapped.E1)) < math.radians(90)
    assert raw.E1[0] == pytest.approx(-2 * math.pi) and raw.saturated[:20].all()
