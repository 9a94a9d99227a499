"""Lyapunov's V3 (eq. 27) along real trajectories of the matched case: checks that can fail.

In the matched case (:mod:`srwnn.verification.trajectory.matched`) the plant's uncertainty is
the design's own network with teacher weights, ``Omega = y(x | A*)``, so ``A~ = A* - A_hat``,
the remainder ``alpha`` of eq. (22) and ``V3`` are computable at every instant. Two
experiments here, a third in :mod:`srwnn.verification.trajectory.sampled`:

(a) :func:`check_continuous_decrease`: continuous mode, ``beta = 0``, no saturation. V3 must
    not increase beyond the integrator's error (estimated by halving the step), and the
    measured ``dV3/dt`` (central differences) must match the derived one (CasADi AD of
    eq. 27 along the closed loop, eq. 22 for Omega).
(b) :func:`check_boundary_layer_bound`: continuous, ``beta > 0``: the increase of V3 over
    every step stays below the derived bound
    ``V3_dot <= -K1 E1^2 - K2 E2^2 + delta_u_hat |E2| beta / (|E2| + beta)``, itself obtained
    by AD as the derived ``V3_dot`` at the worst admissible ``alpha = delta_u sign(E2)``.

``theta_u*`` (the unknown bound weights of Assumption 4) is part of V3; by default the checks
take the smallest constant bound along the trajectory, ``theta_u* = [max |alpha|, 0, 0]``,
which satisfies Assumption 4 there (docs/paper-notes.md, "Lyapunov along trajectories").

The derived expressions always come from the *correct* design; the trajectory may come from
another controller graph (a deliberately wrong one, ``controller=``), which is how the tests
make the checks fail. The paper's design and a user's design run through the same code.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from srwnn.numeric.simulate.continuous import Trajectory, rollout
from srwnn.numeric.simulate.rollout import active_disturbance
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import ControllerGraph, controller_graph
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.closed_loop import vdot3_function
from srwnn.symbolic.laws.error_dynamics import vdot3_bound_function
from srwnn.symbolic.plants.disturbance import evaluate_disturbance
from srwnn.symbolic.plants.matched import matched_omega, taylor_remainder
from srwnn.symbolic.plants.model import N_THETA_U
from srwnn.symbolic.scenarios.catalog import Scenario
from srwnn.symbolic.scenarios.reference import reference_triple
from srwnn.verification.result import CheckResult, data_sentence, source_of
from srwnn.verification.trajectory.matched import MatchedCase, matched_case, require_truncated

#: A controller hook: builds the graph that runs from the design (a deliberately wrong one
#: makes the checks fail); the design's own controller by default.
ControllerHook = Callable[[Design], ControllerGraph]


def hook_graph(controller: ControllerHook | None, design: Design) -> ControllerGraph | None:
    """The graph ``controller`` builds for ``design`` (None: the design's own)."""
    return None if controller is None else controller(design)


def signals_function(design: Design, scenario: Scenario, A_star: np.ndarray) -> ca.Function:
    """``(z, t, A*, theta*) -> [V3, Vdot3, alpha, E1, E2, delta_u_hat, Lambda_u]`` per point.

    Omega is the teacher's (:func:`srwnn.symbolic.plants.matched.matched_omega` with
    ``A_star``) plus the scenario's disturbance; alpha its eq. (22) remainder.
    """
    g = controller_graph(design.replace(delta_max=math.inf))
    s = g.symbols
    lay = state_layout(design)
    sl = lay.slices
    z = ca.SX.sym("z", lay.size)
    t = ca.SX.sym("t")
    A_star_sym = ca.SX.sym("A_star", design.approximator.n_A)
    th_star = ca.SX.sym("theta_u_star", N_THETA_U)
    x, A, mem, th = z[sl["x"]], z[sl["A"]], z[sl["mem"]], z[sl["theta_u"]]
    heading = design.plant.heading(x)
    ref = reference_triple(t, scenario.heading)
    inner = ca.Function("inner", [s.x, s.ref, s.A, s.mem, s.theta_u],
                        [g.omega_hat, g.domega_dA, g.law.E1, g.law.E2, g.law.delta_u_hat,
                         g.law.Lambda_u])
    omega_hat, dOdA, E1, E2, du_hat, lam = inner(heading, ref, A, mem, th)
    d_r = evaluate_disturbance(active_disturbance(design, scenario), t, x, design.plant.heading)
    omega = matched_omega(design, A_star, heading, t, scenario.heading) + d_r
    alpha = taylor_remainder(omega, omega_hat, dOdA, A, A_star_sym)
    V, Vdot = vdot3_function(design)(heading, ref, A, mem, th, A_star_sym, th_star, alpha)
    out = ca.vertcat(V, Vdot, alpha, E1, E2, du_hat, lam)
    return ca.Function("v3_signals", [z, t, A_star_sym, th_star], [out])


@dataclass(frozen=True)
class LyapunovTrace:
    """V3 and the quantities around it at every grid point of a trajectory.

    Attributes
    ----------
    t, V3, Vdot3, alpha, E1, E2, delta_u_hat, delta_u_star : numpy.ndarray
        ``Vdot3`` is the derived derivative at the true ``alpha``; ``delta_u_star`` is
        ``theta_u*^T Lambda_u``.
    theta_u_star : numpy.ndarray
    A_star : numpy.ndarray
    trajectory : Trajectory
    """

    t: np.ndarray
    V3: np.ndarray
    Vdot3: np.ndarray
    alpha: np.ndarray
    E1: np.ndarray
    E2: np.ndarray
    delta_u_hat: np.ndarray
    delta_u_star: np.ndarray
    theta_u_star: np.ndarray
    A_star: np.ndarray
    trajectory: Trajectory = field(repr=False)

    @property
    def largest_increase(self) -> float:
        """Largest rise of V3 between consecutive grid points (<= 0 if it never rises)."""
        return float(np.max(np.diff(self.V3)))


def lyapunov_trace(traj: Trajectory, A_star: object,
                   theta_u_star: object | None = None) -> LyapunovTrace:
    """Evaluate V3, its derived derivative and alpha along ``traj`` (of a matched case).

    Parameters
    ----------
    traj : Trajectory
        A run of a design on its matched plant (:func:`matched_case`).
    A_star : array_like
        The teacher weights of that plant (the optimal weights of eq. 21).
    theta_u_star : array_like, optional
        Bound weights of Assumption 4; default ``[max |alpha|, 0, 0]`` along ``traj``.
    """
    design, sc = traj.design, traj.scenario
    require_truncated(design)
    A_star = np.asarray(A_star, dtype=float).reshape(-1)
    fm = signals_function(design, sc, A_star).map(traj.t.size)
    probe = np.asarray(fm(traj.Z, traj.t[None, :], A_star, np.zeros(N_THETA_U)))
    if theta_u_star is None:
        theta_u_star = np.array([np.max(np.abs(probe[2])), 0.0, 0.0])
    theta_u_star = np.asarray(theta_u_star, dtype=float).reshape(N_THETA_U)
    out = np.asarray(fm(traj.Z, traj.t[None, :], A_star, theta_u_star))
    lam = out[6:9]
    return LyapunovTrace(
        t=traj.t, V3=out[0], Vdot3=out[1], alpha=out[2], E1=out[3], E2=out[4],
        delta_u_hat=out[5], delta_u_star=theta_u_star @ lam, theta_u_star=theta_u_star,
        A_star=A_star, trajectory=traj,
    )


def trace_matched(case: MatchedCase, graph: ControllerGraph | None, *, mode: str, seed: int,
                  h: float = 2e-3, theta_u_star: object | None = None) -> LyapunovTrace:
    """Run ``case`` (continuous or sampled) with ``graph`` and trace V3 along it."""
    kw = {"h": h} if mode == "continuous" else {}
    traj = rollout(case.design, case.scenario, mode=mode, seed=seed, graph=graph, **kw)
    return lyapunov_trace(traj, case.A_star, theta_u_star)


def continuous_matched_run(
    design: Design, *, seed: int = 0, A_star: object | None = None,
    scenario: Scenario | None = None, controller: ControllerHook | None = None,
    h: float = 2e-3, horizon: float | None = None, theta_u_star: object | None = None,
) -> LyapunovTrace:
    """Run the design's matched case in the continuous mode and trace V3 along it."""
    case = matched_case(design, scenario, A_star, horizon)
    return trace_matched(case, hook_graph(controller, case.design), mode="continuous",
                         seed=seed, h=h, theta_u_star=theta_u_star)


#: Case (a): a V3_dot mismatch above ``vdot_rtol`` is accepted as discretisation error only if
#: halving the step shrinks it to at most this fraction (first order gives 0.5).
CONVERGENCE_RATIO = 0.6


def vdot_mismatch(tr: LyapunovTrace) -> tuple[float, float]:
    """Median and largest ``|central-difference dV3/dt - derived V3_dot| / max |V3_dot|``."""
    measured = (tr.V3[2:] - tr.V3[:-2]) / (2 * tr.trajectory.dt)
    derived = tr.Vdot3[1:-1]
    scale = float(np.max(np.abs(derived))) or 1.0
    mismatch = np.abs(measured - derived) / scale
    return float(np.median(mismatch)), float(np.max(mismatch))


def _halved(design: Design, controller: ControllerHook | None, seed: int,
            A_star: object | None, scenario: Scenario | None, h: float, horizon: float
            ) -> tuple[LyapunovTrace, LyapunovTrace]:
    """The continuous run at ``h`` and at ``h / 2`` (same theta_u*, one graph)."""
    case = matched_case(design, scenario, A_star, horizon)
    graph = hook_graph(controller, case.design)
    tr = trace_matched(case, graph, mode="continuous", seed=seed, h=h)
    fine = trace_matched(case, graph, mode="continuous", seed=seed, h=h / 2,
                         theta_u_star=tr.theta_u_star)
    return tr, fine


def check_continuous_decrease(
    design: Design, *, seed: int = 0, A_star: object | None = None,
    scenario: Scenario | None = None, controller: ControllerHook | None = None,
    h: float = 2e-3, horizon: float = 20.0, safety: float = 10.0, vdot_rtol: float = 1e-3,
) -> CheckResult:
    """Case (a): continuous mode, ``beta = 0``, no saturation: V3 never increases.

    The integrator's error is estimated by running again at ``h / 2`` and comparing V3 on the
    common grid; the check passes when (i) the largest increase of V3 between grid points is
    at most ``safety`` times that error estimate, and (ii) the central-difference dV3/dt
    matches the derived V3_dot within ``vdot_rtol`` of ``max |V3_dot|`` (median over the
    grid, so isolated switching instants of ``sign(E2)`` do not decide it), or, above that,
    the mismatch converges: at ``h / 2`` it is at most :data:`CONVERGENCE_RATIO` of the
    mismatch at ``h`` (strong self-feedback makes the memory's unit delay an O(h) term).

    Parameters
    ----------
    design : Design
        ``beta`` and ``delta_max`` are overridden (0 and inf).
    controller : callable, optional
        ``controller(design) -> ControllerGraph``: the controller that runs (default: the
        design's own), called with the design on its matched plant.

    Returns
    -------
    CheckResult
        ``figure`` the largest increase of V3; ``data`` what was measured.
    """
    design = require_design(design).replace(beta=0.0, delta_max=math.inf)
    tr, fine = _halved(design, controller, seed, A_star, scenario, h, horizon)
    int_err = float(np.max(np.abs(fine.V3[::2] - tr.V3)))
    floor = 1e-12 * max(1.0, float(np.max(np.abs(tr.V3))))
    allowed = safety * int_err + floor
    inc = tr.largest_increase
    med, worst = vdot_mismatch(tr)
    med_fine, _ = vdot_mismatch(fine)
    # The memory is a unit delay of one integrator step, so the measured slope carries an
    # O(h) error when the self-feedback is strong; a right design's mismatch then shrinks
    # with h, a wrong design's (a model error) does not.
    converging = med_fine <= CONVERGENCE_RATIO * med
    passed = inc <= allowed and (med <= vdot_rtol or converging)
    data = {"largest_increase": inc, "integrator_error": int_err, "allowed": allowed,
            "V3_start": float(tr.V3[0]), "V3_end": float(tr.V3[-1]),
            "vdot_mismatch_median": med, "vdot_mismatch_max": worst,
            "vdot_mismatch_median_half_step": med_fine,
            "vdot_mismatch_converging": bool(converging),
            "theta_u_star": [float(v) for v in tr.theta_u_star], "h": h,
            "horizon": horizon, "seed": seed}
    return CheckResult(name="V3 non-increasing, continuous, beta = 0 (case a)",
                       passed=bool(passed), figure=inc, detail=data_sentence(data),
                       source=source_of(check_continuous_decrease), data=data)


def check_boundary_layer_bound(
    design: Design, *, seed: int = 0, A_star: object | None = None,
    scenario: Scenario | None = None, controller: ControllerHook | None = None,
    h: float = 2e-3, horizon: float = 20.0, safety: float = 10.0,
) -> CheckResult:
    """Case (b): continuous, ``beta > 0`` (Table 1's 0.7), no saturation.

    Over every grid step, ``V3(t+h) - V3(t) <= h max(bound(t), bound(t+h)) + tol`` where
    ``bound`` is the derived V3_dot at the worst admissible ``alpha = delta_u* sign(E2)``
    and ``tol`` is ``safety`` times the integrator's error (step halving). The check also
    requires ``bound`` to equal the proved closed form
    (:func:`srwnn.symbolic.laws.error_dynamics.vdot3_bound_function`) along the run, to within
    rounding (``1e-9`` of its largest magnitude).

    Raises
    ------
    ValueError
        If the design's beta is not > 0.
    """
    design = require_design(design).replace(delta_max=math.inf)
    beta = design.params.beta
    if beta <= 0:
        raise ValueError(f"beta must be > 0 for the boundary-layer check, got {beta!r}")
    tr, fine = _halved(design, controller, seed, A_star, scenario, h, horizon)
    int_err = float(np.max(np.abs(fine.V3[::2] - tr.V3)))
    bound = worst_case_bound(tr)
    dt = tr.trajectory.dt
    slack = dt * np.maximum(bound[:-1], bound[1:]) - np.diff(tr.V3)
    tol = safety * int_err + 1e-12 * max(1.0, float(np.max(np.abs(tr.V3))))
    worst = float(-np.min(slack))
    crosscheck = bound_crosscheck(tr, bound)
    cross_tol = 1e-9 * max(1.0, float(np.max(np.abs(bound))))
    data = {"largest_violation": worst, "tolerance": tol, "integrator_error": int_err,
            "bound_closed_form_tolerance": cross_tol,
            "largest_increase": tr.largest_increase, "beta": beta,
            "bound_max": float(np.max(bound)), "bound_closed_form_max_difference": crosscheck,
            "theta_u_star": [float(v) for v in tr.theta_u_star], "horizon": horizon,
            "seed": seed}
    return CheckResult(
        name="V3 increase within the boundary-layer bound, beta > 0 (case b)",
        passed=bool(worst <= tol and crosscheck <= cross_tol), figure=worst,
        detail=data_sentence(data), source=source_of(check_boundary_layer_bound), data=data)


def loop_inputs(tr: LyapunovTrace) -> list[np.ndarray]:
    """``(x, ref, A_hat, mem, theta_u_hat, A_star, theta_u_star)`` of
    :func:`srwnn.symbolic.laws.closed_loop.vdot3_function` at every grid point of ``tr``."""
    traj = tr.trajectory
    sl = state_layout(traj.design).slices
    t = ca.SX.sym("t")
    ref = ca.Function("r", [t], [reference_triple(t, traj.scenario.heading)]).map(traj.t.size)
    refs = np.asarray(ref(traj.t[None, :]))
    return [traj.Z[sl["x"]], refs, traj.Z[sl["A"]], traj.Z[sl["mem"]], traj.Z[sl["theta_u"]],
            tr.A_star, tr.theta_u_star]


def worst_case_bound(tr: LyapunovTrace) -> np.ndarray:
    """Derived V3_dot at ``alpha = delta_u* sign(E2)`` (the worst case of Assumption 4)."""
    f = vdot3_function(tr.trajectory.design)
    worst = tr.delta_u_star * np.sign(tr.E2)
    _, vd = f.map(tr.t.size)(*loop_inputs(tr), worst[None, :])
    return np.asarray(vd).ravel()


def bound_crosscheck(tr: LyapunovTrace, bound: np.ndarray) -> float:
    """Largest difference of ``bound`` from the closed-form bound of
    :func:`srwnn.symbolic.laws.error_dynamics.vdot3_bound_function` along ``tr``.

    The worst-case V3_dot equals ``-K1 E1^2 - K2 E2^2 + delta_u_hat beta |E2|/(|E2|+beta)``
    whatever ``theta_u*`` is (its terms cancel), so the two must agree to rounding.
    """
    fb = vdot3_bound_function(tr.trajectory.design).map(tr.t.size)  # gains only
    other = np.asarray(fb(tr.E1[None, :], tr.E2[None, :], tr.delta_u_hat[None, :])).ravel()
    return float(np.max(np.abs(other - bound)))


def flipped_adaptation_graph(design: Design) -> ControllerGraph:
    """The design with the sign of eq. (25) flipped: a deliberately wrong controller."""
    g = controller_graph(design)
    return replace(g, A_dot=-g.A_dot, A_next=g.symbols.A - design.params.T * g.A_dot)


__all__ = ["CONVERGENCE_RATIO", "ControllerHook", "LyapunovTrace", "bound_crosscheck",
           "check_boundary_layer_bound", "check_continuous_decrease", "continuous_matched_run",
           "flipped_adaptation_graph", "hook_graph", "loop_inputs", "lyapunov_trace",
           "signals_function", "trace_matched", "vdot_mismatch", "worst_case_bound"]
