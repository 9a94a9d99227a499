"""The outside check: its own plant and network through the public contract, both backends
against an independent scipy integration (solve_ivp, zero-order hold, tight tolerances).

Contract (issue 8): ``simulate(design, scenario, A0=...)``, ``simulate(..., backend="c")``,
``derive_adaptation_laws(design)``, ``run_checks(design)`` (a list with ``.passed``),
``generate_c_package(design, out_dir)``. Imported from the subpackages (the front-door
re-exports are another developer's).
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from srwnn.numeric.codegen import generate_c_package
from srwnn.numeric.simulate import simulate
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Approximator, Design, PlantModel
from srwnn.symbolic.law_derivation import derive_adaptation_laws
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios import Scenario
from srwnn.verification.checks import run_checks

TN, KG, AQ = 3.0, 1.5, 2.0  # Nomoto T, K and the unknown quadratic damping
CENTRES = (-0.2, 0.0, 0.2)
WIDTH = 0.15


def _plant() -> PlantModel:
    x, u, t = ca.SX.sym("x", 2), ca.SX.sym("u"), ca.SX.sym("t")
    rhs = ca.Function("ship", [x, u, t],
                      [ca.vertcat(x[1], (KG * u - x[1] - AQ * x[1] * ca.fabs(x[1])) / TN)])
    h = ca.Function("h", [x], [x])
    y = ca.SX.sym("y", 2)
    return PlantModel(rhs=rhs, heading=h,
                      nominal_F=ca.Function("F", [y], [-y[1] / TN]),
                      nominal_B=ca.Function("B", [y], [ca.SX(KG / TN)]),
                      x0=(0.0, 0.0), name="outside ship", heading_index=(0, 1))


def _network() -> Approximator:
    """RBF on r plus a weight on the previous r (a one-entry memory)."""
    x, mem, A = ca.SX.sym("x", 2), ca.SX.sym("mem", 1), ca.SX.sym("A", len(CENTRES) + 1)
    phi = [ca.exp(-((x[1] - c) ** 2) / (2 * WIDTH**2)) for c in CENTRES] + [mem[0]]
    y = sum(A[i] * p for i, p in enumerate(phi))
    f = ca.Function("net", [x, mem, A], [y, x[1], ca.vertcat(*phi)])
    return Approximator(f, init=lambda rng: rng.uniform(-0.01, 0.01, len(CENTRES) + 1),
                        name="outside RBF")


def _disturbance(t, x):
    return 0.02 * ca.sin(0.5 * t)


def _reference(t: ca.SX) -> ca.SX:
    return 0.4 * ca.sin(0.25 * t)


@pytest.fixture(scope="module")
def design() -> Design:
    params = ControllerParams(k1=0.8, k2=1.0, lambda1=1.0, lambda2=0.01, beta=0.2,
                              T=0.1, delta_max=0.6)
    return Design(params=params, plant=_plant(), approximator=_network(),
                  disturbance=_disturbance, name="outside")


SCENARIO = Scenario(name="outside", disturbance=True, horizon=20.0, psi0=0.1, r0=0.0,
                    substeps=10, heading=_reference)


def _independent(design: Design, A0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The sampled loop with the plant integrated by solve_ivp (numpy rhs, ZOH)."""
    step = controller_step_function(design)
    T = design.params.T
    n = SCENARIO.n_samples(T)
    x = np.array([SCENARIO.psi0, SCENARIO.r0])
    A, mem, th = A0.copy(), np.zeros(1), np.zeros(3)
    psi, delta = np.empty(n), np.empty(n)
    for k in range(n):
        t = k * T
        ref = np.array([0.4 * np.sin(0.25 * t), 0.1 * np.cos(0.25 * t),
                        -0.025 * np.sin(0.25 * t)])
        d, A, mem, th = (np.asarray(v, dtype=float).ravel() for v in step(x, ref, A, mem, th))
        psi[k], delta[k] = x[0], d[0]

        def rhs(tau, s, u=d[0]):
            r = s[1]
            return [r, (KG * u - r - AQ * r * abs(r)) / TN + 0.02 * np.sin(0.5 * tau)]

        sol = solve_ivp(rhs, (t, t + T), x, method="DOP853", rtol=1e-12, atol=1e-13)
        x = sol.y[:, -1]
    return psi, delta


def test_the_contract_on_an_outside_design(design: Design, tmp_path) -> None:
    laws = derive_adaptation_laws(design)
    assert laws.A_hat_dot.numel() == 4
    checks = run_checks(design)
    assert checks and all(c.passed for c in checks), [c.name for c in checks if not c.passed]
    A0 = design.approximator.init(np.random.default_rng(7))
    vm = simulate(design, SCENARIO, A0=A0)
    c = simulate(design, SCENARIO, A0=A0, backend="c")
    np.testing.assert_allclose(c.psi, vm.psi, rtol=0, atol=1e-12)
    np.testing.assert_allclose(c.A_hat, vm.A_hat, rtol=0, atol=1e-12)
    psi, delta = _independent(design, A0)
    # RK4 with h = 0.01 s against DOP853 at 1e-12: the plant's integration error only
    # (measured: 1.2e-12 in psi, 1.2e-11 in delta over 200 samples)
    assert np.max(np.abs(vm.psi - psi)) < 1e-9
    assert np.max(np.abs(vm.delta - delta)) < 1e-8
    assert vm.mse == pytest.approx(np.mean((psi - 0.4 * np.sin(0.25 * vm.t)) ** 2), rel=1e-8)
    pkg = generate_c_package(design, tmp_path / "c")
    assert (tmp_path / "c" / "srwnn_controller.c").exists() and pkg.sizes
