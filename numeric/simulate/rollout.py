"""The sampled-data closed loop as CasADi graphs: one sample, and N samples by ``mapaccum``.

One sample: the controller reads what the design's law measures of the plant at ``t_n``
(a heading law: the heading ``[psi, r]`` and any state entry the network asks for), the
rudder command is held (zero-order hold) while the design's plant is integrated over
``[t_n, t_n + T]`` by ``substeps`` fixed RK4 steps, with the design's disturbance acting
along ``plant.disturbance_gain()``.

A run may state a :class:`srwnn.numeric.simulate.measurement.Measurement`: heading-rate noise
and one sample of delay between the plant and the controller. The log's ``E1`` is then the
true heading error (what the vehicle did), not the one the controller read.
"""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca

from srwnn.numeric.integrators import rk4
from srwnn.numeric.simulate.measurement import Measurement, as_measurement, read
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import ControllerGraph, controller_graph
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.control_law import tracking_errors
from srwnn.symbolic.plants.disturbance import disturbance_stages, evaluate_disturbance
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.strict_feedback import StrictFeedbackPlant
from srwnn.symbolic.scenarios.catalog import Scenario

#: Rows of the per-sample log, in order.
LOG_FIELDS = (
    "t", "psi_d", "delta", "delta_unsat", "E1", "E2", "Omega", "Omega_hat", "delta_u_hat",
    "saturated",
)


def require_plant(plant: object, what: str = "plant") -> PlantModel:
    """``plant`` if it is a :class:`PlantModel` or a
    :class:`srwnn.symbolic.plants.strict_feedback.StrictFeedbackPlant` (both give what a
    sampled loop needs: ``rhs``, ``heading``, ``disturbance_gain``); else ``ValueError``
    naming ``what``."""
    if not isinstance(plant, (PlantModel, StrictFeedbackPlant)):
        raise ValueError(f"{what} must be a PlantModel, got {type(plant).__name__}")
    return plant


def active_disturbance(design: Design, scenario: Scenario) -> object | None:
    """The disturbance that acts in ``scenario``: the design's, unless the scenario is off."""
    return design.disturbance if scenario.disturbance else None


def plant_rate(plant: PlantModel, x: ca.SX, delta: ca.SX, t: ca.SX, d: object) -> ca.SX:
    """``x_dot = rhs(x, delta, t) + g d`` (``g`` the plant's disturbance gain).

    ``d`` is added only on the rows where ``g`` is non-zero, so the paper's plant keeps its
    graph (``F + B delta + d_r``) operation for operation.
    """
    xdot = plant.rhs(x, delta, t)
    if isinstance(d, (int, float)) and d == 0:
        return xdot
    g = plant.disturbance_gain()
    rows = [xdot[i] + (d if g[i] == 1.0 else g[i] * d) if g[i] != 0 else xdot[i]
            for i in range(g.size)]
    return ca.vertcat(*rows)


def plant_omega(design: Design, plant: PlantModel, x: ca.SX, delta: ca.SX, t: ca.SX,
                d: object) -> ca.SX:
    """The logged uncertainty, as the design's law defines it: for the paper's, Omega of
    eq. (5), the actual yaw acceleration minus ``F_bar + B_bar delta`` (the actual ``r_dot``
    the chain rule of ``heading(x)[1]`` along the plant, by AD)."""
    return design.law.omega(plant, x, lambda: plant_rate(plant, x, delta, t, d), delta)


def rk4_hold(plant: PlantModel, x: ca.SX, delta: ca.SX, t0: ca.SX, T: float, substeps: int,
             disturbance: object | None) -> ca.SX:
    """Integrate the plant over ``[t0, t0 + T]`` with ``delta`` held, by fixed RK4.

    The stage times are ``t0 + j h / 2``; the disturbance's values there come from
    :func:`srwnn.symbolic.design.disturbance_stages` (rotated sines for the paper's).
    """
    h = T / substeps
    stages = (disturbance_stages(disturbance, plant.heading, t0, h / 2, 2 * substeps)
              if disturbance is not None else None)

    def f(j: int, xs: ca.SX) -> ca.SX:  # the rate at stage time t0 + j h/2
        d = stages[j](xs) if stages is not None else 0
        return plant_rate(plant, xs, delta, t0 + j * h / 2, d)

    return rk4(f, x, h, substeps)


def controller_outputs_function(graph: ControllerGraph) -> ca.Function:
    """Every signal of one controller evaluation as one Function of the graph's symbols.

    Returns
    -------
    casadi.Function
        ``(x, ref, A, mem, theta_u[, dmem_dA])`` to ``delta, delta_unsat, A_dot,
        theta_u_dot, mem_next, Omega_hat, E1, E2, delta_u_hat, A_next, theta_u_next[,
        vec(dmem_dA_next)]`` (the names are the Function's output names).
    """
    s = graph.symbols
    law = graph.law
    ins = [s.x, s.ref, s.A, s.mem, s.theta_u]
    outs = {
        "delta": law.delta, "delta_unsat": law.delta_unsat, "A_dot": graph.A_dot,
        "theta_u_dot": graph.theta_u_dot, "mem_next": graph.mem_next,
        "Omega_hat": graph.omega_hat, "E1": law.E1, "E2": law.E2,
        "delta_u_hat": law.delta_u_hat, "A_next": graph.A_next,
        "theta_u_next": graph.theta_u_next,
    }
    names = ["x", "ref", "A", "mem", "theta_u"]
    if s.dmem_dA is not None:
        ins.append(s.dmem_dA)
        names.append("dmem_dA")
        outs["dmem_dA_next"] = ca.vec(graph.dmem_dA_next)
    if s.aux is not None:
        ins.append(s.aux)
        names.append("aux")
        outs["aux_next"] = graph.aux_next
    # cse: the derived adaptation laws re-evaluate the network inside their own graph
    return ca.Function("controller_signals", ins, ca.cse(list(outs.values())), names,
                       list(outs))


def unpack_state(z: ca.SX, design: Design, measurement: Measurement | None = None
                 ) -> list[ca.SX]:
    """Split ``z`` into ``[x, A, mem, theta_u]`` (plus the ``dmem_dA`` matrix, recurrent,
    and ``aux``, a controller with states)."""
    return state_layout(design, measurement).unpack(z)


def sample_log(t: ca.SX, ref: ca.SX, signals: dict[str, ca.SX], omega: ca.SX,
               design: Design, E1: ca.SX | None = None) -> ca.SX:
    """The :data:`LOG_FIELDS` column of one controller evaluation at time ``t``.

    ``E1`` replaces the controller's heading error (the true one, when the controller
    reads a delayed or noisy measurement).
    """
    params = design.params
    unsat = signals["delta_unsat"]
    saturated = ca.fabs(unsat) > params.delta_max if params.saturated else 0
    return ca.vertcat(
        t, ref[0], signals["delta"], unsat, signals["E1"] if E1 is None else E1,
        signals["E2"], omega, signals["Omega_hat"], signals["delta_u_hat"], saturated,
    )


def sampled_step_function(
    design: Design,
    scenario: Scenario,
    *,
    plant: PlantModel | None = None,
    graph: ControllerGraph | None = None,
    measurement: Measurement | None = None,
) -> ca.Function:
    """One controller sample plus the plant over one period, as a CasADi Function.

    Parameters
    ----------
    design : Design
    scenario : Scenario
    plant : PlantModel, optional
        The plant to integrate instead of ``design.plant`` (the matched case passes
        :func:`srwnn.symbolic.plants.matched.matched_plant`); the controller keeps the
        design's nominal model.
    graph : ControllerGraph, optional
        The controller; the design's by default (tests pass a wrong one).
    measurement : Measurement, optional
        The run's sensor effects (none by default).

    Returns
    -------
    casadi.Function
        ``(z, t) -> (z_next, log)``; ``z`` as :class:`srwnn.numeric.state.StateLayout`,
        ``log`` the column :data:`LOG_FIELDS` at time ``t``.
    """
    design = require_design(design)
    plant = design.plant if plant is None else require_plant(plant)
    graph = controller_graph(design) if graph is None else graph
    ctrl = controller_outputs_function(graph)
    z = ca.SX.sym("z", state_layout(design, measurement).size)
    t = ca.SX.sym("t")
    z_next, log = close_the_loop(
        design, scenario, plant, z, t,
        lambda y, ref, rest: dict(zip(ctrl.name_out(), ctrl(y, ref, *rest), strict=True)),
        measurement=measurement)
    return ca.Function("srwnn_sample", [z, t], [z_next, log], ["z", "t"], ["z_next", "log"])


def close_the_loop(design: Design, scenario: Scenario, plant: PlantModel, z: ca.SX,
                   t: ca.SX, signals: Callable[[ca.SX, ca.SX, list[ca.SX]], dict[str, ca.SX]],
                   *, measurement: Measurement | None = None) -> tuple[ca.SX, ca.SX]:
    """``(z_next, log)`` of one sample: the controller's ``signals`` at the plant's
    measurement (as the run's ``measurement`` delivers it), the plant integrated over
    ``[t, t + T]`` with the command held.

    ``signals(y, ref, [A, mem, theta_u(, dmem_dA)(, aux)])`` returns the named outputs of
    :func:`controller_outputs_function` (the compiled tuning kernel passes one whose gains are
    inputs).
    """
    meas = as_measurement(measurement)
    layout = state_layout(design, meas)
    disturbance = active_disturbance(design, scenario)
    x, *rest = layout.unpack(z)
    ref = design.law.reference(t, scenario.heading)
    y = design.law.measure(design, plant, x)
    reading, meas_next = read(meas, y, layout.part(z, "meas"))
    sig = signals(reading, ref, rest)
    delta = sig["delta"]
    d0 = evaluate_disturbance(disturbance, t, x, plant.heading)
    x_next = rk4_hold(plant, x, delta, t, design.params.T, scenario.substeps, disturbance)
    parts = [x_next, sig["A_next"], sig["mem_next"], sig["theta_u_next"]]
    for name in ("dmem_dA_next", "aux_next"):
        if name in sig:
            parts.append(sig[name])
    if meas.active:
        parts.append(meas_next)
    # the true heading error when the controller reads another one
    E1 = tracking_errors(y, ref, 0.0, plant.wrap_heading)[0] if meas.active else None
    log = sample_log(t, ref, sig, plant_omega(design, plant, x, delta, t, d0), design, E1)
    return ca.vertcat(*parts), log


def rollout_function(design: Design, scenario: Scenario, n_steps: int,
                     measurement: Measurement | None = None) -> ca.Function:
    """``n_steps`` samples of the closed loop, rolled out with ``mapaccum``.

    Returns
    -------
    casadi.Function
        ``(z0, t) -> (Z, LOG)``: ``t`` is the ``1 x n_steps`` row of sample times, ``Z`` the
        ``n_z x n_steps`` states after each sample, ``LOG`` the logs at each sample time.
    """
    step = sampled_step_function(design, scenario, measurement=measurement)
    return step.mapaccum("srwnn_rollout", n_steps)


__all__ = [
    "LOG_FIELDS", "active_disturbance", "close_the_loop", "controller_outputs_function",
    "plant_omega", "plant_rate", "require_plant", "rk4_hold", "rollout_function", "sample_log",
    "sampled_step_function", "unpack_state",
]
