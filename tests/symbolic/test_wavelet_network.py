import itertools

import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.networks.wavelet import ParameterLayout, draw_initial_weights, srwnn_function

from oracles import numpy_srwnn

SIZES = list(itertools.product([1, 2, 3], [1, 2, 3]))  # (N_i, N_w)


def random_case(ni, nw, seed, theta_scale=0.8):
    rng = np.random.default_rng(seed)
    lay = ParameterLayout(ni, nw)
    A = draw_initial_weights(lay, rng)
    A[lay.slices["theta"]] = rng.uniform(-theta_scale, theta_scale, lay.n_pairs)
    x = rng.uniform(-1.5, 1.5, ni)
    mem = rng.uniform(-0.6, 0.6, lay.n_pairs)
    return lay, A, x, mem


@pytest.mark.parametrize(("ni", "nw"), SIZES)
def test_output_and_memory_match_numpy_eqs_6_to_8(ni, nw):
    f = srwnn_function(ni, nw)
    for seed in range(5):
        lay, A, x, mem = random_case(ni, nw, seed)
        p = lay.unpack(A)
        y_ref, phi_ref = numpy_srwnn(
            x, mem.reshape(nw, ni), p["a"], p["m"], p["d"], p["theta"], p["w"]
        )
        y, mem_next, _ = f(x, mem, A)
        assert float(y) == pytest.approx(y_ref, abs=1e-12, rel=1e-12)
        np.testing.assert_allclose(
            np.asarray(mem_next).ravel(), phi_ref.ravel(), rtol=1e-12, atol=1e-12
        )


@pytest.mark.parametrize(("ni", "nw"), SIZES)
def test_truncated_gradient_is_central_difference_with_memory_held(ni, nw):
    f = srwnn_function(ni, nw)
    lay, A, x, mem = random_case(ni, nw, 7)
    _, _, g = f(x, mem, A)
    h = 1e-6
    fd = np.empty(lay.size)
    for i in range(lay.size):
        e = np.zeros(lay.size)
        e[i] = h
        fd[i] = (float(f(x, mem, A + e)[0]) - float(f(x, mem, A - e)[0])) / (2 * h)
    np.testing.assert_allclose(np.asarray(g).ravel(), fd, rtol=1e-6, atol=1e-8)


def run_sequence(f, A, xs, n_pairs, n_A, recurrent):
    mem = np.zeros(n_pairs)
    S = np.zeros((n_pairs, n_A))
    for x in xs:
        if recurrent:
            y, mem, g, S = f(x, mem, A, S)
            S = np.asarray(S)
        else:
            y, mem, g = f(x, mem, A)
        mem = np.asarray(mem).ravel()
    return float(y), np.asarray(g).ravel()


@pytest.mark.parametrize(("ni", "nw"), [(2, 1), (2, 2), (1, 3)])
def test_recurrent_gradient_matches_finite_differences_over_50_steps(ni, nw):
    # Wavelets centred on the input range, strong self-feedback: the memory matters.
    lay = ParameterLayout(ni, nw)
    rng = np.random.default_rng(11)
    q = lay.n_pairs
    A = lay.pack(
        a=rng.uniform(-1, 1, ni), m=rng.uniform(-0.3, 0.3, q), d=rng.uniform(0.6, 1.0, q),
        theta=rng.uniform(0.8, 1.5, q), w=rng.uniform(0.5, 1.0, nw),
    )
    xs = rng.uniform(-0.8, 0.8, (50, ni))
    rec = srwnn_function(ni, nw, gradient="recurrent")
    trunc = srwnn_function(ni, nw)
    _, g_rec = run_sequence(rec, A, xs, lay.n_pairs, lay.size, True)
    _, g_trunc = run_sequence(trunc, A, xs, lay.n_pairs, lay.size, False)
    h = 1e-6
    fd = np.empty(lay.size)
    for i in range(lay.size):
        e = np.zeros(lay.size)
        e[i] = h
        yp, _ = run_sequence(trunc, A + e, xs, lay.n_pairs, lay.size, False)
        ym, _ = run_sequence(trunc, A - e, xs, lay.n_pairs, lay.size, False)
        fd[i] = (yp - ym) / (2 * h)
    scale = np.linalg.norm(fd)
    assert np.linalg.norm(g_rec - fd) / scale <= 1e-6
    # The paper's truncated gradient misses the part that flows through the memory.
    assert np.linalg.norm(g_trunc - fd) / scale > 1e-3


def test_zero_theta_is_the_plain_wnn():
    ni, nw = 2, 2
    f = srwnn_function(ni, nw)
    lay, A, x, _ = random_case(ni, nw, 5)
    A[lay.slices["theta"]] = 0.0
    p = lay.unpack(A)
    y_wnn, _ = numpy_srwnn(x, np.zeros((nw, ni)), p["a"], p["m"], p["d"], p["theta"], p["w"])
    for mem in (np.zeros(lay.n_pairs), np.full(lay.n_pairs, 0.5), np.linspace(-1, 1, 4)):
        assert float(f(x, mem, A)[0]) == pytest.approx(y_wnn, abs=1e-14)


def test_layout_follows_eq_9():
    lay = ParameterLayout(2, 3)
    assert lay.size == 3 * 3 * 2 + 3 + 2
    names = lay.names()
    assert names[:2] == ["a_1", "a_2"]
    assert names[2:8] == ["m_11", "m_12", "m_21", "m_22", "m_31", "m_32"]
    assert names[8:10] == ["d_11", "d_12"]
    assert names[14:16] == ["theta_11", "theta_12"]
    assert names[-3:] == ["w_1", "w_2", "w_3"]
    # Each entry of A acts as the parameter its name says: bump m_21 and only wavelet 2,
    # input 1 moves.
    rng = np.random.default_rng(0)
    A = draw_initial_weights(lay, rng)
    views = lay.unpack(A)
    assert views["m"].shape == (3, 2)
    assert views["m"][1, 0] == A[names.index("m_21")]
    assert views["d"][2, 1] == A[names.index("d_32")]
    np.testing.assert_array_equal(lay.pack(**views), A)


def test_pack_and_unpack_refuse_wrong_lengths():
    lay = ParameterLayout(2, 1)
    with pytest.raises(ValueError, match="A must have length 9"):
        lay.unpack(np.zeros(8))
    with pytest.raises(ValueError, match="w must have 1 entries"):
        lay.pack(a=[0, 0], m=[0, 0], d=[1, 1], theta=[0, 0], w=[0, 0])
    with pytest.raises(ValueError, match="A must have length 9"):
        lay.unpack(ca.SX.sym("A", 3))


def test_function_signature_is_named_as_documented():
    f = srwnn_function(2, 1)
    assert f.name_in() == ["x", "mem", "A"]
    assert f.name_out() == ["y", "mem_next", "dy_dA"]
    assert f.size_out("dy_dA") == (9, 1)
    r = srwnn_function(2, 1, gradient="recurrent")
    assert r.name_in() == ["x", "mem", "A", "dmem_dA"]
    assert r.name_out() == ["y", "mem_next", "dy_dA", "dmem_next_dA"]
    assert r.size_in("dmem_dA") == (2, 9)


@pytest.mark.parametrize(
    ("args", "field"),
    [
        ((0, 1), "n_inputs"), ((2, 0), "n_wavelets"), ((2.5, 1), "n_inputs"),
        ((2, -3), "n_wavelets"),
    ],
)
def test_bad_sizes_are_refused(args, field):
    with pytest.raises(ValueError, match=field):
        srwnn_function(*args)


def test_bad_gradient_mode_is_refused():
    with pytest.raises(ValueError, match="gradient.*'exact'"):
        srwnn_function(2, 1, gradient="exact")


def test_initial_weights_follow_section_iv():
    lay = ParameterLayout(2, 4)
    A = draw_initial_weights(lay, 42)
    p = lay.unpack(A)
    assert np.all(np.abs(np.concatenate([p["a"], p["m"].ravel(), p["w"]])) <= 1)
    assert np.all(p["d"] > 0) and np.all(p["d"] <= 1)
    assert np.all(p["theta"] == 0)
    np.testing.assert_array_equal(A, draw_initial_weights(lay, np.random.default_rng(42)))
    assert not np.array_equal(A, draw_initial_weights(lay, 43))
    with pytest.raises(ValueError, match="d_min"):
        draw_initial_weights(lay, 0, d_min=0.0)
