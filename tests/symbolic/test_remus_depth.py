"""The REMUS depth channel as an order-3 strict-feedback model of the 6-DOF (issue 18 item 4):
the chain's q' and z' are the 6-DOF's at w = 0, and the law tracks on its own chain."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

import srwnn
from srwnn.symbolic.plants.remus_depth import remus_depth_plant
from srwnn.symbolic.scenarios.reference import ReferenceModel, StepSequence


def test_chain_model_is_the_6dof_at_zero_heave() -> None:
    p = remus_depth_plant()
    assert (p.n_states, p.order) == (13, 3)
    x = np.array(p.x0)
    x[2] = 0.0  # w = 0: what the chain assumes
    x[4], x[10] = 0.05, 0.1  # q, theta
    xd = np.asarray(p.rhs(x, 0.1, 0.0)).ravel()
    xc = np.asarray(p.chain(x)).ravel()
    model = (np.asarray(p.f(xc)).ravel()
             + np.asarray(p.g(xc)).ravel() * np.r_[xc[1], xc[2], 0.1])
    assert math.isclose(model[0], xd[8], rel_tol=1e-9)  # z' = -u0 sin(theta) (u = u0 here)
    assert math.isclose(model[2], xd[4], rel_tol=0.02)  # q': the speed and X coupling differ
    assert math.isclose(model[1], math.cos(0.1) * 0.05, rel_tol=1e-12)


def test_depth_law_tracks_a_dive_on_its_own_chain() -> None:
    p = remus_depth_plant(on_6dof=False)
    d = srwnn.backstepping_design(p, [0.2, 0.6, 1.0], None,
                                  params=srwnn.ControllerParams(T=0.05,
                                                                delta_max=math.radians(15)))
    dive = StepSequence(0.0, ((5.0, 5.0),), ReferenceModel(omega=0.3, rate_max=0.5,
                                                           accel_max=0.05))
    r = srwnn.simulate(d, srwnn.Scenario(name="dive", disturbance=False, horizon=60.0,
                                         heading=dive))
    assert math.sqrt(r.mse) < 0.01 and r.saturated_fraction == 0.0
    assert abs(r.psi[-1] - 5.0) < 0.01 and ca.DM(p.g(ca.DM.zeros(3)))[2] < 0
