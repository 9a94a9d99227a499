"""The matched case: a plant whose uncertainty is the design's own network (a "teacher").

With ``Omega = y(inputs(x, ref), 0, A*)`` (the design's network with weights A* and zero
memory, so that Omega is a function of the state and the reference alone, as eq. (21)
assumes) and the design's nominal model as the known part (``F = F_bar``, ``B = B_bar``), the
optimal weights ``A*`` of eq. (21) are known, so ``A~ = A* - A_hat``, the remainder ``alpha``
of eq. (22) and ``V3`` of eq. (27) can be computed along any trajectory. For the paper's
design the teacher is a static SRWNN (its self-feedback theta acts on the memory, which is
held at zero). This is the one matched-plant concept; the trajectory checks
(:mod:`srwnn.verification.trajectory`) run on it.
"""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca
import numpy as np

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.plants.model import N_HEADING, PlantModel
from srwnn.symbolic.scenarios.reference import paper_reference, reference_triple
from srwnn.symbolic.validate import finite_vector


def matched_omega(design: Design, A_star: object, x: object, t: object,
                  heading: Callable[[ca.SX], ca.SX] = paper_reference) -> object:
    """The teacher's output ``Omega = y(inputs(x, ref(t)), 0, A*)`` at the heading ``x``.

    Parameters
    ----------
    design : Design
        Its network and input map are the teacher's.
    A_star : array_like
        Teacher weights.
    x : casadi.SX or array_like
        ``[psi, r]``.
    t : casadi.SX or float
        Time (the reference's, for input maps that read it).
    heading : callable
        The reference heading ``psi_d(t)``.
    """
    net = require_design(design).approximator
    x = x if isinstance(x, (ca.SX, ca.MX)) else ca.vertcat(x[0], x[1])
    ref = reference_triple(t, heading)
    y, _, _ = net.function(net.inputs(x, ref), ca.DM.zeros(net.n_mem), ca.DM(list(A_star)))
    return y


def matched_plant(design: Design, A_star: object,
                  heading: Callable[[ca.SX], ca.SX] = paper_reference) -> PlantModel:
    """The matched-case plant of ``design``: its nominal model plus its network with ``A*``.

    ``psi_dot = r``, ``r_dot = F_bar + B_bar delta + Omega`` with :func:`matched_omega`.

    Raises
    ------
    ValueError
        If ``A_star`` is not ``n_A`` finite numbers.
    """
    design = require_design(design)
    net, plant = design.approximator, design.plant
    A = finite_vector("A_star", A_star, net.n_A)
    x, delta, t = ca.SX.sym("x", N_HEADING), ca.SX.sym("delta"), ca.SX.sym("t")
    r_dot = (plant.nominal_F(x) + plant.nominal_B(x) * delta
             + matched_omega(design, A, x, t, heading))
    rhs = ca.Function("matched_rhs", [x, delta, t], [ca.vertcat(x[1], r_dot)],
                      ["x", "delta", "t"], ["x_dot"])
    h = ca.Function("heading", [x], [x], ["x"], ["heading"])
    return PlantModel(rhs=rhs, heading=h, nominal_F=plant.nominal_F, nominal_B=plant.nominal_B,
                      x0=(0.0, 0.0), name=f"matched teacher ({net.name})",
                      disturbance_input=(0.0, 1.0), heading_index=(0, 1),
                      wrap_heading=plant.wrap_heading, kind="matched",
                      options={"teacher": net.name, "A_star": list(A)})


def taylor_remainder(
    omega: ca.SX, omega_hat: ca.SX, domega_dA: ca.SX, A_hat: ca.SX, A_star: ca.SX
) -> ca.SX:
    """``alpha = Omega - Omega_hat(x | A_hat) - A~^T dOmega_hat/dA_hat``, eq. (22).

    In the matched case ``Omega`` is the teacher and ``eps_1 = 0``, so ``alpha`` is the
    high-order term ``H(A*, A_hat)`` of the Taylor expansion (plus the memory's effect).
    """
    return omega - omega_hat - ca.dot(A_star - A_hat, domega_dA)


def teacher_weights(design: Design, seed: int) -> np.ndarray:
    """Teacher weights ``A*``: the network's own initial-weight draw from ``seed``.

    Raises
    ------
    ValueError
        If the network has no draw (``init``): then ``A*`` must be given.
    """
    net = require_design(design).approximator
    if net.init is None:
        raise ValueError(f"A_star must be given: approximator {net.name!r} has no initial "
                         "weight draw (init)")
    return net.draw(np.random.default_rng(seed))
