# %%
"""Your own design end to end: a ship (not REMUS) and a Gaussian RBF network you wrote.

The plant is a first-order Nomoto ship model with an unknown quadratic damping,

    psi_dot = r,    T_n r_dot + r + alpha_q r |r| = K delta,

of which the controller knows only the linear part (``F_bar = -r / T_n``,
``B_bar = K / T_n``); the network has to learn ``Omega = -alpha_q r |r| / T_n``. The network
is a Gaussian RBF on a grid of yaw-rate centres, memoryless (an empty memory), with adapted
output weights. The script

1. derives the adaptation laws from V3 (eq. 27) for this network,
2. runs every check that applies to the design (``run_checks(design, quick=True)``),
3. simulates on both backends (CasADi VM and compiled C) and compares them,
4. exports the C package, builds it with its Makefile and runs its example, whose MSE must
   equal the Python one.

Run: python examples/your_own_design.py [OUT_DIR]
(OUT_DIR receives the C package; a temporary folder by default.)

The same design from the command line: ``examples/nomoto.toml`` names ``user_design`` below
(``srwnn verify --quick --design examples/nomoto.toml``).
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np

from srwnn.symbolic.design import Design
from srwnn.symbolic.networks.approximator import Approximator
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.scenarios.catalog import Scenario

# %%
#: Nomoto time constant T_n (s), gain K (1/s) and the unknown quadratic damping alpha_q (s).
T_N, K_GAIN, ALPHA_Q = 2.0, 1.0, 3.0

#: RBF centres on a grid of yaw rates (rad/s) and their common width.
CENTRES = np.linspace(-0.3, 0.3, 7)
WIDTH = 0.1


def nomoto_plant(alpha_q: float = ALPHA_Q) -> PlantModel:
    """The Nomoto ship ``x = [psi, r]`` with quadratic damping, as a PlantModel."""
    x, delta, t = ca.SX.sym("x", 2), ca.SX.sym("delta"), ca.SX.sym("t")
    r = x[1]
    r_dot = (K_GAIN * delta - r - alpha_q * r * ca.fabs(r)) / T_N
    rhs = ca.Function("nomoto", [x, delta, t], [ca.vertcat(r, r_dot)],
                      ["x", "delta", "t"], ["x_dot"])
    heading = ca.Function("heading", [x], [x], ["x"], ["heading"])
    y = ca.SX.sym("y", 2)
    # what the controller knows: the linear Nomoto model, not alpha_q
    nominal_F = ca.Function("F_bar", [y], [-y[1] / T_N], ["heading"], ["F_bar"])
    nominal_B = ca.Function("B_bar", [y], [ca.SX(K_GAIN / T_N)], ["heading"], ["B_bar"])
    return PlantModel(rhs=rhs, heading=heading, nominal_F=nominal_F, nominal_B=nominal_B,
                      x0=(0.0, 0.0), name="nomoto ship", heading_index=(0, 1))


def yaw_rate_input(heading: ca.SX, ref: ca.SX) -> ca.SX:
    """The network reads the yaw rate only (the unknown term depends on r alone)."""
    return heading[1]


def rbf_approximator(negate_gradient: bool = False) -> Approximator:
    """A Gaussian RBF network ``y = sum_i w_i exp(-(r - c_i)^2 / (2 s^2))``.

    ``(x, mem, A) -> (y, mem_next, dy_dA)`` with an empty memory; ``dy_dA`` is written by
    hand (as a user would), and ``negate_gradient`` makes it wrong on purpose.
    """
    x, mem, A = ca.SX.sym("x", 1), ca.SX.sym("mem", 0), ca.SX.sym("A", CENTRES.size)
    phi = ca.vertcat(*[ca.exp(-((x[0] - c) ** 2) / (2 * WIDTH**2)) for c in CENTRES])
    y = ca.dot(A, phi)
    grad = -phi if negate_gradient else phi  # dy/dw_i = phi_i
    f = ca.Function("rbf", [x, mem, A], [y, mem, grad], ["x", "mem", "A"],
                    ["y", "mem_next", "dy_dA"])

    def init(rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(-0.01, 0.01, CENTRES.size)

    return Approximator(f, inputs=yaw_rate_input, init=init, name="Gaussian RBF (7 on r)")


def user_design(negate_gradient: bool = False) -> Design:
    """The design: gains for the ship, its plant, the RBF network, no disturbance."""
    params = ControllerParams(k1=0.8, k2=1.0, lambda1=2.0, lambda2=0.01, beta=0.1,
                              T=0.1, delta_max=0.6)
    return Design(params=params, plant=nomoto_plant(),
                  approximator=rbf_approximator(negate_gradient), disturbance=None,
                  name="nomoto + RBF")


def ship_heading(t: ca.SX) -> ca.SX:
    """A gentle heading manoeuvre: psi_d = 0.5 sin(0.2 t) rad."""
    return 0.5 * ca.sin(0.2 * t)


def ship_scenario(horizon: float = 60.0) -> Scenario:
    """The manoeuvre from psi(0) = 0.2 rad at rest, no disturbance."""
    return Scenario(name="ship", disturbance=False, horizon=horizon, psi0=0.2, r0=0.0,
                    substeps=10, heading=ship_heading)


# %%
def main(out_dir: Path) -> int:
    from srwnn.numeric.codegen.package import generate_c_package
    from srwnn.numeric.simulate.run import simulate
    from srwnn.symbolic.law_derivation import derive_adaptation_laws
    from srwnn.verification.checks import run_checks

    design = user_design()
    scenario = ship_scenario()

    laws = derive_adaptation_laws(design)
    f = laws.function()
    xv, ref = np.array([0.1, 0.05]), np.array([0.0, 0.1, 0.0])
    A = np.linspace(-0.1, 0.1, CENTRES.size)
    a_dot, _ = f(xv, ref, A, np.zeros(0), np.zeros(3))
    E2 = xv[1] + design.params.k1 * (xv[0] - ref[0]) - ref[1]
    phi = np.asarray(design.approximator.function(xv[1], np.zeros(0), A)[2]).ravel()
    err = float(np.max(np.abs(np.asarray(a_dot).ravel() - design.params.lambda1 * E2 * phi)))
    print(f"derived law = lambda1 E2 dy/dA at a test point: max |difference| {err:.1e}")
    assert err < 1e-12

    results = run_checks(design, quick=True)
    for r in results:
        fig = "—" if r.figure is None else f"{r.figure:.3g}"
        print(f"  {'PASS' if r.passed else 'FAIL'}  {fig:>9}  {r.name}")
    for name, why in results.skipped:
        print(f"  skipped: {name} ({why})")
    assert all(r.passed for r in results), [r.name for r in results if not r.passed]

    A0 = design.approximator.init(np.random.default_rng(0))
    vm = simulate(design, scenario, A0=A0, backend="casadi")
    c = simulate(design, scenario, A0=A0, backend="c")
    diff = float(np.max(np.abs(vm.psi - c.psi)))
    print(f"MSE {vm.mse:.6g} (CasADi VM), {c.mse:.6g} (C); max |psi_VM - psi_C| {diff:.1e}")
    assert diff < 1e-12 and abs(vm.mse - c.mse) <= 1e-12 * max(vm.mse, 1e-300)
    # what the network adds: the same loop with its weights frozen at A0 (lambda1 = 0)
    off = simulate(design.replace(lambda1=0.0), scenario, A0=A0)
    print(f"MSE with the weights frozen (lambda1 = 0): {off.mse:.6g}")

    pkg = out_dir / "c"
    generate_c_package(design, pkg, scenario, seed=0, force=True)
    make = shutil.which("make")
    if make is None:
        print("make not found: C package written, not built")
        return 0
    subprocess.run([make, "-s", "-C", str(pkg), "example_main"], check=True)
    run = subprocess.run([str(pkg / "example_main")], check=True, capture_output=True,
                         text=True)
    out = json.loads(run.stdout)
    seeded = simulate(design, scenario, seed=0)
    print(f"example_main: MSE {out['mse']:.17g}; Python {seeded.mse:.17g}")
    assert abs(out["mse"] - seeded.mse) <= 1e-12 * max(seeded.mse, 1e-300)
    return 0


# %%
if __name__ == "__main__":
    # A notebook's kernel has its own argv (-f FILE) and must not raise SystemExit.
    script = "ipykernel" not in sys.modules
    if script and len(sys.argv) > 1:
        sys.exit(main(Path(sys.argv[1])))
    with tempfile.TemporaryDirectory() as tmp:
        status = main(Path(tmp))
    if script:
        sys.exit(status)
