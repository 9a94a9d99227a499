"""The continuous mode, and the sampled mode with any plant and any controller graph.

Continuous mode: the control law (eq. 24) and the adaptation laws (eqs. 25-26) sit inside the
ODE right-hand side, integrated by fixed-step RK4 with a small step ``h``; the SRWNN memory
is a unit delay by construction (eq. 7), so it is fed back once per integrator step. This is
the setting Theorem 1 speaks about (no sampling), used by :mod:`srwnn.verification`.

Both modes accept a ``plant`` (default: the split REMUS plant of ``params``; the matched case
passes a :class:`srwnn.symbolic.teacher.TeacherPlant`) and a ``graph`` (default: the design of
``params``; a test passes a deliberately wrong one, e.g. a flipped adaptation sign). Everything
is a CasADi graph rolled out with ``mapaccum``: no Python loop per step.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from srwnn.numeric.initial import initial_weights
from srwnn.numeric.rollout import LOG_FIELDS, StateLayout, rk4_hold, state_layout
from srwnn.numeric.simulate import _check
from srwnn.symbolic.controller import ControllerGraph, controller_graph, controller_layout
from srwnn.symbolic.params import ControllerParams, require_count, require_positive
from srwnn.symbolic.plant import paper_disturbance, split_plant
from srwnn.symbolic.reference import reference_triple
from srwnn.symbolic.scenarios import Scenario, paper_scenario

MODES = ("continuous", "sampled")


def _controller_function(params: ControllerParams, graph: ControllerGraph) -> ca.Function:
    """Everything one evaluation of ``graph`` gives, as one Function of its symbols."""
    s = graph.symbols
    ins = [s.x, s.ref, s.A, s.mem, s.theta_u]
    if s.dmem_dA is not None:
        ins.append(s.dmem_dA)
    outs = [graph.law.delta, graph.law.delta_unsat, graph.A_dot, graph.theta_u_dot,
            graph.mem_next, graph.omega_hat, graph.law.E1, graph.law.E2,
            graph.law.delta_u_hat, graph.A_next, graph.theta_u_next]
    if s.dmem_dA is not None:
        outs.append(ca.vec(graph.dmem_dA_next))
    return ca.Function("controller_all", ins, outs)


def _unpack(z: ca.SX, sl: StateLayout, params: ControllerParams) -> list[ca.SX]:
    s = sl.slices
    lay = controller_layout(params)
    parts = [z[s["x"]], z[s["A"]], z[s["mem"]], z[s["theta_u"]]]
    if sl.recurrent:
        parts.append(ca.reshape(z[s["dmem_dA"]], lay.n_pairs, lay.size))
    return parts


def _log(t: ca.SX, ref: ca.SX, c: list[ca.SX], omega: ca.SX, params: ControllerParams
         ) -> ca.SX:
    sat = ca.fabs(c[1]) > params.delta_max if params.saturated else 0
    return ca.vertcat(t, ref[0], c[0], c[1], c[6], c[7], omega, c[5], c[8], sat)


def continuous_step_function(
    params: ControllerParams,
    scenario: Scenario,
    *,
    plant: object | None = None,
    graph: ControllerGraph | None = None,
    h: float = 1e-3,
    substeps: int = 1,
) -> ca.Function:
    """``substeps`` RK4 steps of length ``h`` of the continuous closed loop.

    The state ``w = [psi, r, A_hat, theta_u_hat]`` follows
    ``[r, F + B delta + d_r, A_dot (eq. 25), theta_u_dot (eq. 26)]`` with ``delta`` from
    eq. (24) evaluated inside every RK4 stage; the memory (and, recurrent, its sensitivity)
    is held over one step and then replaced by the wavelet outputs at the step's start.

    Returns
    -------
    casadi.Function
        ``(z, t) -> (z_next, log)`` with ``z`` as :class:`StateLayout`, ``z_next`` at
        ``t + substeps h`` and ``log`` the :data:`LOG_FIELDS` at ``t``.
    """
    h = require_positive("h", h)
    substeps = require_count("substeps", substeps)
    plant = split_plant(params.plant_split) if plant is None else plant
    graph = controller_graph(params) if graph is None else graph
    ctrl = _controller_function(params, graph)
    sl = state_layout(params)
    z = ca.SX.sym("z", sl.size)
    t = ca.SX.sym("t")
    n_x, n_A = 2, sl.n_A

    def rates(tau: ca.SX, w: ca.SX, held: list[ca.SX]) -> ca.SX:
        x, A, th = w[:n_x], w[n_x:n_x + n_A], w[n_x + n_A:]
        c = ctrl(x, reference_triple(tau, scenario.heading), A, held[0], th, *held[1:])
        d_r = paper_disturbance(tau, x[1]) if scenario.disturbance else 0
        return ca.vertcat(plant.rhs(x, c[0], d_r), c[2], c[3])

    x, A, mem, th, *S = _unpack(z, sl, params)
    w = ca.vertcat(x, A, th)
    tau = t
    ref0 = reference_triple(t, scenario.heading)
    c0 = ctrl(x, ref0, A, mem, th, *S)
    d_r0 = paper_disturbance(t, x[1]) if scenario.disturbance else 0
    log = _log(t, ref0, c0, plant.uncertainty(x, c0[0], d_r0), params)
    held = [mem, *S]
    for _ in range(substeps):
        xs, As, ths = w[:n_x], w[n_x:n_x + n_A], w[n_x + n_A:]
        c = ctrl(xs, reference_triple(tau, scenario.heading), As, *held[:1], ths, *held[1:])
        k1 = rates(tau, w, held)
        k2 = rates(tau + h / 2, w + h / 2 * k1, held)
        k3 = rates(tau + h / 2, w + h / 2 * k2, held)
        k4 = rates(tau + h, w + h * k3, held)
        w = w + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        held = [c[4]] + ([ca.reshape(c[11], *held[1].shape)] if S else [])
        tau = tau + h
    parts = [w[:n_x], w[n_x:n_x + n_A], held[0], w[n_x + n_A:]]
    if S:
        parts.append(ca.vec(held[1]))
    z_next = ca.vertcat(*parts)
    return ca.Function("srwnn_continuous", [z, t], [z_next, log], ["z", "t"], ["z_next", "log"])


def sampled_step_with(
    params: ControllerParams,
    scenario: Scenario,
    *,
    plant: object | None = None,
    graph: ControllerGraph | None = None,
) -> ca.Function:
    """One sample of the sampled closed loop with a chosen plant and controller graph.

    The same construction as :func:`srwnn.numeric.rollout.sampled_step_function` (zero-order
    hold, ``scenario.substeps`` RK4 steps, Euler step of eqs. 25-26), with hooks.

    Returns
    -------
    casadi.Function
        ``(z, t) -> (z_next, log)``.
    """
    plant = split_plant(params.plant_split) if plant is None else plant
    graph = controller_graph(params) if graph is None else graph
    ctrl = _controller_function(params, graph)
    sl = state_layout(params)
    z = ca.SX.sym("z", sl.size)
    t = ca.SX.sym("t")
    x, A, mem, th, *S = _unpack(z, sl, params)
    ref = reference_triple(t, scenario.heading)
    c = ctrl(x, ref, A, mem, th, *S)
    d_r = paper_disturbance(t, x[1]) if scenario.disturbance else 0
    x_next = rk4_hold(plant, x, c[0], t, params.T, scenario.substeps, scenario.disturbance)
    parts = [x_next, c[9], c[4], c[10]]
    if S:
        parts.append(c[11])
    log = _log(t, ref, c, plant.uncertainty(x, c[0], d_r), params)
    return ca.Function("srwnn_sampled_with", [z, t], [ca.vertcat(*parts), log],
                       ["z", "t"], ["z_next", "log"])


@dataclass(frozen=True)
class Trajectory:
    """A rolled-out closed loop on a uniform grid.

    Attributes
    ----------
    t : numpy.ndarray
        Grid times ``t_0 .. t_n`` (``n + 1`` points).
    Z : numpy.ndarray
        State (:class:`StateLayout`) at every grid time, ``n_z x (n + 1)``.
    LOG : numpy.ndarray
        :data:`LOG_FIELDS` at ``t_0 .. t_{n-1}``.
    dt : float
        Grid spacing (``h * substeps`` continuous, ``T`` sampled).
    mode : {"continuous", "sampled"}
    params, scenario
    """

    t: np.ndarray
    Z: np.ndarray
    LOG: np.ndarray
    dt: float
    mode: str
    params: ControllerParams = field(repr=False)
    scenario: Scenario = field(repr=False)

    def log(self, name: str) -> np.ndarray:
        """One row of the log by name."""
        return self.LOG[LOG_FIELDS.index(name)]

    def part(self, name: str) -> np.ndarray:
        """One part of the state (``"x"``, ``"A"``, ``"mem"``, ``"theta_u"``) over the grid."""
        return self.Z[state_layout(self.params).slices[name]]


def rollout(
    params: ControllerParams | None = None,
    scenario: Scenario | None = None,
    *,
    mode: str = "continuous",
    seed: int = 0,
    A0: object | None = None,
    theta_u0: object | None = None,
    plant: object | None = None,
    graph: ControllerGraph | None = None,
    h: float = 1e-3,
    substeps: int = 1,
) -> Trajectory:
    """Roll the closed loop out in the continuous or the sampled mode.

    Parameters
    ----------
    params : ControllerParams, optional
    scenario : Scenario, optional
        Its horizon, initial state, reference and disturbance are used; ``substeps`` only in
        the sampled mode.
    mode : {"continuous", "sampled"}
    seed : int
        Seed of the initial weights when ``A0`` is not given.
    A0 : array_like, optional
        Initial SRWNN weights.
    theta_u0 : array_like, optional
        Initial ``theta_u_hat`` (default zero).
    plant, graph
        Hooks, see the module docstring.
    h : float
        Continuous mode: RK4 step, s.
    substeps : int
        Continuous mode: RK4 steps per grid point.

    Returns
    -------
    Trajectory

    Raises
    ------
    ValueError
        Unknown mode, bad step.
    srwnn.symbolic.errors.DivergenceError
        A non-finite or runaway signal (named, with its time).
    """
    params = ControllerParams() if params is None else params
    scenario = paper_scenario() if scenario is None else scenario
    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
    if mode == "continuous":
        step = continuous_step_function(params, scenario, plant=plant, graph=graph, h=h,
                                        substeps=substeps)
        dt = h * substeps
    else:
        step = sampled_step_with(params, scenario, plant=plant, graph=graph)
        dt = params.T
    n = int(round(scenario.horizon / dt))
    A = (initial_weights(controller_layout(params), seed) if A0 is None
         else np.asarray(A0, dtype=float).reshape(-1))
    z0 = state_layout(params).pack([scenario.psi0, scenario.r0], A, theta_u=theta_u0)
    t = np.arange(n) * dt
    Z, LOG = step.mapaccum("roll", n)(z0, t[None, :])
    Z = np.asarray(Z, dtype=float).reshape(z0.size, n)
    LOG = np.asarray(LOG, dtype=float).reshape(len(LOG_FIELDS), n)
    _check(params, z0, Z, LOG, t, seed if A0 is None else None, dt)
    return Trajectory(
        t=np.arange(n + 1) * dt, Z=np.hstack([z0[:, None], Z]), LOG=LOG, dt=dt, mode=mode,
        params=params, scenario=scenario,
    )
