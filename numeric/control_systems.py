"""The controller and the sampled closed loop as python-control discrete ``nlsys`` systems.

Both wrap the CasADi Functions srwnn simulates with, so ``control.input_output_response``
runs exactly the same arithmetic as :func:`srwnn.numeric.simulate.simulate`, one Python call
per sample (python-control's own loop), with sampling period ``dt = T``.
"""

from __future__ import annotations

import casadi as ca
import control
import numpy as np

from srwnn.numeric.rollout import LOG_FIELDS, sampled_step_function, state_layout
from srwnn.numeric.simulate import state_names
from srwnn.symbolic.controller import N_INPUTS, controller_layout, controller_step_function
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios import Scenario, paper_scenario

#: Inputs of :func:`controller_nlsys`: measured state and reference triple.
CONTROLLER_INPUTS = ("psi", "r", "psi_d", "psi_d_dot", "psi_d_ddot")

#: Outputs of :func:`closed_loop_nlsys`.
CLOSED_LOOP_OUTPUTS = ("psi", "r", "delta", "E1", "E2", "Omega_hat", "delta_u_hat",
                       "saturated")


def _state_names(params: ControllerParams, with_plant: bool) -> list[str]:
    names = state_names(params)
    return names if with_plant else names[N_INPUTS:]


def controller_nlsys(params: ControllerParams | None = None) -> control.NonlinearIOSystem:
    """The discrete SRWNN controller (eqs. 6-9, 24-26) as a ``control.nlsys``.

    Parameters
    ----------
    params : ControllerParams, optional
        Defaults to Section IV / Table 1.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete (``dt = params.T``). Inputs :data:`CONTROLLER_INPUTS`; state
        ``[A_hat, mem, theta_u_hat(, vec dmem_dA)]``; output ``delta`` (the saturated rudder
        command of eq. 24 from the state at the current sample).
    """
    params = ControllerParams() if params is None else params
    step = controller_step_function(params)
    lay = controller_layout(params)
    n_A, n_m = lay.size, lay.n_pairs
    recurrent = params.gradient == "recurrent"

    def split(x: np.ndarray) -> list[np.ndarray]:
        parts = [x[:n_A], x[n_A:n_A + n_m], x[n_A + n_m:n_A + n_m + 3]]
        if recurrent:
            parts.append(x[n_A + n_m + 3:].reshape(n_m, n_A, order="F"))
        return parts

    def evaluate(x: np.ndarray, u: np.ndarray) -> list[np.ndarray]:
        return step(u[:2], u[2:5], *split(np.asarray(x, dtype=float)))

    def update(t: float, x: np.ndarray, u: np.ndarray, p: dict) -> np.ndarray:
        out = evaluate(x, u)
        parts = [np.asarray(out[1]).ravel(), np.asarray(out[2]).ravel(),
                 np.asarray(out[3]).ravel()]
        if recurrent:
            parts.append(np.asarray(out[4]).ravel(order="F"))
        return np.concatenate(parts)

    def output(t: float, x: np.ndarray, u: np.ndarray, p: dict) -> np.ndarray:
        return np.asarray(evaluate(x, u)[0]).ravel()

    names = _state_names(params, with_plant=False)
    return control.nlsys(
        update, output, inputs=list(CONTROLLER_INPUTS), outputs=["delta"], states=names,
        dt=params.T, name="srwnn_controller",
    )


def closed_loop_nlsys(
    params: ControllerParams | None = None, scenario: Scenario | None = None
) -> control.NonlinearIOSystem:
    """The sampled closed loop (controller, zero-order hold, RK4 plant) as a ``control.nlsys``.

    The update is :func:`srwnn.numeric.rollout.sampled_step_function`, the same graph
    :func:`srwnn.numeric.simulate.simulate` rolls out, so ``input_output_response`` over
    ``t = n T`` from :func:`closed_loop_initial_state` reproduces srwnn's own run.

    Parameters
    ----------
    params : ControllerParams, optional
    scenario : Scenario, optional
        Defaults to the paper scenario with the disturbance.

    Returns
    -------
    control.NonlinearIOSystem
        Discrete (``dt = params.T``), no inputs (the reference and disturbance are functions
        of time inside the scenario); state as :class:`srwnn.numeric.rollout.StateLayout`;
        outputs :data:`CLOSED_LOOP_OUTPUTS` at each sample.
    """
    params = ControllerParams() if params is None else params
    scenario = paper_scenario() if scenario is None else scenario
    step = sampled_step_function(params, scenario)
    # The outputs need the log of the sample only, not its RK4 plant steps: a Function of
    # that output alone (CasADi keeps only the nodes it depends on, about 1/8 of the sample).
    z_sym, t_sym = step.sx_in()
    log_of = ca.Function("srwnn_sample_log", [z_sym, t_sym], [step(z_sym, t_sym)[1]])
    idx = [LOG_FIELDS.index(n) for n in CLOSED_LOOP_OUTPUTS[2:]]

    def update(t: float, x: np.ndarray, u: np.ndarray, p: dict) -> np.ndarray:
        return np.asarray(step(x, t)[0]).ravel()

    def output(t: float, x: np.ndarray, u: np.ndarray, p: dict) -> np.ndarray:
        log = np.asarray(log_of(x, t)).ravel()
        return np.concatenate([np.asarray(x[:2], dtype=float), log[idx]])

    return control.nlsys(
        update, output, inputs=0, outputs=list(CLOSED_LOOP_OUTPUTS),
        states=_state_names(params, with_plant=True), dt=params.T, name="srwnn_closed_loop",
    )


def closed_loop_initial_state(
    params: ControllerParams | None = None, scenario: Scenario | None = None, seed: int = 0
) -> np.ndarray:
    """Initial state of :func:`closed_loop_nlsys`, as :func:`simulate` builds it for ``seed``."""
    from srwnn.numeric.simulate import initial_state

    params = ControllerParams() if params is None else params
    scenario = paper_scenario() if scenario is None else scenario
    return initial_state(params, scenario, seed)[0]


def closed_loop_response(
    params: ControllerParams | None = None, scenario: Scenario | None = None, seed: int = 0
) -> control.TimeResponseData:
    """Run :func:`closed_loop_nlsys` with ``control.input_output_response`` over the horizon."""
    params = ControllerParams() if params is None else params
    scenario = paper_scenario() if scenario is None else scenario
    sys = closed_loop_nlsys(params, scenario)
    t = np.arange(scenario.n_samples(params.T)) * params.T
    x0 = closed_loop_initial_state(params, scenario, seed)
    return control.input_output_response(sys, t, 0, x0)


def state_size(params: ControllerParams) -> int:
    """Number of states of :func:`closed_loop_nlsys` for ``params``."""
    return state_layout(params).size
