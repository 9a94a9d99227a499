"""The order-n strict-feedback law (issue 18): the plant's checks, the design factory, the
n = 2 case against the paper's controller, the laws solved from V_n, the sizes it gives."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

import srwnn
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.laws.strict_feedback.derivation import derive_strict_feedback_laws
from srwnn.symbolic.laws.strict_feedback.design import paper_as_strict_feedback
from srwnn.symbolic.plants.strict_feedback import StrictFeedbackPlant, chain_plant
from srwnn.symbolic.scenarios.reference import reference_derivatives


def _chain(n: int = 3, **kw) -> srwnn.Design:
    return srwnn.backstepping_design(chain_plant(n, x0=[0.3] + [0.0] * (n - 1)), [1.0] * n,
                                     {n: srwnn.srwnn_approximator(1, n_inputs=n)}, **kw)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"f": [lambda x: x[1], lambda x: 0.0], "g": [lambda x: 1.0, lambda x: 1.0]},
     r"f\[1\] \(step 1\) must depend on x_1..x_1 only.*reads x_2"),
    ({"f": [lambda x: 0.0, lambda x: 0.0], "g": [lambda x: x[1], lambda x: 1.0]},
     r"g\[1\] \(step 1\)"),
    ({"f": [lambda x: 0.0, lambda x: 0.0], "g": [lambda x: 1.0, lambda x: 1.0],
      "nominal_f": [lambda x: x[1], lambda x: 0.0]}, r"nominal_f\[1\] \(step 1\)"),
    ({"f": [lambda x: 0.0], "g": [lambda x: 1.0]}, "between 2 and"),
    ({"f": [lambda x: 0.0, lambda x: 0.0], "g": [lambda x: 1.0]}, "g must have 2"),
    ({"f": [lambda x: 0.0, lambda x: 0.0], "g": [lambda x: 1.0, lambda x: 0.0]},
     r"g\[2\] \(step 2\) must be nonzero"),
    ({"f": [lambda x: 0.0, "no"], "g": [lambda x: 1.0, lambda x: 1.0]},
     r"f\[2\] \(step 2\) must be callable"),
    ({"f": [lambda x: 0.0, lambda x: x], "g": [lambda x: 1.0, lambda x: 1.0]},
     r"f\[2\] \(step 2\) must return a scalar"),
    ({"f": [lambda x: 0.0, lambda x: 0.0], "g": [lambda x: 1.0, lambda x: 1.0],
      "u_max": -1.0}, "u_max must be positive"),
    ({"f": [lambda x: 0.0, lambda x: 0.0], "g": [lambda x: 1.0, lambda x: 1.0],
      "x0": [0.0, math.nan]}, "x0 must be finite"),
])
def test_plant_refuses_what_is_not_strict_feedback(kwargs, match) -> None:
    with pytest.raises(ValueError, match=match):
        StrictFeedbackPlant(**kwargs)


def test_plant_rhs_is_the_form() -> None:
    p = StrictFeedbackPlant([lambda x: -x[0], lambda x: x[0] * x[1]],
                            [lambda x: 2.0, lambda x: 1.0 + x[0] ** 2], u_max=0.5)
    xd = np.asarray(p.rhs([1.0, 2.0], 3.0, 0.0)).ravel()  # u saturates at 0.5
    assert xd.tolist() == [-1.0 + 2.0 * 2.0, 2.0 + 2.0 * 0.5]
    assert p.order == 2 and p.disturbance_gain().tolist() == [0.0, 1.0]


@pytest.mark.parametrize(("call", "match"), [
    (lambda p: srwnn.backstepping_design(p, [1.0]), "gains must have 3"),
    (lambda p: srwnn.backstepping_design(p, [1.0] * 3, {4: srwnn.srwnn_approximator()}),
     "keys must be steps 1..3"),
    (lambda p: srwnn.backstepping_design(p, [1.0] * 3, {3: srwnn.srwnn_approximator()}),
     r"approximators\[3\].*fed x_1..x_3"),
    (lambda p: srwnn.backstepping_design(
        p, [1.0] * 3, {2: srwnn.srwnn_approximator(1, "recurrent")}), "truncated"),
    (lambda p: srwnn.backstepping_design(p, [1.0, -1.0, 1.0]), r"gains\[2\] \(K_2\)"),
    (lambda p: srwnn.backstepping_design(p, [1.0] * 3).replace(modification="sigma"),
     "modification must be 'none'"),
    (lambda p: srwnn.backstepping_design(p, [1.0] * 3).replace(
        approximator=srwnn.srwnn_approximator()), "approximator"),
    (lambda p: srwnn.paper_design().replace(plant=p), "plant must be a PlantModel"),
])
def test_design_refuses_parts_it_cannot_run(call, match) -> None:
    with pytest.raises(ValueError, match=match):
        call(chain_plant(3))


def test_n2_is_the_paper_controller() -> None:
    paper, sf = srwnn.paper_design(), paper_as_strict_feedback()
    fp, fs = controller_step_function(paper), controller_step_function(sf)
    rng = np.random.default_rng(4)
    for _ in range(3):
        args = [rng.normal(size=2), rng.normal(size=3), paper.approximator.init(rng),
                0.1 * rng.normal(size=2), rng.random(3)]
        for a, b in zip(fp(*args), fs(*args), strict=True):
            np.testing.assert_allclose(np.asarray(b), np.asarray(a), rtol=1e-12, atol=1e-14)


def test_laws_from_vn_are_eqs_25_26_at_every_step() -> None:
    # oracle typed from the statement: A_i' = lambda1 z_i dOmega_i/dA_i, theta_i' =
    # lambda2 |z_i| [1, |x_1|..|x_i|]
    d = srwnn.backstepping_design(
        chain_plant(3), [1.0, 2.0, 3.0],
        {2: srwnn.srwnn_approximator(1, n_inputs=2), 3: srwnn.srwnn_approximator(1, n_inputs=3)},
        params=srwnn.ControllerParams(lambda1=0.3, lambda2=0.7))
    laws = derive_strict_feedback_laws(d)
    cl = laws.closed
    chain = cl.chain
    law = d.law
    w, th = law.weight_slices(), law.theta_slices()
    subs = [laws.rate_A, laws.rate_theta]
    vals = [laws.A_hat_dot, laws.theta_u_hat_dot]
    oracle_A, oracle_T = [], []
    for i, _ in law.steps:
        z = ca.substitute([chain.z[i - 1]], subs, vals)[0]
        oracle_A.append(0.3 * z * chain.taylor[i])
        oracle_T.append(0.7 * ca.fabs(z) * ca.vertcat(1, *[ca.fabs(cl.symbols.x[k])
                                                           for k in range(i)]))
    s = cl.symbols
    f = ca.Function("f", [s.x, s.ref, s.A_hat, s.mem, s.theta_u_hat],
                    [laws.A_hat_dot - ca.vertcat(*oracle_A),
                     laws.theta_u_hat_dot - ca.vertcat(*oracle_T)])
    rng = np.random.default_rng(0)
    for _ in range(3):
        out = f(rng.normal(size=3), rng.normal(size=4), d.approximator.init(rng),
                rng.normal(size=d.approximator.n_mem), rng.random(law.n_theta(d)))
        assert max(float(np.max(np.abs(np.asarray(o)))) for o in out) < 1e-12
    assert w[3][0].start == d.law.steps[0][1].n_A and th[3].start == 3


def test_sizes_reference_and_identity() -> None:
    d = _chain(4)
    sl = state_layout(d)
    assert (sl.n_x, sl.n_theta, sl.n_A) == (4, 5, d.approximator.n_A)
    step = controller_step_function(d)
    assert step.numel_in(0) == 4 and step.numel_in(1) == 5
    t = ca.SX.sym("t")
    ref = ca.Function("r", [t], [reference_derivatives(t, lambda s: ca.sin(2 * s), 4)])
    assert np.allclose(np.asarray(ref(0.3)).ravel(),
                       [math.sin(0.6), 2 * math.cos(0.6), -4 * math.sin(0.6),
                        -8 * math.cos(0.6), 16 * math.sin(0.6)])
    assert d.describe()["law"]["order"] == 4
    # eq. (24) is not named: the paper's description and fingerprint are what they were
    assert "law" not in srwnn.paper_design().describe()
    assert d.law.kind == "strict-feedback" and srwnn.paper_design().law.kind == "heading"
    other = srwnn.backstepping_design(d.plant, [2.0, 1.0, 1.0, 1.0],
                                      {4: srwnn.srwnn_approximator(1, n_inputs=4)})
    assert other.fingerprint() != d.fingerprint()


def test_simulate_and_c_backend_agree_and_track() -> None:
    d = _chain(3)
    sc = srwnn.Scenario(name="sine", disturbance=False, horizon=10.0,
                        heading=lambda t: 0.3 * ca.sin(0.5 * t))
    r = srwnn.simulate(d, sc)
    rc = srwnn.simulate(d, sc, backend="c")
    assert np.max(np.abs(r.E1 - rc.E1)) < 1e-9
    assert r.psi[0] == 0.3  # the plant's x0, not the scenario's psi0
    assert r.mse < 0.05


def test_dsc_runs_with_filters_in_memory() -> None:
    d = _chain(3, derivatives="dsc", filter_tau=0.05)
    assert d.approximator.n_mem == srwnn.srwnn_approximator(1, n_inputs=3).n_mem + 2
    sc = srwnn.Scenario(name="sine", disturbance=False, horizon=10.0,
                        heading=lambda t: 0.3 * ca.sin(0.5 * t))
    assert srwnn.simulate(d, sc).mse < 0.05


def test_serialize_round_trip_keeps_the_fingerprint() -> None:
    from srwnn.symbolic.plants.remus_depth import remus_depth_plant

    designs = [_chain(3), paper_as_strict_feedback(),
               srwnn.backstepping_design(remus_depth_plant(), [0.2, 0.6, 1.0]),
               _chain(3, derivatives="dsc")]
    for d in designs:
        back = srwnn.Design.deserialize(d.serialize())
        assert back.fingerprint() == d.fingerprint() and back.law.order == d.law.order
    text = designs[0].serialize().replace('"gains": [1.0, 1.0, 1.0]', '"gains": [2.0, 1.0, 1.0]')
    with pytest.raises(ValueError, match="fingerprint"):
        srwnn.Design.deserialize(text)
