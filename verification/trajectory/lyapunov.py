"""Lyapunov's V3 (eq. 27) along real trajectories of the matched case: checks that can fail.

In the matched case (:mod:`srwnn.symbolic.plants.matched`) the plant's uncertainty is a static
teacher network ``Omega = Omega_hat(x | A*)``, so ``A~ = A* - A_hat``, the remainder
``alpha`` of eq. (22) and ``V3`` are computable at every instant. Three experiments:

(a) :func:`check_continuous_decrease`: continuous mode, ``beta = 0``, no saturation. V3 must
    not increase beyond the integrator's error (estimated by halving the step), and the
    measured ``dV3/dt`` (central differences) must match the derived one (CasADi AD of
    eq. 27 along the closed loop, eq. 22 for Omega).
(b) :func:`check_boundary_layer_bound`: continuous, ``beta > 0``: the increase of V3 over
    every step stays below the derived bound
    ``V3_dot <= -K1 E1^2 - K2 E2^2 + delta_u_hat |E2| beta / (|E2| + beta)``, itself obtained
    by AD as the derived ``V3_dot`` at the worst admissible ``alpha = delta_u sign(E2)``.
(c) :func:`sampled_attribution`: the paper's sampled controller with saturation: every sample
    interval over which V3 rises is attributed to its largest cause (boundary layer,
    ``|alpha| > delta_u``, saturation, sampling).

``theta_u*`` (the unknown bound weights of Assumption 4) is part of V3; by default the checks
take the smallest constant bound along the trajectory, ``theta_u* = [max |alpha|, 0, 0]``,
which satisfies Assumption 4 there (docs/paper-notes.md, "Lyapunov along trajectories").

The derived expressions always come from the *correct* design of ``params``; the trajectory
may come from another graph (a deliberately wrong design), which is how the tests make the
checks fail.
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
from srwnn.symbolic.design import Design as DesignObject
from srwnn.symbolic.design import as_design
from srwnn.symbolic.laws.error_dynamics import closed_loop, vdot3_bound_function, vdot3_function
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.disturbance import evaluate_disturbance
from srwnn.symbolic.plants.matched import taylor_remainder
from srwnn.symbolic.scenarios.catalog import Scenario, paper_scenario
from srwnn.symbolic.scenarios.reference import reference_triple
from srwnn.verification.trajectory.matched import (
    MatchedPlant,
    matched_case,
    on_paper_plant,
)
from srwnn.verification.trajectory.matched import require_truncated as _require_truncated

#: Causes a V3 increase of the sampled loop is attributed to, in report order.
CAUSES = ("boundary layer", "|alpha| > delta_u", "saturation", "sampling")

#: A controller design hook: builds the graph that runs from the design (or its params).
Design = Callable[[DesignObject], ControllerGraph]


@dataclass(frozen=True)
class TrajectoryCheck:
    """Outcome of one check along a trajectory (same fields as the other checks).

    Attributes
    ----------
    name : str
    passed : bool
    figure : float
        The headline number (e.g. the largest V3 increase).
    detail : dict
        Everything else measured, JSON-friendly.
    """

    name: str
    passed: bool
    figure: float
    detail: dict = field(default_factory=dict)

    def to_dict(self) -> dict[str, object]:
        """JSON-friendly form."""
        return {"name": self.name, "passed": bool(self.passed), "figure": float(self.figure),
                "detail": self.detail}


def _hook_graph(hook: Design | None, design: DesignObject) -> ControllerGraph | None:
    """The graph a wrong-design hook builds: called with the ControllerParams for the
    paper's design (the hooks' original contract), with the Design otherwise."""
    if hook is None:
        return None
    return hook(design.params if on_paper_plant(design) else design)


def _signals_function(params: DesignObject, scenario: Scenario, plant: object
                      ) -> ca.Function:
    """``(z, t, A*, theta*) -> [V3, Vdot3, alpha, E1, E2, delta_u_hat, Lambda_u]`` per point."""
    params = as_design(params)
    g = controller_graph(params.replace(delta_max=math.inf))
    s = g.symbols
    sl = state_layout(params).slices
    z = ca.SX.sym("z", state_layout(params).size)
    t = ca.SX.sym("t")
    A_star = ca.SX.sym("A_star", params.network.n_A)
    th_star = ca.SX.sym("theta_u_star", 3)
    x, A, mem, th = z[sl["x"]], z[sl["A"]], z[sl["mem"]], z[sl["theta_u"]]
    ref = reference_triple(t, scenario.heading)
    inner = ca.Function("inner", [s.x, s.ref, s.A, s.mem, s.theta_u],
                        [g.omega_hat, g.domega_dA, g.law.E1, g.law.E2, g.law.delta_u_hat,
                         g.law.Lambda_u])
    omega_hat, dOdA, E1, E2, du_hat, lam = inner(x, ref, A, mem, th)
    design = params
    d_r = evaluate_disturbance(active_disturbance(design, scenario), t, x, design.plant.heading)
    omega = (plant.uncertainty(x, 0, d_r, t) if isinstance(plant, MatchedPlant)
             else plant.uncertainty(x, 0, d_r))
    alpha = taylor_remainder(omega, omega_hat, dOdA, A, A_star)
    V, Vdot = vdot3_function(params)(x, ref, A, mem, th, A_star, th_star, alpha)
    out = ca.vertcat(V, Vdot, alpha, E1, E2, du_hat, lam)
    return ca.Function("v3_signals", [z, t, A_star, th_star], [out])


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


def lyapunov_trace(traj: Trajectory, plant: object, A_star: object,
                   theta_u_star: object | None = None) -> LyapunovTrace:
    """Evaluate V3, its derived derivative and alpha along ``traj``.

    Parameters
    ----------
    traj : Trajectory
    plant : TeacherPlant
        The plant the trajectory ran on (gives the true Omega, hence alpha).
    A_star : array_like
        Optimal weights of eq. (21) (the teacher's).
    theta_u_star : array_like, optional
        Bound weights of Assumption 4; default ``[max |alpha|, 0, 0]`` along ``traj``.
    """
    params, sc = traj.design or as_design(traj.params), traj.scenario
    _require_truncated(params)
    f = _signals_function(params, sc, plant)
    n = traj.t.size
    A_star = np.asarray(A_star, dtype=float).reshape(-1)
    fm = f.map(n)
    probe = np.asarray(fm(traj.Z, traj.t[None, :], A_star, np.zeros(3)))
    alpha = probe[2]
    if theta_u_star is None:
        theta_u_star = np.array([np.max(np.abs(alpha)), 0.0, 0.0])
    theta_u_star = np.asarray(theta_u_star, dtype=float).reshape(3)
    out = np.asarray(fm(traj.Z, traj.t[None, :], A_star, theta_u_star))
    lam = out[6:9]
    return LyapunovTrace(
        t=traj.t, V3=out[0], Vdot3=out[1], alpha=out[2], E1=out[3], E2=out[4],
        delta_u_hat=out[5], delta_u_star=theta_u_star @ lam, theta_u_star=theta_u_star,
        A_star=A_star, trajectory=traj,
    )


def continuous_matched_run(
    params: ControllerParams, *, seed: int = 0, A_star: object | None = None,
    scenario: Scenario | None = None, graph: ControllerGraph | None = None,
    h: float = 2e-3, horizon: float | None = None, theta_u_star: object | None = None,
) -> LyapunovTrace:
    """Run the matched case in the continuous mode and trace V3 along it."""
    sc, plant, A_star, design = matched_case(params, scenario, A_star)
    if horizon is not None:
        sc = replace(sc, horizon=horizon)
        if isinstance(plant, MatchedPlant):
            plant = MatchedPlant(plant.design, plant.A_star, sc)
    traj = rollout(design, sc, mode="continuous", seed=seed, plant=plant, graph=graph, h=h)
    return lyapunov_trace(traj, plant, A_star, theta_u_star)


#: Case (a): a V3_dot mismatch above ``vdot_rtol`` is accepted as discretisation error only if
#: halving the step shrinks it to at most this fraction (first order gives 0.5).
CONVERGENCE_RATIO = 0.6


def _vdot_mismatch(tr: LyapunovTrace) -> tuple[float, float]:
    """Median and largest ``|central-difference dV3/dt - derived V3_dot| / max |V3_dot|``."""
    measured = (tr.V3[2:] - tr.V3[:-2]) / (2 * tr.trajectory.dt)
    derived = tr.Vdot3[1:-1]
    scale = float(np.max(np.abs(derived))) or 1.0
    mismatch = np.abs(measured - derived) / scale
    return float(np.median(mismatch)), float(np.max(mismatch))


def check_continuous_decrease(
    params: ControllerParams | None = None, *, seed: int = 0, A_star: object | None = None,
    scenario: Scenario | None = None, design: Design | None = None,
    h: float = 2e-3, horizon: float = 20.0, safety: float = 10.0,
    vdot_rtol: float = 1e-3,
) -> TrajectoryCheck:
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
    params : ControllerParams, optional
        ``beta`` and ``delta_max`` are overridden (0 and inf).
    design : callable, optional
        ``design(params) -> ControllerGraph``: the design that runs (default: the correct
        one), called with the overridden params (the Design for a user's design).
    """
    params = as_design(params).replace(beta=0.0, delta_max=math.inf)
    graph = _hook_graph(design, params)
    kw = dict(seed=seed, A_star=A_star, scenario=scenario, graph=graph, horizon=horizon)
    tr = continuous_matched_run(params, h=h, **kw)
    fine = continuous_matched_run(params, h=h / 2, theta_u_star=tr.theta_u_star, **kw)
    int_err = float(np.max(np.abs(fine.V3[::2] - tr.V3)))
    floor = 1e-12 * max(1.0, float(np.max(np.abs(tr.V3))))
    allowed = safety * int_err + floor
    inc = tr.largest_increase
    med, worst = _vdot_mismatch(tr)
    med_fine, _ = _vdot_mismatch(fine)
    # The memory is a unit delay of one integrator step, so the measured slope carries an
    # O(h) error when the self-feedback is strong; a right design's mismatch then shrinks
    # with h, a wrong design's (a model error) does not.
    converging = med_fine <= CONVERGENCE_RATIO * med
    passed = inc <= allowed and (med <= vdot_rtol or converging)
    return TrajectoryCheck(
        name="V3 non-increasing, continuous, beta = 0 (case a)",
        passed=bool(passed), figure=inc,
        detail={"largest_increase": inc, "integrator_error": int_err, "allowed": allowed,
                "V3_start": float(tr.V3[0]), "V3_end": float(tr.V3[-1]),
                "vdot_mismatch_median": med, "vdot_mismatch_max": worst,
                "vdot_mismatch_median_half_step": med_fine,
                "vdot_mismatch_converging": bool(converging),
                "theta_u_star": [float(v) for v in tr.theta_u_star], "h": h,
                "horizon": horizon, "seed": seed},
    )


def check_boundary_layer_bound(
    params: ControllerParams | None = None, *, seed: int = 0, A_star: object | None = None,
    scenario: Scenario | None = None, design: Design | None = None,
    h: float = 2e-3, horizon: float = 20.0, safety: float = 10.0,
) -> TrajectoryCheck:
    """Case (b): continuous, ``beta > 0`` (default Table 1's 0.7), no saturation.

    Over every grid step, ``V3(t+h) - V3(t) <= h max(bound(t), bound(t+h)) + tol`` where
    ``bound`` is the derived V3_dot at the worst admissible ``alpha = delta_u* sign(E2)``
    and ``tol`` is ``safety`` times the integrator's error (step halving). The check also
    requires ``bound`` to equal the proved closed form
    (:func:`srwnn.symbolic.laws.error_dynamics.vdot3_bound_function`) along the run, to within
    rounding (``1e-9`` of its largest magnitude).
    """
    params = as_design(params).replace(delta_max=math.inf)
    beta = params.params.beta
    if beta <= 0:
        raise ValueError(f"beta must be > 0 for the boundary-layer check, got {beta!r}")
    graph = _hook_graph(design, params)
    kw = dict(seed=seed, A_star=A_star, scenario=scenario, graph=graph, horizon=horizon)
    tr = continuous_matched_run(params, h=h, **kw)
    fine = continuous_matched_run(params, h=h / 2, theta_u_star=tr.theta_u_star, **kw)
    int_err = float(np.max(np.abs(fine.V3[::2] - tr.V3)))
    bound = _worst_case_bound(tr)
    dt = tr.trajectory.dt
    slack = dt * np.maximum(bound[:-1], bound[1:]) - np.diff(tr.V3)
    tol = safety * int_err + 1e-12 * max(1.0, float(np.max(np.abs(tr.V3))))
    worst = float(-np.min(slack))
    crosscheck = _bound_crosscheck(params, tr, bound)
    cross_tol = 1e-9 * max(1.0, float(np.max(np.abs(bound))))
    return TrajectoryCheck(
        name="V3 increase within the boundary-layer bound, beta > 0 (case b)",
        passed=bool(worst <= tol and crosscheck <= cross_tol), figure=worst,
        detail={"largest_violation": worst, "tolerance": tol, "integrator_error": int_err,
                "bound_closed_form_tolerance": cross_tol,
                "largest_increase": tr.largest_increase, "beta": beta,
                "bound_max": float(np.max(bound)), "bound_closed_form_max_difference": crosscheck,
                "theta_u_star": [float(v) for v in tr.theta_u_star], "horizon": horizon,
                "seed": seed},
    )


def _loop_inputs(tr: LyapunovTrace) -> list[np.ndarray]:
    """``(x, ref, A_hat, mem, theta_u_hat, A_star, theta_u_star)`` of
    :func:`srwnn.symbolic.laws.error_dynamics.vdot3_function` at every grid point of ``tr``."""
    traj = tr.trajectory
    sl = state_layout(traj.design or traj.params).slices
    t = ca.SX.sym("t")
    ref = ca.Function("r", [t], [reference_triple(t, traj.scenario.heading)]).map(traj.t.size)
    refs = np.asarray(ref(traj.t[None, :]))
    return [traj.Z[sl["x"]], refs, traj.Z[sl["A"]], traj.Z[sl["mem"]], traj.Z[sl["theta_u"]],
            tr.A_star, tr.theta_u_star]


def _worst_case_bound(tr: LyapunovTrace) -> np.ndarray:
    """Derived V3_dot at ``alpha = delta_u* sign(E2)`` (the worst case of Assumption 4)."""
    f = vdot3_function(tr.trajectory.design or tr.trajectory.params)
    worst = tr.delta_u_star * np.sign(tr.E2)
    _, vd = f.map(tr.t.size)(*_loop_inputs(tr), worst[None, :])
    return np.asarray(vd).ravel()


def _held_command_vdot3(tr: LyapunovTrace, *commands: np.ndarray) -> list[np.ndarray]:
    """Derived V3_dot at the first ``n`` grid points with the plant fed each command series
    (length ``n``) instead of eq. (24) (:func:`closed_loop` with ``held_delta``), at the
    true alpha."""
    params = tr.trajectory.design or tr.trajectory.params
    cmd = ca.SX.sym("u")
    cl = closed_loop(params, held_delta=cmd)
    syms, names = cl.symbols.inputs()
    n = commands[0].size
    f = ca.Function("vdot3_held", [*syms, cmd], [cl.vdot3], [*names, "u"], ["vdot3"]).map(n)
    ins = [v[:, :n] if v.ndim == 2 else v for v in _loop_inputs(tr)]
    return [np.asarray(f(*ins, tr.alpha[None, :n], u[None, :])).ravel() for u in commands]


def _bound_crosscheck(params: DesignObject, tr: LyapunovTrace, bound: np.ndarray) -> float:
    """Largest difference of ``bound`` from the closed-form bound of
    :func:`srwnn.symbolic.laws.error_dynamics.vdot3_bound_function` along ``tr``.

    The worst-case V3_dot equals ``-K1 E1^2 - K2 E2^2 + delta_u_hat beta |E2|/(|E2|+beta)``
    whatever ``theta_u*`` is (its terms cancel), so the two must agree to rounding.
    """
    fb = vdot3_bound_function(as_design(params).params).map(tr.t.size)  # gains only
    other = np.asarray(fb(tr.E1[None, :], tr.E2[None, :], tr.delta_u_hat[None, :])).ravel()
    return float(np.max(np.abs(other - bound)))


@dataclass(frozen=True)
class RiseInterval:
    """A run of consecutive sample intervals over which V3 rose."""

    start: float
    end: float
    increase: float
    cause: str
    samples: int

    def to_dict(self) -> dict[str, object]:
        """JSON-friendly form."""
        return {"start": self.start, "end": self.end, "increase": self.increase,
                "cause": self.cause, "samples": self.samples}


@dataclass(frozen=True)
class Attribution:
    """Case (c): where and why V3 rises in the sampled, saturated loop.

    Attributes
    ----------
    intervals : list of RiseInterval
    rise_by_cause : dict
        Total rise of V3 attributed to each of :data:`CAUSES`.
    samples_by_cause : dict
        Number of rising sample intervals per cause.
    trace : LyapunovTrace
    parts : numpy.ndarray
        ``(4, n)``: each sample interval's rise split into the parts of :data:`CAUSES`, in
        that order (see :func:`sampled_attribution`).
    """

    intervals: list[RiseInterval]
    rise_by_cause: dict[str, float]
    samples_by_cause: dict[str, int]
    trace: LyapunovTrace = field(repr=False)
    parts: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((4, 0)))

    @property
    def sampling_remainder(self) -> float:
        """Sum over all sample intervals of ``|dV - T V3_dot - saturation part|``."""
        return float(np.sum(np.abs(self.parts[3])))

    def to_dict(self) -> dict[str, object]:
        """JSON-friendly form (intervals capped at 50)."""
        return {"n_intervals": len(self.intervals),
                "rise_by_cause": self.rise_by_cause,
                "samples_by_cause": self.samples_by_cause,
                "V3_start": float(self.trace.V3[0]), "V3_end": float(self.trace.V3[-1]),
                "intervals": [iv.to_dict() for iv in self.intervals[:50]]}


def sampled_attribution(
    params: ControllerParams | None = None, *, seed: int = 0, A_star: object | None = None,
    scenario: Scenario | None = None, design: Design | None = None,
    theta_u_star: object | None = None,
) -> Attribution:
    """Case (c): sampled mode with saturation; attribute every rise of V3 to a cause.

    Over the sample interval ``[t_k, t_k + T)`` the rise ``dV = V3(t_{k+1}) - V3(t_k)`` is
    split, with the derived expressions at ``t_k``, into
``T`` times the derived V3_dot at the worst admissible ``alpha = delta_u* sign(E2)``
    minus Theorem 1's ``-K1 E1^2 - K2 E2^2`` (boundary layer; it equals
    ``delta_u_hat beta |E2|/(|E2|+beta)``), ``T`` times the derived V3_dot at the true
    alpha minus that worst case (``|alpha| > delta_u``; it equals
    ``E2 alpha - delta_u* |E2|``), ``T`` times the derived V3_dot with the applied command
    minus with eq. (24) unsaturated (saturation; it equals ``E2 B_bar (delta -
    delta_unsat)``), and the rest of ``dV`` beyond the continuous-time rate (sampling: the
    zero-order hold, the Euler step of eqs. 25-26 and the memory's delay). The cause is the
    largest positive part. Every part is a difference of V3_dot derived by AD
    (:mod:`srwnn.symbolic.laws.error_dynamics`); none is typed here.

    Parameters
    ----------
    params : ControllerParams, optional
        Default Table 1 (``beta = 0.7``, ``delta_max = 0.5``).
    scenario : Scenario, optional
        Default the paper scenario without disturbance (the matched case).
    """
    sc, plant, A_star, params = matched_case(params, scenario, A_star)
    graph = _hook_graph(design, params)
    traj = rollout(params, sc, mode="sampled", seed=seed, plant=plant, graph=graph)
    tr = lyapunov_trace(traj, plant, A_star, theta_u_star)
    T = params.params.T
    dV = np.diff(tr.V3)
    worst = _worst_case_bound(tr)[:-1]
    theorem = np.asarray(vdot3_bound_function(params.params.replace(beta=0.0)).map(dV.size)(
        tr.E1[None, :-1], tr.E2[None, :-1], tr.delta_u_hat[None, :-1])).ravel()
    bl = T * (worst - theorem)
    ex = T * (tr.Vdot3[:-1] - worst)
    applied, unsat = _held_command_vdot3(tr, traj.log("delta"), traj.log("delta_unsat"))
    sat = T * (applied - unsat)
    samp = dV - T * tr.Vdot3[:-1] - sat
    parts = np.vstack([bl, ex, sat, samp])
    tol = 1e-12 * max(1.0, float(np.max(np.abs(tr.V3))))
    rising = dV > tol
    cause_idx = np.argmax(parts, axis=0)
    rise_by = {c: 0.0 for c in CAUSES}
    count_by = {c: 0 for c in CAUSES}
    intervals: list[RiseInterval] = []
    k = 0
    n = dV.size
    while k < n:
        if not rising[k]:
            k += 1
            continue
        j = k
        while j < n and rising[j]:
            rise_by[CAUSES[cause_idx[j]]] += float(dV[j])
            count_by[CAUSES[cause_idx[j]]] += 1
            j += 1
        seg = parts[:, k:j].clip(min=0).sum(axis=1)
        intervals.append(RiseInterval(start=float(tr.t[k]), end=float(tr.t[j]),
                                      increase=float(dV[k:j].sum()),
                                      cause=CAUSES[int(np.argmax(seg))], samples=j - k))
        k = j
    return Attribution(intervals, rise_by, count_by, tr, parts)


def check_sampling_remainder(
    params: ControllerParams | None = None, *, seed: int = 0, A_star: object | None = None,
    scenario: Scenario | None = None, design: Design | None = None, min_ratio: float = 1.5,
) -> TrajectoryCheck:
    """Case (c) as a check: what case (c) calls "sampling" must vanish as ``T -> 0``.

    Runs :func:`sampled_attribution` at ``T`` and ``T / 2`` (same number of RK4 substeps per
    sample, so the plant's integration error only shrinks) and compares the summed
    remainders. For the
    design the remainder per interval is O(T^2), so the sum halves (ratio ~ 2); a remainder
    that does not shrink is a continuous-time defect (e.g. an uncancelled A~ term from a
    wrong adaptation law), and the check fails when the ratio is below ``min_ratio``.
    """
    params = as_design(params)
    sc = paper_scenario(False) if scenario is None else scenario
    kw = dict(seed=seed, A_star=A_star, design=design)
    coarse = sampled_attribution(params, scenario=sc, **kw)
    fine = sampled_attribution(params.replace(T=params.params.T / 2), scenario=sc, **kw)
    r_c, r_f = coarse.sampling_remainder, fine.sampling_remainder
    floor = 1e-12 * max(1.0, float(np.max(np.abs(coarse.trace.V3))))
    ratio = r_c / r_f if r_f > floor else math.inf
    return TrajectoryCheck(
        name="V3 rises of the sampled loop vanish with T (case c)",
        passed=bool(ratio >= min_ratio or r_c <= floor), figure=ratio,
        detail={"remainder_T": r_c, "remainder_T_half": r_f, "ratio": ratio,
                "min_ratio": min_ratio, "T": params.params.T,
                "rise_by_cause": coarse.rise_by_cause,
                "samples_by_cause": coarse.samples_by_cause, "seed": seed},
    )


def run_trajectory_checks(params: ControllerParams | None = None, *, quick: bool = False
                          ) -> list[TrajectoryCheck]:
    """Cases (a), (b) and (c) at ``params`` (Table 1 by default); ``quick`` shortens (a), (b)."""
    horizon = 5.0 if quick else 20.0
    return [check_continuous_decrease(params, horizon=horizon),
            check_boundary_layer_bound(params, horizon=horizon),
            check_sampling_remainder(params)]


def flipped_adaptation_graph(params: DesignObject | ControllerParams) -> ControllerGraph:
    """The design with the sign of eq. (25) flipped: a deliberately wrong design."""
    design = as_design(params)
    g = controller_graph(design)
    return replace(g, A_dot=-g.A_dot, A_next=g.symbols.A - design.params.T * g.A_dot)
