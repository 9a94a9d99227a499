"""A design's controller and its sampled plant loop as python-control discrete ``nlsys``.

Two systems, for any :class:`srwnn.symbolic.design.Design` (any plant size, any network):

- :func:`controller_nlsys`: the discrete controller alone, driven by measured heading and
  reference; each sample goes through the checked evaluation of
  :mod:`srwnn.numeric.simulate.evaluate` (a non-finite input raises, it never becomes a command).
- :func:`sampled_loop_nlsys`: controller, zero-order hold and
  RK4 plant over one period, i.e. the graph :func:`srwnn.numeric.simulate.run.simulate` rolls
  out, so ``control.input_output_response`` runs the same arithmetic, one Python call per
  sample (python-control's own loop), with ``dt = T``.

Not to be confused with :func:`srwnn.symbolic.laws.closed_loop.closed_loop`: that is the
*continuous-time error dynamics* of the proof of Theorem 1 (symbolic, unsaturated eq. 24,
Omega by its error model eq. 22), not a simulation of the sampled plant.
"""

from __future__ import annotations

import dataclasses

import casadi as ca
import control
import numpy as np

from srwnn.numeric.simulate.evaluate import ControllerStep, controller_step
from srwnn.numeric.simulate.rollout import LOG_FIELDS, sampled_step_function
from srwnn.numeric.simulate.run import initial_state
from srwnn.numeric.state import state_layout, state_names
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.scenarios.catalog import Scenario, as_scenario

#: Inputs of :func:`controller_nlsys`: measured heading and reference triple.
CONTROLLER_INPUTS = ("psi", "r", "psi_d", "psi_d_dot", "psi_d_ddot")

#: Outputs of :func:`sampled_loop_nlsys` (``psi``, ``r`` are the plant's heading map).
SAMPLED_LOOP_OUTPUTS = ("psi", "r", "delta", "E1", "E2", "Omega_hat", "delta_u_hat",
                        "saturated")


def controller_nlsys(design: Design) -> control.NonlinearIOSystem:
    """The discrete controller of ``design`` (eq. 24, eqs. 25-26) as a ``control.nlsys``.

    Parameters
    ----------
    design : Design

    Returns
    -------
    control.NonlinearIOSystem
        Discrete (``dt = T``). Inputs :data:`CONTROLLER_INPUTS`; state ``[A_hat, mem,
        theta_u_hat(, vec dmem_dA)]`` (the closed-loop layout of
        :mod:`srwnn.numeric.state` without the plant); output ``delta``, the saturated
        command of eq. (24) from the state at the current sample. Each evaluation is
        :func:`srwnn.numeric.simulate.evaluate.controller_step`: a non-finite or wrong-length input
        raises ``ValueError``, a non-finite signal ``NonFiniteSignalError``.
    """
    design = require_design(design)
    sl = dataclasses.replace(state_layout(design), n_x=0).slices  # the controller's part
    net = design.approximator
    recurrent = net.recurrent

    def evaluate(x: np.ndarray, u: np.ndarray) -> ControllerStep:
        x = np.asarray(x, dtype=float)
        extra = ({"dmem_dA": x[sl["dmem_dA"]].reshape(net.n_mem, net.n_A, order="F")}
                 if recurrent else {})
        return controller_step(design, u[:2], u[2:5], x[sl["A"]], x[sl["mem"]],
                               x[sl["theta_u"]], **extra)

    def update(t: float, x: np.ndarray, u: np.ndarray, p: dict) -> np.ndarray:
        out = evaluate(x, u)
        parts = [out.A_next, out.mem_next, out.theta_u_next]
        if recurrent:
            parts.append(out.dmem_dA_next.ravel(order="F"))
        return np.concatenate(parts)

    def output(t: float, x: np.ndarray, u: np.ndarray, p: dict) -> np.ndarray:
        return np.array([evaluate(x, u).delta])

    names = state_names(design)[design.plant.n_states:]
    return control.nlsys(
        update, output, inputs=list(CONTROLLER_INPUTS), outputs=["delta"], states=names,
        dt=design.params.T, name="srwnn_controller",
    )


def sampled_loop_nlsys(design: Design, scenario: Scenario | None = None
                       ) -> control.NonlinearIOSystem:
    """The sampled plant loop (controller, zero-order hold, RK4 plant) as a ``control.nlsys``.

    This is a simulation model of the real sampled loop, not the continuous error dynamics
    :func:`srwnn.symbolic.laws.closed_loop.closed_loop` of the proof. The update is
    :func:`srwnn.numeric.simulate.rollout.sampled_step_function`, the graph
    :func:`srwnn.numeric.simulate.run.simulate` rolls out, so ``input_output_response`` over
    ``t = n T`` from :func:`sampled_loop_initial_state` reproduces srwnn's own run.

    Parameters
    ----------
    design : Design
        Any plant size, any network.
    scenario : Scenario, optional
        Defaults to the paper scenario with the disturbance.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete (``dt = T``), no inputs (the reference and the disturbance are functions of
        time inside the scenario); state as :func:`srwnn.numeric.state.state_layout`
        (named by :func:`~srwnn.numeric.state.state_names`); outputs
        :data:`SAMPLED_LOOP_OUTPUTS` at each sample. A non-finite initial state is a
        ``ValueError``, a non-finite signal of a sample or next state a
        :class:`srwnn.symbolic.errors.DivergenceError`, each naming the entry.
    """
    design = require_design(design)
    scenario = as_scenario(scenario)
    step = sampled_step_function(design, scenario)
    # The outputs need the heading and the log of the sample only, not its RK4 plant steps:
    # a Function of those alone (CasADi keeps only the nodes they depend on).
    z_sym, t_sym = step.sx_in()
    x_sym = state_layout(design).unpack(z_sym)[0]
    idx = [LOG_FIELDS.index(n) for n in SAMPLED_LOOP_OUTPUTS[2:]]
    log = step(z_sym, t_sym)[1]
    outputs_of = ca.Function("srwnn_sample_outputs", [z_sym, t_sym], [ca.vertcat(
        design.plant.heading(x_sym), *[log[i] for i in idx])])
    names = state_names(design)

    def update(t: float, x: np.ndarray, u: np.ndarray, p: dict) -> np.ndarray:
        # a non-finite state here can only be the caller's x0: every later one was checked
        x = np.asarray(x, dtype=float)
        bad = np.flatnonzero(~np.isfinite(x))
        if bad.size:
            raise ValueError(f"state {names[bad[0]]} must be finite, got {float(x[bad[0]])!r} "
                             f"at t = {t:g} s")
        z_next, log = (np.asarray(v, dtype=float).ravel() for v in step(x, t))
        # the sample's own signals too: a NaN network output is clipped to a finite command
        # and, with adaptation off, leaves the next state finite
        bad = np.flatnonzero(~np.isfinite(log))
        if bad.size:
            raise DivergenceError(LOG_FIELDS[bad[0]], t, float(log[bad[0]]))
        bad = np.flatnonzero(~np.isfinite(z_next))
        if bad.size:
            raise DivergenceError(names[bad[0]], t + design.params.T, float(z_next[bad[0]]))
        return z_next

    def output(t: float, x: np.ndarray, u: np.ndarray, p: dict) -> np.ndarray:
        return np.asarray(outputs_of(x, t), dtype=float).ravel()

    return control.nlsys(
        update, output, inputs=0, outputs=list(SAMPLED_LOOP_OUTPUTS), states=names,
        dt=design.params.T, name="srwnn_sampled_loop",
    )


def sampled_loop_initial_state(
    design: Design, scenario: Scenario | None = None, seed: int = 0, A0: object | None = None,
) -> np.ndarray:
    """Initial state of :func:`sampled_loop_nlsys`, as :func:`simulate` builds it.

    The plant's ``x0`` with the scenario's heading (:func:`srwnn.numeric.state.start_state`),
    ``A0`` or the network's draw for ``seed``, zero memory and estimates.
    """
    return initial_state(require_design(design), as_scenario(scenario), seed, A0)[0]


def sampled_loop_response(
    design: Design, scenario: Scenario | None = None, seed: int = 0, A0: object | None = None,
) -> control.TimeResponseData:
    """Run :func:`sampled_loop_nlsys` with ``control.input_output_response`` over the horizon."""
    design = require_design(design)
    scenario = as_scenario(scenario)
    sys = sampled_loop_nlsys(design, scenario)
    t = np.arange(scenario.n_samples(design.params.T)) * design.params.T
    x0 = sampled_loop_initial_state(design, scenario, seed, A0)
    return control.input_output_response(sys, t, 0, x0)


def state_size(design: Design) -> int:
    """Number of states of :func:`sampled_loop_nlsys` for ``design``."""
    return state_layout(design).size


__all__ = [
    "CONTROLLER_INPUTS", "SAMPLED_LOOP_OUTPUTS", "controller_nlsys",
    "sampled_loop_initial_state", "sampled_loop_nlsys", "sampled_loop_response", "state_size",
]
