"""The generalised cancellation: the A_tilde and theta_tilde terms of V3_dot are exactly the
modification's stated terms (issue 15 item 3; zero for ``none``, which is the paper's
cancellation, item 1 of the proof of Theorem 1).

Along the design's own closed loop (:func:`srwnn.symbolic.laws.closed_loop.closed_loop`),
with V3_dot at Assumption 4's worst case (``alpha`` replaced as the law derivation does,
:mod:`srwnn.symbolic.law_derivation`), the claim is, for every value of the symbols,

    dV3_dot/dA_tilde     = -(d^2 V/dA_tilde^2) Delta_A,
    dV3_dot/dtheta_tilde = +(d^2 V/dtheta_tilde^2) Delta_theta,

where ``(Delta_A, Delta_theta) = modification.stated_change(solved rates, ctx)`` is the change
the modification states, written independently of its ``rates()``, at the same symbols, and
the Hessians are CasADi's of the design's Lyapunov candidate (``I/lambda1``, ``I/lambda2``
for V3; the derivatives are at fixed A_hat, theta_hat: ``d/dA_tilde = d/dA*``,
``d/dtheta_tilde = -d/dtheta*``). A sign flipped in ``rates()`` or in ``stated_change()``, a
wrong gradient in the law, or a network whose ``dy_dA`` is not its derivative leaves a
residual and fails.

This module builds the claim's expressions (:func:`stated_terms`) and evaluates it
numerically; the exact proof is :mod:`srwnn.verification.proofs.stated_exact` and the check
that combines the two :func:`srwnn.verification.proofs.stated_results.stated_terms_check`.
Two ways establish it, and the result says which:

- **exact** (sympy, gains and the modification's settings symbolic, every wall-clock bounded
  by :func:`srwnn.verification.proofs.budget.within_budget`): without Max/Min/Piecewise the
  residual is decided directly (:func:`srwnn.verification.proofs.sympy_loop.vanishes`, the
  sign of E2 split). With them (projection, dead zone) it is decided in two exact steps
  whose sum is the claim: the loop step, ``dV3_dot/dA_tilde + H (rates(y) - y) = 0`` with
  every branch atom kept opaque (the same atoms on both sides), and the operator step,
  ``rates(y) - y = stated_change(y)`` for free ``y``, weights, E2 and settings, by case
  splits on the branch conditions (:func:`srwnn.verification.proofs.piecewise.decide_zero`;
  floating constants read as the decimals they are written as, ``0.1 = 1/10``, and each
  setting on its validated domain, ``Modification.lower_bounds``);
- **numeric** (always run): the residual on the design's numeric graph at random points at
  several scales (weights across a projection's boundary, E2 across a dead zone); a
  residual above :data:`NUMERIC_TOL` is a counterexample. When the exact proof is undecided
  (budget spent, a region neither proved nor refuted) this is what establishes the claim,
  and only if the modification acted at some of the points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.adaptation import design_adaptation
from srwnn.symbolic.laws.closed_loop import closed_loop
from srwnn.symbolic.laws.error_dynamics import AdaptationHook, ClosedLoop
from srwnn.symbolic.laws.modifications import Modification, RateContext
from srwnn.symbolic.laws.signals import aux_names, measured_size

#: Random points of the numeric evaluation.
NUMERIC_POINTS = 200

#: Largest relative residual ``|D| / (1 + |dV3_dot/dtilde| + |H Delta|)`` accepted.
NUMERIC_TOL = 1e-8


@dataclass(frozen=True)
class StatedTerms:
    """The expressions of the claim, in the closed loop's symbols.

    Attributes
    ----------
    closed : ClosedLoop
    solved : tuple of casadi.SX
        The laws solved from V3 (eq. 27) at the loop's symbols, ``y``.
    rates, stated : tuple of casadi.SX
        ``modification.rates(y, ctx)`` and ``modification.stated_change(y, ctx)``.
    coef : tuple of casadi.SX
        ``dV3_dot/dA_tilde`` and ``dV3_dot/dtheta_tilde`` at the worst admissible alpha.
    hessians : tuple of casadi.SX
        ``d^2 V/dA_tilde^2`` and ``d^2 V/dtheta_tilde^2`` (AD of the candidate).
    residual : casadi.SX
        The claim's residual, ``[coef_A + H_A Delta_A; coef_th - H_th Delta_th]``.
    loop_residual : casadi.SX
        The same with ``rates(y) - y`` for the stated change (the loop step).
    scale : casadi.SX
        ``1 + |coef| + |H Delta|`` per entry (of the numeric residual).
    """

    closed: ClosedLoop
    solved: tuple[ca.SX, ca.SX]
    rates: tuple[ca.SX, ca.SX]
    stated: tuple[ca.SX, ca.SX]
    coef: tuple[ca.SX, ca.SX]
    hessians: tuple[ca.SX, ca.SX]
    residual: ca.SX
    loop_residual: ca.SX
    scale: ca.SX


def settings_symbols(modification: Modification) -> dict[str, ca.SX]:
    """One CasADi symbol per setting of ``modification`` (the proofs keep them free)."""
    return {name: ca.SX.sym(name) for name in modification.settings()}


def stated_terms(design: Design, *, gains: dict[str, object] | None = None,
                 adaptation: AdaptationHook | None = None) -> StatedTerms:
    """Build the claim's expressions for ``design`` (its laws, or ``adaptation``'s).

    Raises
    ------
    srwnn.symbolic.law_derivation.DerivationError
        If no law can be solved from the candidate (one not quadratic in the weight errors
        gives laws that need A*: then there are no solved rates to state a change of).
    """
    design = require_design(design)
    gains = dict(gains or {})
    mod = design.modification
    cl = closed_loop(design, gains=gains, adaptation=adaptation)
    s = cl.symbols
    law_gains = {k: v for k, v in gains.items() if k not in mod.settings()}
    solved = design_adaptation(design.replace(modification="none"), s.x, s.ref, s.A_hat,
                               s.mem, s.theta_u_hat, s.dmem_dA, aux=s.aux,
                               gains=law_gains or None)
    ctx = RateContext(A_hat=s.A_hat, theta_u_hat=s.theta_u_hat, E2=cl.E2,
                      lambda1=cl.gains["lambda1"], lambda2=cl.gains["lambda2"],
                      positive=design.approximator.positive,
                      overrides={k: v for k, v in gains.items() if k in mod.settings()})
    rates = mod.rates(solved[0], solved[1], ctx)
    stated = mod.stated_change(solved[0], solved[1], ctx)
    worst = (ca.substitute(cl.vdot3, s.alpha, ca.SX(0))
             + ca.fabs(ca.jacobian(cl.vdot3, s.alpha)) * cl.delta_u)  # eq. (23)
    coef_A = ca.jacobian(worst, s.A_star).T
    coef_th = -ca.jacobian(worst, s.theta_u_star).T
    # constant for a candidate from which laws can be solved at all (quadratic in the
    # weight errors, as eq. 27 is): the derivation above refuses any other
    H_A = ca.hessian(cl.v3, s.A_star)[0]
    H_th = ca.hessian(cl.v3, s.theta_u_star)[0]
    HA_S, Hth_S = ca.mtimes(H_A, stated[0]), ca.mtimes(H_th, stated[1])
    residual = ca.vertcat(coef_A + HA_S, coef_th - Hth_S)
    loop_residual = ca.vertcat(coef_A + ca.mtimes(H_A, rates[0] - solved[0]),
                               coef_th - ca.mtimes(H_th, rates[1] - solved[1]))
    scale = 1 + ca.fabs(ca.vertcat(coef_A, coef_th)) + ca.fabs(ca.vertcat(HA_S, Hth_S))
    return StatedTerms(cl, solved, rates, stated, (coef_A, coef_th), (H_A, H_th), residual,
                       loop_residual, scale)


# ---- the numeric evaluation ---------------------------------------------------------------

def sample_point(design: Design, rng: np.random.Generator) -> list[np.ndarray]:
    """Inputs of the closed loop at one random point, at a random scale.

    E2 is drawn log-uniformly in [1e-4, 10] (inside and past a dead zone), the weights at a
    scale in [0.1, 5] (inside, across and past a projection's boundary).
    """
    net, p = design.approximator, design.params
    E1, psi_d, dpsi = rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-1.3, 1.3)
    E2 = rng.choice([-1, 1]) * 10 ** rng.uniform(-4, 1)
    x = np.array([psi_d + E1, E2 - p.k1 * E1 + dpsi])
    ref = np.array([psi_d, dpsi, rng.uniform(-1, 1)])
    scale = 10 ** rng.uniform(-1, 0.7)
    A = rng.normal(size=net.n_A) * scale
    for i in net.positive:
        A[i] = rng.uniform(0.0, 1.3 * scale + 0.1)
    th = rng.normal(size=3) * scale
    pts = [x, ref, A, rng.uniform(-0.5, 0.5, net.n_mem), th,
           A + rng.normal(size=net.n_A), th + rng.normal(size=3), np.zeros(1)]
    if net.recurrent:
        pts.append(rng.normal(size=(net.n_mem, net.n_A)))
    # drawn last, so that the paper's points stay as they were: the measured extras (the
    # (v, r) map's sway velocity), the controller's own states (a kept rudder command) and
    # a free applied command (a law that claims V3_dot ignores it)
    n_extra, n_aux = measured_size(design) - len(x), len(aux_names(design))
    if n_extra:
        pts[0] = np.concatenate([x, rng.uniform(-1, 1, n_extra)])
    if n_aux:
        pts.append(rng.uniform(-0.5, 0.5, n_aux))
    if design.law.free_command:
        pts.append(rng.uniform(-0.5, 0.5, 1))
    return pts


def numeric_evaluation(design: Design, *, adaptation: AdaptationHook | None = None,
                       points: int = NUMERIC_POINTS, seed: int = 0) -> dict[str, object]:
    """The claim's residual on the design's numeric graph at ``points`` random points.

    Returns
    -------
    dict
        ``max_residual`` (relative, NaN counts as infinite), ``points``, ``active`` (points
        where the stated change is not 0), ``counterexample`` (the worst point's inputs when
        above :data:`NUMERIC_TOL`).
    """
    terms = stated_terms(design, adaptation=adaptation)
    syms, names = terms.closed.symbols.inputs()
    stated = ca.vertcat(*terms.stated)
    solved = ca.vertcat(*terms.solved)
    f = ca.Function("stated_terms_numeric", syms,
                    [terms.residual / terms.scale, ca.norm_inf(stated),
                     ca.norm_inf(solved)])
    rng = np.random.default_rng(seed)
    worst, worst_at, active = 0.0, None, 0
    for _ in range(points):
        pt = sample_point(design, rng)
        res, s_norm, y_norm = (np.asarray(v, dtype=float).ravel() for v in f(*pt))
        value = float(np.max(np.abs(res))) if np.all(np.isfinite(res)) else math.inf
        active += bool(s_norm[0] > 1e-12 * (1 + y_norm[0]))
        if value > worst or worst_at is None:
            worst, worst_at = value, pt
    return {"max_residual": worst, "points": points, "active": active,
            "counterexample": ({n: np.asarray(v).ravel().tolist()
                                for n, v in zip(names, worst_at, strict=True)}
                               if worst > NUMERIC_TOL else None)}


__all__ = ["NUMERIC_POINTS", "NUMERIC_TOL", "StatedTerms", "numeric_evaluation",
           "sample_point", "settings_symbols", "stated_terms"]
