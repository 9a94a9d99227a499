"""Baselines and input maps: the gain rules give their stated poles, each baseline tracks."""

import math

import casadi as ca
import numpy as np
import pytest

from srwnn.numeric.compare.baselines import simulate_baseline
from srwnn.numeric.compare.tables import run_metrics
from srwnn.numeric.simulate.run import simulate
from srwnn.symbolic.baselines import autopilots
from srwnn.symbolic.baselines.autopilots import (
    bandwidth,
    ismc_baseline,
    nominal_poles,
    nomoto_model,
    pid_baseline,
)
from srwnn.symbolic.baselines.backstepping import (
    no_network_design,
    rbf_approximator,
    rbf_design,
    wnn_approximator,
    wnn_design,
)
from srwnn.symbolic.controller import controller_graph
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.laws.control_law import backstepping_law
from srwnn.symbolic.networks.inputs import SKIPPED, get_input_map, srwnn_on, with_input_map
from srwnn.symbolic.networks.wavelet import ParameterLayout, srwnn_function
from srwnn.symbolic.plants.model import yaw_plant_model
from srwnn.symbolic.plants.remus_yaw import YawModel
from srwnn.symbolic.scenarios.compare import COMPARE_SCENARIOS

STEPS = COMPARE_SCENARIOS["gentle-steps"]


def _char_poly_close(poles, expected, tol=1e-9):
    # characteristic polynomials: robust to the double poles the rules place
    return np.allclose(np.real(np.poly(poles)), np.real(np.poly(expected)), rtol=tol, atol=tol)


def _nominal_design(a: float) -> Design:
    """A yaw design whose nominal model is ``r_dot = a r + 1.75 delta`` (any sign of a)."""
    model = YawModel(a, 0.0, 1.75)
    return paper_design().replace(plant=yaw_plant_model(model, model, name="test"))


@pytest.mark.parametrize("a", [-0.37, 0.0, 0.5])
def test_pid_rule_places_the_stated_poles(a):
    d = _nominal_design(a)
    w, zeta = bandwidth(d)
    pid = pid_baseline(d)
    roots = np.roots(np.polymul([1, 2 * zeta * w, w**2], [1, w / 10]))
    assert _char_poly_close(nominal_poles(pid), roots)


@pytest.mark.parametrize("a", [-0.37, 0.0, 0.5])
def test_ismc_rule_places_the_stated_poles(a):
    d = _nominal_design(a)
    lam = bandwidth(d)[0]
    assert _char_poly_close(nominal_poles(ismc_baseline(d)), [-lam, -lam, -5 * lam])


def test_a_wrong_pid_rule_is_caught(monkeypatch):
    d = paper_design()
    right = autopilots.pid_gains

    def wrong(nomoto, omega_n, zeta=1.0):  # forgets the plant's own damping in Kd
        g = right(nomoto, omega_n, zeta)
        return {**g, "Kd": g["Kd"] - nomoto.a / nomoto.B}

    monkeypatch.setattr(autopilots, "pid_gains", wrong)
    w, zeta = bandwidth(d)
    roots = np.roots(np.polymul([1, 2 * zeta * w, w**2], [1, w / 10]))
    assert not _char_poly_close(nominal_poles(pid_baseline(d)), roots, tol=1e-6)


def test_nomoto_of_the_remus_yaw_plant():
    nom = nomoto_model(paper_design().plant)
    # F_bar = -0.370 r, B_bar = 1.751 (symbolic/plants/remus_yaw.py): T_n = 2.70 s, K = 4.74 1/s
    assert nom.T == pytest.approx(2.7045, abs=1e-3)
    assert nom.K == pytest.approx(4.7355, abs=1e-3)


def test_backstepping_bandwidth_is_the_error_dynamics_one():
    p = paper_design().params
    E = np.array([[-p.k1, 1.0], [-1.0, -p.k2]])  # E1_dot, E2_dot of the nominal design
    w, _ = bandwidth(paper_design())
    assert w == pytest.approx(math.sqrt(np.linalg.det(E)))


def _rms_floor(scenario):
    res = simulate_baseline(pid_baseline(paper_design()), scenario)
    return float(np.degrees(np.sqrt(np.mean(res.psi_d ** 2))))  # error of doing nothing


@pytest.mark.parametrize("name", ["backstepping", "wnn", "rbf", "pid", "ismc"])
def test_each_baseline_tracks_the_yaw_plant(name):
    d = paper_design()
    ctrl = {"backstepping": no_network_design(d), "wnn": wnn_design(d),
            "rbf": rbf_design(d, ((-0.6, 0.6), (-0.1, 0.1))), "pid": pid_baseline(d),
            "ismc": ismc_baseline(d)}[name]
    res = (simulate(ctrl, STEPS, seed=0) if isinstance(ctrl, Design)
           else simulate_baseline(ctrl, STEPS))
    m = run_metrics(res.t, res.E1, res.delta, res.saturated, 10.0)
    bound = 15.0 if name == "wnn" else 3.0  # the WNN starts from random weights
    assert m["rms_deg"] < bound
    assert m["rms_deg"] < 0.5 * _rms_floor(STEPS)


def test_no_network_design_has_zero_output_and_no_weight_adaptation():
    g = controller_graph(no_network_design(paper_design()))
    f = ca.Function("f", [g.symbols.x, g.symbols.ref, g.symbols.A, g.symbols.theta_u],
                    [g.omega_hat, g.A_dot])
    y, A_dot = f([0.3, -0.1], [0.2, 0.1, 0.0], [0.7], [0.1, 0.2, 0.3])
    assert float(y) == 0.0 and float(A_dot) == 0.0


def test_wnn_is_the_srwnn_with_theta_zero():
    lay = ParameterLayout(2, 2)
    A = np.random.default_rng(3).uniform(0.2, 1.0, lay.size)
    A[lay.slices["theta"]] = 0.0
    keep = np.ones(lay.size, bool)
    keep[lay.slices["theta"]] = False
    x, mem = [0.4, -0.2], np.random.default_rng(4).normal(size=lay.n_pairs)
    y_full = srwnn_function(2, 2)(x, mem, A)[0]
    y_wnn = wnn_approximator(2).function(x, [], A[keep])[0]
    assert float(y_wnn) == pytest.approx(float(y_full), abs=1e-14)


def test_rbf_laws_come_out_as_lambda1_basis_E2():
    box = ((-1.0, 1.0), (-0.5, 0.5))
    d = paper_design().replace(approximator=rbf_approximator(box))
    g = controller_graph(d)
    s = g.symbols
    f = ca.Function("f", [s.x, s.ref, s.A, s.theta_u], [g.A_dot, g.law.E2])
    net = d.approximator.function
    x, ref, w = [0.3, 0.1], [0.2, 0.05, 0.0], np.linspace(-1, 1, 25)
    A_dot, E2 = f(x, ref, w, [0.0, 0.0, 0.0])
    basis = np.asarray(net(x, [], w)[2]).ravel()  # dy/dw = the basis functions
    oracle = d.params.lambda1 * basis * float(E2)  # eq. (25) for a linear-in-w network
    assert np.allclose(np.asarray(A_dot).ravel(), oracle, atol=1e-15)


def test_error_inputs_are_the_laws_E1_E2():
    d = paper_design(k1=0.8)
    inputs = get_input_map("e1-e2").inputs(d.params, d.plant)
    x, ref = ca.SX.sym("x", 2), ca.SX.sym("ref", 3)
    law = backstepping_law(x, ref, 0, ca.SX.zeros(3), k1=0.8, k2=0.3, beta=0.7, F_bar=0,
                           B_bar=1)
    f = ca.Function("f", [x, ref], [inputs(x, ref) - ca.vertcat(law.E1, law.E2)])
    assert np.allclose(np.asarray(f([1.0, 0.2], [0.3, 0.1, 0.0])), 0.0)


def test_error_inputs_wrap_on_a_wrapping_plant():
    d = paper_design()
    wrapped = get_input_map("e1-e2").inputs(d.params, d.plant.replace(wrap_heading=True))
    plain = get_input_map("e1-e2").inputs(d.params, d.plant)
    x, ref = ca.DM([2 * math.pi + 0.1, 0.0]), ca.DM([0.0, 0.0, 0.0])
    assert float(wrapped(x, ref)[0]) == pytest.approx(0.1)
    assert float(plain(x, ref)[0]) == pytest.approx(2 * math.pi + 0.1)


def test_input_map_designs_and_skipped_maps():
    d = paper_design()
    assert with_input_map(d, "psi-r") is d
    e = with_input_map(d, "e1-r")
    assert e.approximator.inputs.__name__ == "e1-r" and e.approximator.n_A == d.approximator.n_A
    assert srwnn_on("e1-e2", d.params, d.plant).n_inputs == 2
    for name, reason in SKIPPED.items():
        with pytest.raises(ValueError, match="not available"):
            get_input_map(name)
        assert reason
    with pytest.raises(ValueError, match="input map must be one of"):
        get_input_map("bogus")


def test_compass_inputs_wrap_the_heading_and_keep_r():
    d = paper_design()
    f = get_input_map("wpsi-r").inputs(d.params, d.plant)
    out = np.asarray(ca.evalf(f(ca.DM([3 * math.pi + 0.2, 0.05]), ca.DM.zeros(3)))).ravel()
    assert out == pytest.approx([-math.pi + 0.2, 0.05])
