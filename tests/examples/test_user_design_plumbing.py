"""The Design plumbing for a plant whose heading is not x[0:2] and a memoryless network."""

from __future__ import annotations

import sys
from pathlib import Path

import casadi as ca
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _user_design import load  # noqa: E402

from srwnn.numeric.simulate.run import simulate  # noqa: E402
from srwnn.numeric.state import state_names  # noqa: E402
from srwnn.symbolic.plants.model import PlantModel


def _actuated_ship(ex) -> PlantModel:
    """The example's ship as x = [r, psi, rudder], with a 0.1 s rudder actuator."""
    x, u, t = ca.SX.sym("x", 3), ca.SX.sym("u"), ca.SX.sym("t")
    r, rudder = x[0], x[2]
    r_dot = (ex.K_GAIN * rudder - r - ex.ALPHA_Q * r * ca.fabs(r)) / ex.T_N
    rhs = ca.Function("ship3", [x, u, t], [ca.vertcat(r_dot, r, (u - rudder) / 0.1)])
    heading = ca.Function("heading", [x], [ca.vertcat(x[1], x[0])])
    base = ex.nomoto_plant()
    return PlantModel(rhs=rhs, heading=heading, nominal_F=base.nominal_F,
                      nominal_B=base.nominal_B, x0=(0.0, 0.0, 0.0), name="ship3",
                      heading_index=(1, 0))


def test_a_three_state_plant_runs_on_both_backends() -> None:
    ex = load()
    design = ex.user_design().replace(plant=_actuated_ship(ex))
    assert state_names(design)[:3] == ["r", "psi", "x[2]"]
    sc = ex.ship_scenario(horizon=10.0)
    A0 = design.approximator.init(np.random.default_rng(0))
    vm = simulate(design, sc, A0=A0)
    c = simulate(design, sc, A0=A0, backend="c")
    assert vm.psi[0] == sc.psi0 and vm.r[0] == sc.r0  # read through heading_index
    np.testing.assert_allclose(c.psi, vm.psi, rtol=0, atol=1e-12)
    np.testing.assert_allclose(c.r, vm.r, rtol=0, atol=1e-12)
    assert design.approximator.n_mem == 0 and vm.final_state.size == 3 + 7 + 0 + 3
