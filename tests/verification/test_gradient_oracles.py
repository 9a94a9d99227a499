"""CasADi's dOmega_hat/dA_hat against sympy, the paper's closed forms and finite differences."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.controller import controller_graph
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.networks.approximator import Approximator
from srwnn.symbolic.networks.wavelet import ParameterLayout, srwnn_function
from srwnn.verification.oracles.gradient import (
    finite_difference_oracle,
    network_gradient_oracle,
    network_oracle_results,
    random_points,
    sympy_gradient_oracle,
)


@pytest.mark.parametrize("n_wavelets", [1, 2])
@pytest.mark.parametrize("gradient", ["truncated", "recurrent"])
def test_sympy_and_fd_oracles_agree(n_wavelets: int, gradient: str) -> None:
    r = sympy_gradient_oracle(n_wavelets, gradient)
    assert r.passed and r.figure <= 1e-10, r.detail
    assert r.source == "srwnn.verification.oracles.gradient:sympy_gradient_oracle"
    fd = finite_difference_oracle(n_wavelets, gradient)
    assert fd.passed and fd.figure <= 1e-6, fd.detail


def _closed_form_gradient(layout: ParameterLayout, x, mem, A) -> np.ndarray:
    """The paper's closed forms (Section III), written by hand as the oracle."""
    p = layout.unpack(A)
    mem = np.asarray(mem).reshape(layout.n_wavelets, layout.n_inputs)
    z = (x[None, :] + p["theta"] * mem - p["m"]) / p["d"]
    phi = -z * np.exp(-(z**2) / 2)
    dphi = (z**2 - 1) * np.exp(-(z**2) / 2)
    Phi = np.prod(phi, axis=1)
    # dPhi_j/dz_jk = phi'(z_jk) prod_{l != k} phi(z_jl)
    dPhi = np.array([[dphi[j, k] * np.prod(np.delete(phi[j], k))
                      for k in range(layout.n_inputs)] for j in range(layout.n_wavelets)])
    w = p["w"][:, None]
    return layout.pack(
        a=x,  # dy/da_k = x_k
        m=-(w / p["d"]) * dPhi,  # dy/dm_jk = -(w_j/d_jk) dPhi_j/dz_jk
        d=-(w * z / p["d"]) * dPhi,  # dy/dd_jk = -(w_j z_jk/d_jk) dPhi_j/dz_jk
        theta=(w / p["d"]) * dPhi * mem,  # dy/dtheta_jk = (w_j/d_jk) dPhi_j/dz_jk phi(n-1)
        w=Phi,  # dy/dw_j = Phi_j
    )


@pytest.mark.parametrize("n_wavelets", [1, 2])
def test_closed_forms(n_wavelets: int) -> None:
    layout = ParameterLayout(2, n_wavelets)
    f = srwnn_function(2, n_wavelets)
    for x, mem, A in random_points(2, n_wavelets, 5, seed=4):
        got = np.asarray(f(x, mem, A)[2]).ravel()
        np.testing.assert_allclose(got, _closed_form_gradient(layout, x, mem, A),
                                   rtol=0, atol=1e-10)


def _dropped_gradient(n_wavelets: int) -> ca.Function:
    x, mem = ca.SX.sym("x", 2), ca.SX.sym("mem", 2 * n_wavelets)
    layout = ParameterLayout(2, n_wavelets)
    A = ca.SX.sym("A", layout.size)
    y, mem_next, g = srwnn_function(2, n_wavelets)(x, mem, A)
    g = ca.vertcat(g[:-1], 0)  # the w_Nw component dropped
    return ca.Function("wrong", [x, mem, A], [y, mem_next, g])


def test_oracles_fail_on_a_wrong_gradient() -> None:
    wrong = _dropped_gradient(1)
    assert not sympy_gradient_oracle(1, network=wrong).passed
    assert not finite_difference_oracle(1, network=wrong).passed


def test_truncated_gradient_is_not_the_total_derivative() -> None:
    """Fed as if it were the RTRL gradient, the paper's truncated one fails the rollout FD."""
    x, mem, A, S = (ca.SX.sym("x", 2), ca.SX.sym("mem", 2), ca.SX.sym("A", 9),
                    ca.SX.sym("S", 2, 9))
    y, mem_next, g = srwnn_function(2, 1)(x, mem, A)
    fake = ca.Function("fake", [x, mem, A, S], [y, mem_next, g, S])
    r = finite_difference_oracle(1, "recurrent", network=fake)
    assert not r.passed
    assert r.figure > 1e-4


@pytest.mark.parametrize("gradient", ["truncated", "recurrent"])
def test_the_controllers_own_gradient_passes_the_oracles(gradient: str) -> None:
    """The controller builds its dOmega_hat/dA_hat in controller_graph, not through
    srwnn_function: that graph, the one that runs, must meet the oracles too."""
    g = controller_graph(paper_design(n_wavelets=2, gradient=gradient))
    s = g.symbols
    ins = [s.x, s.mem, s.A] + ([s.dmem_dA] if s.dmem_dA is not None else [])
    outs = [g.omega_hat, g.mem_next, g.domega_dA] + (
        [g.dmem_dA_next] if g.dmem_dA_next is not None else [])
    net = ca.Function("controller_gradient", ins, outs)
    assert sympy_gradient_oracle(2, gradient, network=net).passed
    assert finite_difference_oracle(2, gradient, network=net).passed


def _recurrent_with(n_wavelets: int, *, mem_scale: float = 1.0, drop_carry: bool = False
                    ) -> ca.Function:
    """The recurrent SRWNN with a wrong next memory or a sensitivity without its carry."""
    layout = ParameterLayout(2, n_wavelets)
    x, mem = ca.SX.sym("x", 2), ca.SX.sym("mem", layout.n_pairs)
    A, S = ca.SX.sym("A", layout.size), ca.SX.sym("S", layout.n_pairs, layout.size)
    y, mem_next, g, S_next = srwnn_function(2, n_wavelets, "recurrent")(x, mem, A, S)
    if drop_carry:  # dmem_next/dA only: the dmem_next/dmem S term of RTRL forgotten
        S_next = ca.jacobian(mem_next, A)
    return ca.Function("wrong", [x, mem, A, S], [y, mem_scale * mem_next, g, S_next])


def test_sympy_oracle_checks_the_memory_and_its_sensitivity() -> None:
    bad_mem = sympy_gradient_oracle(1, "recurrent", network=_recurrent_with(1, mem_scale=1.01))
    assert not bad_mem.passed and "mem_next" in bad_mem.detail
    bad_S = sympy_gradient_oracle(1, "recurrent", network=_recurrent_with(1, drop_carry=True))
    assert not bad_S.passed and bad_S.figure > 1e-6
    assert "dmem_dA" in bad_S.name and "rollout from zero memory" in bad_S.detail


def test_network_oracle_fails_on_a_wrong_dy_dA() -> None:
    """A network whose dy_dA output is not the gradient of its y fails its FD oracle."""
    x, mem, A = ca.SX.sym("x", 2), ca.SX.sym("mem", 0), ca.SX.sym("A", 3)
    y = A[0] * x[0] + A[1] * ca.sin(x[1]) + A[2] * x[0] * x[1]
    good = Approximator(ca.Function("good", [x, mem, A], [y, mem, ca.jacobian(y, A).T]))
    bad = Approximator(ca.Function("bad", [x, mem, A], [y, mem, -ca.jacobian(y, A).T]))
    [r] = network_oracle_results(paper_design().replace(approximator=good), quick=True)
    assert r.passed and r.source.endswith(":network_gradient_oracle")
    assert not network_gradient_oracle(bad).passed
