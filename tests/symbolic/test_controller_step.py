import math

import numpy as np
import pytest

from srwnn.symbolic.controller import controller_rates_function, controller_step_function
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.networks.approximator import srwnn_approximator, srwnn_parameter_layout

from oracles import eq24, numpy_srwnn, remus_F


def linear_F(r):
    return -0.36975 * r


def random_point(rng, design):
    lay = srwnn_parameter_layout(design.approximator)
    A = design.approximator.init(rng)
    A[lay.slices["theta"]] = rng.uniform(-0.5, 0.5, lay.n_pairs)
    return (
        rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 3), A, rng.uniform(-0.5, 0.5, lay.n_pairs),
        rng.uniform(0, 2, 3), lay,
    )


@pytest.mark.parametrize("n_wavelets", [1, 2])
@pytest.mark.parametrize("beta", [0.7, 0.0])
@pytest.mark.parametrize(("split", "f_bar"), [("linear", linear_F), ("exact", remus_F)])
def test_delta_equals_eq_24_at_random_points(n_wavelets, beta, split, f_bar):
    design = paper_design(split, n_wavelets=n_wavelets, beta=beta, delta_max=math.inf)
    step = controller_step_function(design)
    rng = np.random.default_rng(1)
    for _ in range(50):
        x, ref, A, mem, theta_u, lay = random_point(rng, design)
        p = lay.unpack(A)
        omega_hat, _ = numpy_srwnn(x, mem.reshape(n_wavelets, 2), p["a"], p["m"], p["d"],
                                   p["theta"], p["w"])
        expected = eq24(x, ref, omega_hat, theta_u, k1=0.5, k2=0.3, beta=beta, f_bar=f_bar,
                        b_bar=1.75094)
        delta = float(step(x, ref, A, mem, theta_u)[0])
        assert delta == pytest.approx(expected, rel=1e-4, abs=1e-9)


def test_sampled_update_is_an_euler_step_of_eqs_25_26():
    design = paper_design(delta_max=math.inf)
    step = controller_step_function(design)
    rates = controller_rates_function(design)
    rng = np.random.default_rng(2)
    x, ref, A, mem, theta_u, _ = random_point(rng, design)
    _, A_next, mem_next, th_next = step(x, ref, A, mem, theta_u)
    _, A_dot, th_dot, mem_next_c = rates(x, ref, A, mem, theta_u)
    np.testing.assert_allclose(np.asarray(A_next).ravel(), A + 0.1 * np.asarray(A_dot).ravel())
    np.testing.assert_allclose(np.asarray(th_next).ravel(),
                               theta_u + 0.1 * np.asarray(th_dot).ravel())
    np.testing.assert_allclose(np.asarray(mem_next).ravel(), np.asarray(mem_next_c).ravel())
    # eq. (26) by hand: lambda2 |E2| [1, |x1|, |x2|]
    E2 = x[1] + 0.5 * (x[0] - ref[0]) - ref[1]
    np.testing.assert_allclose(np.asarray(th_dot).ravel(),
                               0.01 * abs(E2) * np.array([1, abs(x[0]), abs(x[1])]))


def test_saturation_clips_to_delta_max():
    design = paper_design(delta_max=0.5)
    free = controller_step_function(design.replace(delta_max=math.inf))
    step = controller_step_function(design)
    rng = np.random.default_rng(3)
    seen_clip = 0
    for _ in range(100):
        x, ref, A, mem, theta_u, _ = random_point(rng, design)
        d_free = float(free(x, ref, A, mem, theta_u)[0])
        d = float(step(x, ref, A, mem, theta_u)[0])
        assert d == pytest.approx(max(-0.5, min(0.5, d_free)), abs=1e-15)
        seen_clip += abs(d_free) > 0.5
    assert seen_clip > 10


def test_step_signature_and_recurrent_variant():
    f = controller_step_function(paper_design())
    assert f.name_in() == ["x", "ref", "A", "mem", "theta_u"]
    assert f.name_out() == ["delta", "A_next", "mem_next", "theta_u_next"]
    r = controller_step_function(paper_design(gradient="recurrent"))
    assert r.name_in()[-1] == "dmem_dA" and r.name_out()[-1] == "dmem_dA_next"
    assert r.size_in("dmem_dA") == (2, 9)


def test_below_the_edge_a_params_is_not_a_design():
    from srwnn.symbolic.params import ControllerParams

    with pytest.raises(ValueError, match="must be a Design"):
        controller_step_function(ControllerParams())


def test_recurrent_step_with_zero_sensitivity_equals_truncated():
    # With d(mem)/dA = 0 (the start) both gradient modes give the same update.
    d = paper_design()
    trunc = controller_step_function(d)
    rec = controller_step_function(d.replace(approximator=srwnn_approximator(1, "recurrent")))
    rng = np.random.default_rng(4)
    x, ref, A, mem, theta_u, lay = random_point(rng, d)
    a = trunc(x, ref, A, mem, theta_u)
    b = rec(x, ref, A, mem, theta_u, np.zeros((lay.n_pairs, lay.size)))
    for u, v in zip(a, b[:4], strict=True):
        np.testing.assert_allclose(np.asarray(u), np.asarray(v), rtol=1e-14)
