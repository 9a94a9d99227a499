"""Non-REMUS designs written in the tests, as a user would write them (for tests only).

``actuator_plant``: a yaw model with a first-order rudder actuator, state
``x = [psi, r, delta_a]`` (3 states); the controller knows only the linear yaw model (the
actuator lag and the quadratic damping are its Omega). ``rbf_approximator``: a static
Gaussian RBF network on ``(psi, r)`` (no memory), weights the output layer.
"""

from __future__ import annotations

import casadi as ca

from srwnn.symbolic.design import Design
from srwnn.symbolic.networks.approximator import Approximator
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.model import PlantModel

#: Yaw drift, quadratic damping, rudder gain and actuator time constant (s) of the test plant.
F_LIN, F_QUAD, B_RUDDER, TAU_ACT = -0.5, -8.0, 2.0, 0.15

#: Centres (on r, rad/s) and width of the RBF network.
RBF_CENTRES = (-0.6, -0.3, 0.0, 0.3, 0.6)
RBF_WIDTH = 0.3


def actuator_plant() -> PlantModel:
    """``psi_dot = r``, ``r_dot = F_LIN r + F_QUAD r|r| + B delta_a``, ``delta_a_dot =
    (delta - delta_a) / TAU_ACT``; nominal ``F_bar = F_LIN r``, ``B_bar = B``."""
    x = ca.SX.sym("x", 3)
    delta, t = ca.SX.sym("delta"), ca.SX.sym("t")
    r, da = x[1], x[2]
    rhs = ca.Function("rhs", [x, delta, t], [ca.vertcat(
        r, F_LIN * r + F_QUAD * r * ca.fabs(r) + B_RUDDER * da, (delta - da) / TAU_ACT)])
    heading = ca.Function("heading", [x], [x[:2]])
    y = ca.SX.sym("y", 2)
    return PlantModel(
        rhs=rhs, heading=heading,
        nominal_F=ca.Function("F_bar", [y], [F_LIN * y[1]]),
        nominal_B=ca.Function("B_bar", [y], [ca.SX(B_RUDDER)]),
        x0=(2.0, 0.0, 0.0), name="yaw+actuator", heading_index=(0, 1))


def rbf_approximator() -> Approximator:
    """``y = sum_j w_j exp(-(r - c_j)^2 / (2 s^2))``; ``A = w``; no memory."""
    xin, mem = ca.SX.sym("x", 2), ca.SX.sym("mem", 0)
    w = ca.SX.sym("A", len(RBF_CENTRES))
    phi = ca.vertcat(*[ca.exp(-(xin[1] - c) ** 2 / (2 * RBF_WIDTH**2)) for c in RBF_CENTRES])
    y = ca.dot(w, phi)
    f = ca.Function("rbf", [xin, mem, w], [y, mem, phi])
    return Approximator(f, init=lambda rng: rng.uniform(-0.1, 0.1, len(RBF_CENTRES)),
                        name="RBF (5)")


def actuator_design(approximator: Approximator | None = None,
                    params: ControllerParams | None = None) -> Design:
    """The actuator plant with the SRWNN (default) or ``approximator``, paper's disturbance."""
    parts = {} if approximator is None else {"approximator": approximator}
    return Design(params=ControllerParams() if params is None else params,
                  plant=actuator_plant(), name="actuator", **parts)
