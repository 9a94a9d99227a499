"""Law structures as a Design part (issue 17, item 2): registry, descriptions, the sampled
controller's limits and states, the C step with states."""

import dataclasses
import math

import numpy as np
import pytest

from srwnn.numeric.codegen.load import build_controller
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.laws.signals import aux_names
from srwnn.symbolic.laws.structures import LAWS, as_law, law_setting_names


def test_registry_settings_and_validation():
    assert set(LAWS) == {"backstepping", "command-filtered", "integral"}
    assert {"filter_omega", "yaw_rate_max", "rudder_rate", "integral_gain"} <= set(
        law_setting_names())
    assert as_law("command-filtered", rudder_rate=math.inf).rudder_rate == math.inf
    for kw in ({"filter_omega": math.inf}, {"yaw_rate_max": -1.0}, {"filter_zeta": 0.0}):
        with pytest.raises(ValueError, match=next(iter(kw))):
            as_law("command-filtered", **kw)
    with pytest.raises(ValueError, match="integral_gain"):
        as_law("integral", integral_gain=float("nan"))
    with pytest.raises(ValueError, match="not a setting"):
        as_law("integral", rudder_rate=1.0)
    with pytest.raises(ValueError, match="law must be"):
        as_law("nowhere")


def test_default_law_keeps_the_description_and_others_are_named():
    d = paper_design()
    assert "law" not in d.describe()
    cfb = d.replace(law="command-filtered", rudder_rate=0.5)
    assert cfb.describe()["law"]["rudder_rate"] == 0.5
    assert cfb.describe()["law"]["yaw_rate_max"] == 0.35
    assert cfb.fingerprint() != d.fingerprint()
    for law in ("command-filtered", "integral"):
        e = d.replace(law=law)
        assert Design.deserialize(e.serialize()).fingerprint() == e.fingerprint()


def _points(design, n=40, seed=0):
    f = controller_step_function(design)
    rng = np.random.default_rng(seed)
    net = design.approximator
    for _ in range(n):
        yield f, [rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 3), net.init(rng),
                  rng.uniform(-1, 1, net.n_mem), rng.uniform(0, 2, 3),
                  rng.uniform(-0.4, 0.4, len(aux_names(design)))]


def test_command_filter_limits_the_rudder_magnitude_and_rate():
    d = paper_design(delta_max=0.3).replace(law="command-filtered", rudder_rate=0.5)
    assert aux_names(d) == ("x2c", "x2c_dot", "xi1", "xi2", "delta")
    for f, pt in _points(d):
        out = [np.asarray(v).ravel() for v in f(*pt)]
        delta, aux_next, prev = float(out[0][0]), out[-1], pt[-1][4]
        if abs(prev) <= 0.3:  # from inside the limit the command stays inside it
            assert abs(delta) <= 0.3 + 1e-12
        assert abs(delta - prev) <= 0.5 * 0.1 + 1e-12  # rate limit over one sample
        assert aux_next[4] == delta  # the filter's state is the applied command


def test_filter_euler_step_must_be_stable():
    with pytest.raises(ValueError, match="filter_omega"):
        controller_step_function(paper_design().replace(law="command-filtered",
                                                        filter_omega=25.0))


def test_integral_is_held_when_saturated_and_pushing():
    d = paper_design(delta_max=0.05).replace(law="integral", integral_gain=0.5)
    held = moved = 0
    for f, pt in _points(d, 60):
        out = [np.asarray(v).ravel() for v in f(*pt)]
        chi, chi_next = pt[-1][0], out[-1][0]
        if abs(out[0][0]) >= 0.05 - 1e-12 and chi_next == chi:
            held += 1
        elif chi_next != chi:
            moved += 1
    assert held > 0 and moved > 0


@pytest.mark.parametrize("law", ["command-filtered", "integral"])
def test_compiled_step_with_states_equals_the_graph(law):
    d = paper_design().replace(law=law)
    ctrl = build_controller(d)
    for f, pt in _points(d, 5):
        want = [np.asarray(v).ravel() for v in f(*pt)]
        got = ctrl.step(*pt[:5], aux=pt[5])
        assert got[0] == pytest.approx(float(want[0][0]), abs=1e-12)
        assert np.allclose(got[-1], want[-1], atol=1e-12)
    with pytest.raises(ValueError, match="aux"):
        ctrl.step(*pt[:5])


def test_tuning_kernel_keeps_the_integral_gain_free():
    import dataclasses

    from srwnn.numeric.simulate.run import initial_state, simulate
    from srwnn.numeric.tuning.gains import gain_value, searched_gains
    from srwnn.numeric.tuning.kernel import kernel_spec, load_kernel
    from srwnn.symbolic.scenarios.catalog import paper_scenario

    d = paper_design().replace(law="integral", integral_gain=0.3)
    sc = dataclasses.replace(paper_scenario(), horizon=10.0)
    names = searched_gains(d)
    assert "integral_gain" in names
    kern = load_kernel(kernel_spec(d, sc, names))
    z0 = initial_state(d, sc, 1)[0][None, :]
    for kI in (0.3, 0.05):
        p = np.array([[gain_value(d.replace(integral_gain=kI), n) for n in names]])
        out = kern.run(z0, p, np.arange(100) * 0.1)
        want = float(np.sum(simulate(d.replace(integral_gain=kI), sc, seed=1).E1 ** 2))
        assert out[0, 0] == pytest.approx(want, rel=1e-12)


def _round_trip_cases():
    from srwnn.symbolic.networks.inputs import with_input_map
    from srwnn.symbolic.plants.library import get_plant

    sway = paper_design().replace(plant=get_plant("sway-yaw"))
    return {
        "command-filtered, sigma, limits off": paper_design(modification="sigma").replace(
            law="command-filtered", yaw_rate_max=float("inf"), rudder_rate=float("inf")),
        "integral on a wrapping plant": sway.replace(law="integral", integral_gain=0.2),
        "(r, delta_prev)": with_input_map(sway, "r-delta_prev"),
        "(v, r)": with_input_map(sway, "v-r"),
        "command-filtered, (r, delta_prev)": with_input_map(
            paper_design().replace(law="command-filtered"), "r-delta_prev"),
    }


@pytest.mark.parametrize("name", list(_round_trip_cases()))
def test_serialize_round_trips_every_law_and_input_map(name: str) -> None:
    """The same fingerprint and description, and the rebuilt design runs the same loop."""
    import srwnn
    from srwnn.symbolic.scenarios.catalog import get_scenario

    d = _round_trip_cases()[name]
    r = Design.deserialize(d.serialize(), init=d.approximator.init)
    assert r.fingerprint() == d.fingerprint() and r.describe() == d.describe()
    sc = dataclasses.replace(get_scenario("zigzag"), horizon=20.0)
    assert srwnn.simulate(r, sc, seed=0).mse == srwnn.simulate(d, sc, seed=0).mse


def test_a_law_setting_is_in_the_fingerprint() -> None:
    d = paper_design().replace(law="command-filtered")
    prints = {d.fingerprint(), d.replace(rudder_rate=1.0).fingerprint(),
              d.replace(yaw_rate_max=float("inf")).fingerprint(),
              d.replace(filter_zeta=0.9).fingerprint(),
              paper_design().replace(law="integral").fingerprint(),
              paper_design().replace(law="integral", integral_gain=0.2).fingerprint()}
    assert len(prints) == 6
    assert d.fingerprint() == paper_design().replace(law="command-filtered",
                                                     filter_omega=5.0).fingerprint()
