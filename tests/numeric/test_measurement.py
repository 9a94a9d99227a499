"""The sampled loop's sensor effects: the in-graph noise generator, the delay, the true E1."""

import dataclasses

import casadi as ca
import numpy as np
import pytest

from srwnn.numeric.simulate.measurement import (
    RNG_MODULUS,
    Measurement,
    next_draw,
    noise_seed,
    read,
    standard_normal,
    start,
)
from srwnn.numeric.simulate.rollout import controller_outputs_function, sampled_step_function
from srwnn.numeric.simulate.run import initial_state, simulate
from srwnn.numeric.state import RNG_STATE, state_layout, state_names
from srwnn.symbolic.controller import controller_graph
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.scenarios.catalog import paper_scenario
from srwnn.symbolic.scenarios.reference import reference_triple

SHORT = dataclasses.replace(paper_scenario(), horizon=5.0)


def test_generator_is_minstd_exactly():
    # oracle: Park-Miller-Stockmeyer in Python integers
    s, ref = ca.SX.sym("s"), []
    f = ca.Function("g", [s], list(next_draw(s)))
    state, v = 12345, 12345.0
    for _ in range(50):
        state = 48271 * state % 2147483647
        ref.append(state)
    got = []
    for _ in range(50):
        v = float(f(v)[0])
        got.append(v)
    assert got == [float(x) for x in ref]


def test_standard_normal_statistics():
    s = ca.SX.sym("s")
    w, s2 = standard_normal(s)
    draws, v = [], noise_seed(7)
    g = ca.Function("n", [s], [w, s2])
    for _ in range(4000):
        a, v = (float(x) for x in g(v))
        draws.append(a)
    arr = np.array(draws)
    assert abs(arr.mean()) < 0.06 and abs(arr.std() - 1.0) < 0.05


def test_read_delays_and_adds_noise_to_r_only():
    y = ca.SX.sym("y", 2)
    st = ca.SX.sym("st", 3)
    rd, nxt = read(Measurement(noise_r=0.1, delay=1), y, st)
    f = ca.Function("r", [y, st], [rd, nxt])
    reading, new = (np.asarray(v).ravel() for v in f([1.0, 2.0], [3.0, 4.0, 99.0]))
    assert reading.tolist() == [3.0, 4.0]  # last sample's reading
    assert new[0] == 1.0 and new[1] != 2.0 and 1 <= new[2] < RNG_MODULUS  # noisy r stored
    rd0, _ = read(Measurement(), y, ca.SX(0, 1))
    assert ca.is_equal(rd0, y)


@pytest.mark.parametrize("kw", [{"noise_r": -1.0}, {"delay": 2}, {"delay": True},
                                {"noise_r": float("nan")}])
def test_bad_measurement_names_field(kw):
    with pytest.raises(ValueError, match="noise_r|delay"):
        Measurement(**kw)


def test_noise_needs_a_seed_and_seeds_are_in_range():
    with pytest.raises(ValueError, match="seed"):
        start(Measurement(noise_r=0.1), np.zeros(2), None)
    assert all(1 <= noise_seed(k, 3) < RNG_MODULUS for k in range(20))
    with pytest.raises(ValueError, match="seed"):
        noise_seed(-1)


def test_delayed_controller_reads_the_previous_sample():
    d = paper_design()
    meas = Measurement(delay=1)
    f = sampled_step_function(d, SHORT, measurement=meas)
    z0 = initial_state(d, SHORT, 0, measurement=meas)[0]
    lay = state_layout(d, meas)
    z = np.array(z0)
    z[lay.slices["meas"]] = [1.9, 0.05]  # what was read last sample
    _, log = f(z, 0.3)
    ctrl = controller_outputs_function(controller_graph(d))
    x, A, mem, th = (z[lay.slices[k]] for k in ("x", "A", "mem", "theta_u"))
    t = ca.SX.sym("t")
    ref = np.asarray(ca.Function("r", [t], [reference_triple(t, SHORT.heading)])(0.3))
    out = dict(zip(ctrl.name_out(), ctrl([1.9, 0.05], ref, A, mem, th), strict=True))
    log = np.asarray(log).ravel()
    assert log[2] == float(out["delta"])  # the delayed reading's command
    # the log's E1 is the true heading error, not the one the controller read
    assert log[4] == pytest.approx(x[0] - ref.ravel()[0])


def test_vm_equals_c_with_noise_and_delay_and_rng_is_not_divergence():
    meas = Measurement(noise_r=0.02, delay=1)
    a = simulate(paper_design(), SHORT, seed=2, measurement=meas)
    b = simulate(paper_design(), SHORT, seed=2, measurement=meas, backend="c")
    assert np.array_equal(a.delta, b.delta) and np.array_equal(a.E1, b.E1)
    assert RNG_STATE in state_names(paper_design(), meas)  # ~2^31, yet no DivergenceError
    exact = simulate(paper_design(), SHORT, seed=2)
    assert not np.array_equal(exact.delta, a.delta)
