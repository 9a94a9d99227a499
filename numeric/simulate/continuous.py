"""The continuous mode, and the sampled mode with any plant and any controller graph.

Continuous mode: the control law (eq. 24) and the adaptation laws (eqs. 25-26) sit inside the
ODE right-hand side, integrated by fixed-step RK4 with a small step ``h``; the SRWNN memory
is a unit delay by construction (eq. 7), so it is fed back once per integrator step. This is
the setting Theorem 1 speaks about (no sampling), used by :mod:`srwnn.verification`.

Both modes accept a ``plant`` (default: the design's; the matched case passes
:func:`srwnn.symbolic.plants.matched.matched_plant`) and a ``graph`` (default: the design's
controller; a test passes a deliberately wrong one, e.g. a flipped adaptation sign).
Everything is a CasADi graph rolled out with ``mapaccum``: no Python loop per step.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from srwnn.numeric.integrators import rk4
from srwnn.numeric.simulate.divergence import check_rollout
from srwnn.numeric.simulate.evaluate import checked_input
from srwnn.numeric.simulate.rollout import (
    LOG_FIELDS,
    active_disturbance,
    controller_outputs_function,
    plant_omega,
    plant_rate,
    require_plant,
    sample_log,
    sampled_step_function,
    unpack_state,
)
from srwnn.numeric.simulate.run import initial_state
from srwnn.numeric.state import start_state, state_layout
from srwnn.symbolic.controller import ControllerGraph, controller_graph
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.disturbance import evaluate_disturbance
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.scenarios.catalog import Scenario, as_scenario
from srwnn.symbolic.validate import require_count, require_positive

MODES = ("continuous", "sampled")


def continuous_step_function(
    design: Design,
    scenario: Scenario,
    *,
    plant: PlantModel | None = None,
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
    design = require_design(design)
    plant = design.plant if plant is None else require_plant(plant)
    graph = controller_graph(design) if graph is None else graph
    ctrl = controller_outputs_function(graph)
    names = ctrl.name_out()
    disturbance = active_disturbance(design, scenario)
    lay = state_layout(design)
    z = ca.SX.sym("z", lay.size)
    t = ca.SX.sym("t")
    n_x, n_A = lay.n_x, graph.symbols.A.numel()

    def evaluate(tau: ca.SX, w: ca.SX, held: list[ca.SX]) -> tuple[ca.SX, dict[str, ca.SX]]:
        # eq. (24) and eqs. (25)-(26) inside the right-hand side, memory held
        x, A, th = w[:n_x], w[n_x:n_x + n_A], w[n_x + n_A:]
        ref = design.law.reference(tau, scenario.heading)
        sig = dict(zip(names, ctrl(design.law.measure(design, plant, x), ref, A, held[0], th,
                                   *held[1:]),
                       strict=True))
        d = evaluate_disturbance(disturbance, tau, x, plant.heading)
        rate = ca.vertcat(plant_rate(plant, x, sig["delta"], tau, d), sig["A_dot"],
                          sig["theta_u_dot"])
        return rate, sig

    x, A, mem, th, *S = unpack_state(z, design)
    w = ca.vertcat(x, A, th)
    held = [mem, *S]
    _, sig0 = evaluate(t, w, held)
    d0 = evaluate_disturbance(disturbance, t, x, plant.heading)
    log = sample_log(t, design.law.reference(t, scenario.heading), sig0,
                     plant_omega(design, plant, x, sig0["delta"], t, d0), design)
    tau = t
    for _ in range(substeps):
        sig = evaluate(tau, w, held)[1]
        stage_times = (tau, tau + h / 2, tau + h)
        w = rk4(lambda j, ws, ts=stage_times, hd=held: evaluate(ts[j], ws, hd)[0], w, h, 1)
        # the unit delay of eq. (7): the wavelet outputs at the step's start feed the next
        held = [sig["mem_next"]] + ([ca.reshape(sig["dmem_dA_next"], *S[0].shape)] if S else [])
        tau = tau + h
    parts = [w[:n_x], w[n_x:n_x + n_A], held[0], w[n_x + n_A:]]
    if S:
        parts.append(ca.vec(held[1]))
    z_next = ca.vertcat(*parts)
    return ca.Function("srwnn_continuous", [z, t], [z_next, log], ["z", "t"], ["z_next", "log"])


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
    design, scenario
        What was run (``params`` is ``design.params``).
    """

    t: np.ndarray
    Z: np.ndarray
    LOG: np.ndarray
    dt: float
    mode: str
    design: Design = field(repr=False)
    scenario: Scenario = field(repr=False)

    def __post_init__(self) -> None:
        require_design(self.design)

    @property
    def params(self) -> ControllerParams:
        """The gains of the design that was run."""
        return self.design.params

    def log(self, name: str) -> np.ndarray:
        """One row of the log by name."""
        return self.LOG[LOG_FIELDS.index(name)]

    def part(self, name: str) -> np.ndarray:
        """One part of the state (``"x"``, ``"A"``, ``"mem"``, ``"theta_u"``) over the grid."""
        return self.Z[state_layout(self.design).slices[name]]


def rollout(
    design: Design,
    scenario: Scenario | None = None,
    *,
    mode: str = "continuous",
    seed: int = 0,
    A0: object | None = None,
    theta_u0: object | None = None,
    plant: PlantModel | None = None,
    graph: ControllerGraph | None = None,
    h: float = 1e-3,
    substeps: int = 1,
) -> Trajectory:
    """Roll the closed loop out in the continuous or the sampled mode.

    Parameters
    ----------
    design : Design
    scenario : Scenario, optional
        Its horizon, initial state, reference and disturbance are used; ``substeps`` only in
        the sampled mode.
    mode : {"continuous", "sampled"}
    seed : int
        Seed of the initial weights when ``A0`` is not given.
    A0 : array_like, optional
        Initial network weights.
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
        Not a Design; unknown mode, bad step, seed, ``A0`` or ``theta_u0``.
    srwnn.symbolic.errors.DivergenceError
        A non-finite or runaway signal (named, with its time).
    """
    design = require_design(design)
    scenario = as_scenario(scenario)
    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
    if mode == "continuous":
        step = continuous_step_function(design, scenario, plant=plant, graph=graph, h=h,
                                        substeps=substeps)
        dt = h * substeps
    else:
        step = sampled_step_function(design, scenario, plant=plant, graph=graph)
        dt = design.params.T
    n = int(round(scenario.horizon / dt))
    _, A = initial_state(design, scenario, seed, A0)  # refuses a bad seed or A0
    if theta_u0 is not None:
        theta_u0 = checked_input("theta_u0", theta_u0, (design.law.n_theta(design),))
    z0 = start_state(design, scenario, A, theta_u=theta_u0)
    t = np.arange(n) * dt
    Z, LOG = step.mapaccum("roll", n)(z0, t[None, :])
    Z = np.asarray(Z, dtype=float).reshape(z0.size, n)
    LOG = np.asarray(LOG, dtype=float).reshape(len(LOG_FIELDS), n)
    check_rollout(design, z0, Z, LOG, t, seed if A0 is None else None, dt)
    return Trajectory(
        t=np.arange(n + 1) * dt, Z=np.hstack([z0[:, None], Z]), LOG=LOG, dt=dt, mode=mode,
        design=design, scenario=scenario,
    )
