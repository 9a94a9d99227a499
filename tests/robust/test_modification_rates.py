"""The modified adaptation laws against hand-written oracles (issue 9, item 1).

The oracle has its own SRWNN (tests/_support/oracles.numpy_srwnn), its own gradient by
central finite differences, and the laws typed from the issue; the product's rates come from
``controller_rates_function`` (laws solved from V3 plus symbolic/laws/modifications.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from srwnn.symbolic.controller import controller_rates_function
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.laws.modifications import as_modification
from srwnn.symbolic.networks.approximator import srwnn_parameter_layout
from tests._support.oracles import numpy_srwnn

EPS = 0.1  # the projection's boundary layer, stated in docs (PROJECTION_EPS)
D_MIN = 0.05


def _omega(A, x, mem, nw):
    ni, nq = 2, 2 * nw
    a = A[:ni]
    m = A[ni:ni + nq].reshape(nw, ni)
    d = A[ni + nq:ni + 2 * nq].reshape(nw, ni)
    th = A[ni + 2 * nq:ni + 3 * nq].reshape(nw, ni)
    w = A[ni + 3 * nq:]
    return numpy_srwnn(x, mem.reshape(nw, ni), a, m, d, th, w)[0]


def _fd_gradient(A, x, mem, nw, h=1e-6):
    g = np.zeros_like(A)
    for i in range(A.size):
        e = np.zeros_like(A)
        e[i] = h
        g[i] = (_omega(A + e, x, mem, nw) - _omega(A - e, x, mem, nw)) / (2 * h)
    return g


def _proj(theta, y, c, h):
    """Lavretsky & Gibson, typed from the issue with its two branches."""
    u = theta - c
    f = ((1 + EPS) * u @ u - h**2) / (EPS * h**2)
    grad = 2 * (1 + EPS) * u / (EPS * h**2)
    if f > 0 and y @ grad > 0:
        return y - np.outer(grad, grad) @ y * f / (grad @ grad)
    return y


#: The settings of each modification in the test (none of them its default).
SETTINGS = {"none": {}, "sigma": {"sigma1": 0.7, "sigma2": 1.3},
            "e": {"sigma1": 0.7, "sigma2": 1.3},
            "projection": {"weight_bound": 1.6, "theta_u_max": 0.8},
            "deadzone": {"deadzone": 0.2}}


def oracle(design: Design, x, ref, A, mem, th):
    p, m = design.params, design.modification
    nw = srwnn_parameter_layout(design.approximator).n_wavelets
    E1 = x[0] - ref[0]
    E2 = x[1] - (-p.k1 * E1 + ref[1])
    lam_u = np.array([1.0, abs(x[0]), abs(x[1])])
    g = _fd_gradient(A, x, mem, nw)
    l1, l2 = p.lambda1, p.lambda2
    y_A, y_t = l1 * g * E2, l2 * abs(E2) * lam_u
    if m.name == "none":
        return y_A, y_t
    if m.name == "sigma":
        return l1 * (g * E2 - m.sigma1 * A), l2 * (abs(E2) * lam_u - m.sigma2 * th)
    if m.name == "e":
        return l1 * (g * E2 - m.sigma1 * abs(E2) * A), l2 * abs(E2) * (lam_u - m.sigma2 * th)
    if m.name == "deadzone":
        k = min(max(abs(E2) / m.deadzone - 1, 0), 1)
        return k * y_A, k * y_t
    nq = 2 * nw
    d_idx = list(range(2 + nq, 2 + 2 * nq))
    rest = [i for i in range(A.size) if i not in d_idx]
    out = np.empty_like(A)
    out[rest] = _proj(A[rest], y_A[rest], 0.0, m.weight_bound)
    lo, hi = D_MIN, m.weight_bound
    for i in d_idx:
        out[i] = _proj(A[i:i + 1], y_A[i:i + 1], (lo + hi) / 2, (hi - lo) / 2)[0]
    tm = m.theta_u_max
    out_t = np.array([_proj(th[i:i + 1], y_t[i:i + 1], 0.0, tm)[0] for i in range(3)])
    return out, out_t


@pytest.mark.parametrize("mod", ["none", "sigma", "e", "projection", "deadzone"])
@pytest.mark.parametrize("nw", [1, 2])
def test_rates_equal_the_stated_laws(mod, nw):
    rng = np.random.default_rng(3 + nw)
    design = paper_design(n_wavelets=nw, modification=mod, lambda1=0.3, lambda2=0.2,
                          **SETTINGS[mod])
    f = controller_rates_function(design)
    n_A = f.numel_in(2)
    active = 0
    for _ in range(40):
        x = rng.uniform(-1, 1, 2)
        ref = rng.uniform(-1, 1, 3)
        A = rng.uniform(-0.6, 0.6, n_A)
        A[2 + 2 * nw:2 + 4 * nw] = rng.uniform(0.04, 1.6, 2 * nw)  # dilations, some at d_min
        mem = rng.uniform(-0.5, 0.5, 2 * nw)
        th = rng.uniform(-0.8, 0.8, 3)
        _, A_dot, th_dot, _ = f(x, ref, A, mem, th)
        want_A, want_t = oracle(design, x, ref, A, mem, th)
        np.testing.assert_allclose(np.asarray(A_dot).ravel(), want_A, rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(np.asarray(th_dot).ravel(), want_t, rtol=1e-6, atol=1e-9)
        base_A, _ = oracle(design.replace(modification="none"), x, ref, A, mem, th)
        active += not np.allclose(want_A, base_A)
    if mod != "none":
        assert active > 0  # the modification did act at some of the points


@pytest.mark.parametrize("mod,field,value", [
    ("sigma", "sigma1", -1.0), ("e", "sigma2", float("nan")),
    ("projection", "weight_bound", 0.01), ("projection", "theta_u_max", 0.0),
    ("deadzone", "deadzone", -0.1)])
def test_bad_modification_settings_are_refused(mod, field, value):
    with pytest.raises(ValueError, match=field):
        paper_design(modification=mod, **{field: value})


def test_an_unknown_modification_is_refused():
    with pytest.raises(ValueError, match="modification must be one of"):
        as_modification("leaky")
