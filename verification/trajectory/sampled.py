"""Case (c) of the trajectory checks: where and why V3 rises in the sampled, saturated loop.

:func:`sampled_attribution` runs the design's sampled controller (with its rudder limit) on
its matched plant (:mod:`srwnn.verification.trajectory.matched`) and attributes every sample
interval over which V3 rises to its largest cause: the boundary layer, ``|alpha| >
delta_u``, saturation, or sampling. :func:`check_sampling_remainder` makes it a check: what
is left to sampling must vanish as ``T -> 0``. Every part is a difference of V3_dot derived
by AD (:mod:`srwnn.symbolic.laws.closed_loop`); none is typed here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.closed_loop import closed_loop
from srwnn.symbolic.laws.error_dynamics import vdot3_bound_function
from srwnn.symbolic.scenarios.catalog import Scenario, paper_scenario
from srwnn.verification.result import CheckResult, data_sentence, source_of
from srwnn.verification.trajectory.lyapunov import (
    ControllerHook,
    LyapunovTrace,
    hook_graph,
    loop_inputs,
    trace_matched,
    worst_case_bound,
)
from srwnn.verification.trajectory.matched import matched_case

#: Causes a V3 increase of the sampled loop is attributed to, in report order.
CAUSES = ("boundary layer", "|alpha| > delta_u", "saturation", "sampling")


def held_command_vdot3(tr: LyapunovTrace, *commands: np.ndarray) -> list[np.ndarray]:
    """Derived V3_dot at the first ``n`` grid points with the plant fed each command series
    (length ``n``) instead of eq. (24) (:func:`closed_loop` with ``held_delta``), at the
    true alpha."""
    cmd = ca.SX.sym("u")
    cl = closed_loop(tr.trajectory.design, held_delta=cmd)
    syms, names = cl.symbols.inputs()
    n = commands[0].size
    f = ca.Function("vdot3_held", [*syms, cmd], [cl.vdot3], [*names, "u"], ["vdot3"]).map(n)
    ins = [v[:, :n] if v.ndim == 2 else v for v in loop_inputs(tr)]
    return [np.asarray(f(*ins, tr.alpha[None, :n], u[None, :])).ravel() for u in commands]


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
    design: Design, *, seed: int = 0, A_star: object | None = None,
    scenario: Scenario | None = None, controller: ControllerHook | None = None,
    theta_u_star: object | None = None,
) -> Attribution:
    """Case (c): sampled mode with saturation; attribute every rise of V3 to a cause.

    Over the sample interval ``[t_k, t_k + T)`` the rise ``dV = V3(t_{k+1}) - V3(t_k)`` is
    split, with the derived expressions at ``t_k``, into ``T`` times the derived V3_dot at the
    worst admissible ``alpha = delta_u* sign(E2)`` minus Theorem 1's ``-K1 E1^2 - K2 E2^2``
    (boundary layer; it equals ``delta_u_hat beta |E2|/(|E2|+beta)``), ``T`` times the
    derived V3_dot at the true alpha minus that worst case (``|alpha| > delta_u``; it equals
    ``E2 alpha - delta_u* |E2|``), ``T`` times the derived V3_dot with the applied command
    minus with eq. (24) unsaturated (saturation; it equals ``E2 B_bar (delta -
    delta_unsat)``), and the rest of ``dV`` beyond the continuous-time rate (sampling: the
    zero-order hold, the Euler step of eqs. 25-26 and the memory's delay). The cause is the
    largest positive part.

    Parameters
    ----------
    design : Design
    scenario : Scenario, optional
        Default the paper scenario without disturbance (the matched case).
    controller : callable, optional
        ``controller(design) -> ControllerGraph`` that runs instead of the design's own.
    """
    case = matched_case(design, scenario, A_star)
    tr = trace_matched(case, hook_graph(controller, case.design), mode="sampled", seed=seed,
                       theta_u_star=theta_u_star)
    traj, d = tr.trajectory, case.design
    T = d.params.T
    dV = np.diff(tr.V3)
    worst = worst_case_bound(tr)[:-1]
    theorem = np.asarray(vdot3_bound_function(d.replace(beta=0.0)).map(dV.size)(
        tr.E1[None, :-1], tr.E2[None, :-1], tr.delta_u_hat[None, :-1])).ravel()
    bl = T * (worst - theorem)
    ex = T * (tr.Vdot3[:-1] - worst)
    applied, unsat = held_command_vdot3(tr, traj.log("delta"), traj.log("delta_unsat"))
    sat = T * (applied - unsat)
    samp = dV - T * tr.Vdot3[:-1] - sat
    parts = np.vstack([bl, ex, sat, samp])
    tol = 1e-12 * max(1.0, float(np.max(np.abs(tr.V3))))
    rising = dV > tol
    cause_idx = np.argmax(parts, axis=0)
    rise_by = {c: 0.0 for c in CAUSES}
    count_by = {c: 0 for c in CAUSES}
    intervals: list[RiseInterval] = []
    k, n = 0, dV.size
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
    design: Design, *, seed: int = 0, A_star: object | None = None,
    scenario: Scenario | None = None, controller: ControllerHook | None = None,
    min_ratio: float = 1.5,
) -> CheckResult:
    """Case (c) as a check: what case (c) calls "sampling" must vanish as ``T -> 0``.

    Runs :func:`sampled_attribution` at ``T`` and ``T / 2`` (same number of RK4 substeps per
    sample, so the plant's integration error only shrinks) and compares the summed
    remainders. For the design the remainder per interval is O(T^2), so the sum halves
    (ratio ~ 2); a remainder that does not shrink is a continuous-time defect (e.g. an
    uncancelled A~ term from a wrong adaptation law), and the check fails when the ratio is
    below ``min_ratio``.
    """
    design = require_design(design)
    sc = paper_scenario(False) if scenario is None else scenario
    kw = dict(seed=seed, A_star=A_star, scenario=sc, controller=controller)
    coarse = sampled_attribution(design, **kw)
    fine = sampled_attribution(design.replace(T=design.params.T / 2), **kw)
    r_c, r_f = coarse.sampling_remainder, fine.sampling_remainder
    floor = 1e-12 * max(1.0, float(np.max(np.abs(coarse.trace.V3))))
    finite = math.isfinite(r_c) and math.isfinite(r_f)
    ratio = r_c / r_f if r_f > floor else math.inf
    data = {"remainder_T": r_c, "remainder_T_half": r_f, "ratio": ratio,
            "min_ratio": min_ratio, "T": design.params.T,
            "rise_by_cause": coarse.rise_by_cause,
            "samples_by_cause": coarse.samples_by_cause, "seed": seed}
    return CheckResult(
        name="V3 rises of the sampled loop vanish with T (case c)",
        passed=finite and bool(ratio >= min_ratio or r_c <= floor),
        figure=ratio if math.isfinite(ratio) else (None if finite else math.nan),
        detail=data_sentence(data), source=source_of(check_sampling_remainder), data=data)


__all__ = ["CAUSES", "Attribution", "RiseInterval", "check_sampling_remainder",
           "held_command_vdot3", "sampled_attribution"]
