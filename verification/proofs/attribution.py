"""Which terms can make V3_dot positive in a real run (issue 3, item 7).

The proof of :mod:`srwnn.verification.proofs.theorem1` covers the continuous, unsaturated closed
loop under Assumption 4. A real run leaves that setting in five ways; for each, this module derives
how the term enters V3_dot (by CasADi differentiation of the closed loop, never by hand) and
exhibits a concrete state where it makes V3_dot exceed the proved bound or be positive:

1. the boundary layer (beta > 0): ``+ delta_u_hat beta |E2|/(|E2|+beta)`` in the bound;
2. alpha exceeding delta_u: V3_dot has ``+ E2 alpha`` (coefficient dV3_dot/dalpha = E2), and
   the bound used ``E2 alpha <= |E2| delta_u``;
3. rudder saturation: V3_dot is affine in the applied command u with slope
   ``dV3_dot/du = E2 B_bar``, so clipping adds ``E2 B_bar (sat(delta) - delta)``;
4. sampling (T > 0): the command is held, adding ``E2 B_bar (delta(t_n) - delta(t))``, and the
   weights are held between samples, so the A_tilde terms no longer cancel;
5. the monotone growth of delta_u_hat: every component of theta_u_hat_dot is >= 0, so under
   persistent error delta_u_hat, and with it the boundary-layer term, grows without bound.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import casadi as ca
import numpy as np
import sympy as sp

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.closed_loop import closed_loop
from srwnn.symbolic.laws.error_dynamics import AdaptationHook, vdot3_bound_function
from srwnn.verification.proofs.cancellation import cancellation_check
from srwnn.verification.proofs.sympy_bridge import function_to_sympy
from srwnn.verification.proofs.sympy_loop import proof_chart, sympy_closed_loop, vanishes
from srwnn.verification.result import CheckResult, source_of


@dataclass(frozen=True)
class AttributionTerm:
    """One way a real run can make V3_dot positive.

    Attributes
    ----------
    name : str
    active : bool
        Whether the design has this effect at all.
    enters_as : str
        How it enters V3_dot (derived).
    evidence : str
        The concrete state or proof that shows it.
    established : bool
        Whether the derivation and the evidence came out as stated.
    figure : str
        The headline number.
    """

    name: str
    active: bool
    enters_as: str
    evidence: str
    established: bool
    figure: str

    def to_dict(self) -> dict[str, object]:
        """JSON-friendly dict."""
        return asdict(self)


def _state(cl, seed: int, E2_target: float, x2: float = 0.4) -> list[np.ndarray]:
    """A closed-loop state with a chosen E2 (and random weights, memory, reference)."""
    rng = np.random.default_rng(seed)
    syms, _ = cl.symbols.inputs()
    vals = [rng.uniform(-0.5, 0.5, s.shape) for s in syms]
    names = cl.symbols.inputs()[1]
    ref = vals[names.index("ref")]
    x = vals[names.index("x")]
    x[1] = x2
    k1 = float(cl.gains["k1"])
    # E2 = x2 + K1 (x1 - psi_d) - psi_d_dot: choose x1 to hit E2_target
    x[0] = ref[0] + (E2_target - x2 + ref[1]) / k1
    vals[names.index("theta_u_hat")] = np.abs(vals[names.index("theta_u_hat")])
    vals[names.index("theta_u_star")] = np.abs(vals[names.index("theta_u_star")])
    return vals


def _boundary_layer(design: Design) -> AttributionTerm:
    params = design.params
    E1, E2, dh = (sp.Symbol(n, real=True) for n in ("E1", "E2", "delta_u_hat"))
    [b] = function_to_sympy(vdot3_bound_function(design), [[E1], [E2], [dh]])
    extra = sp.simplify(b[0, 0] + sp.Rational(params.k1) * E1**2
                        + sp.Rational(params.k2) * E2**2)
    active = params.beta > 0
    if active:  # the same term with K1, K2, beta as symbols, for the text
        k1, k2, beta = (sp.Symbol(n, positive=True) for n in ("K1", "K2", "beta"))
        gains = {n: ca.SX.sym(n) for n in ("k1", "k2", "beta")}
        [bs] = function_to_sympy(vdot3_bound_function(design, gains=gains),
                                 [[E1], [E2], [dh], [k1], [k2], [beta]])
        text = sp.sstr(sp.simplify(bs[0, 0] + k1 * E1**2 + k2 * E2**2))
    if not active:
        return AttributionTerm(
            "boundary layer (beta > 0)", False, "0 (beta = 0: sign(E2) robust term)",
            "the bound equals Theorem 1's -K1 E1^2 - K2 E2^2 exactly", extra == 0, "0")
    # a concrete state: E1 = 0, delta_u_hat = 1 and E2 = beta/4, or smaller (beta/4^k) until
    # the term outweighs -K2 E2^2 (it does for E2 small enough: it is ~|E2| there); exact
    # rationals
    for k in range(1, 12):
        pt = {E1: 0, E2: sp.Rational(params.beta) / 4**k, dh: 1}
        val = b[0, 0].subs(pt)
        if val > 0:
            break
    ok = bool(val > 0) and bool(extra.subs(pt) > 0)
    return AttributionTerm(
        "boundary layer (beta > 0)", True, f"+ {text} in the V3_dot bound",
        f"at E1 = 0, E2 = beta/{4**k}, delta_u_hat = 1 the bound is {float(val):.4g} > 0",
        ok, f"bound = {float(val):.4g}")


def _alpha_excess(design: Design) -> AttributionTerm:
    cl = closed_loop(design)
    s = cl.symbols
    syms, _ = s.inputs()
    slope = ca.jacobian(cl.vdot3, s.alpha)
    f = ca.Function("a", syms, [cl.vdot3, slope, cl.E1, cl.E2, cl.law.delta_u_hat, cl.delta_u])
    vals = _state(cl, 11, E2_target=0.3)
    names = s.inputs()[1]
    vals[names.index("A_star")] = vals[names.index("A_hat")]  # A_tilde = 0
    th = vals[names.index("theta_u_hat")]
    vals[names.index("theta_u_star")] = th  # theta_tilde = 0
    _, _, E1, E2, dh, du = (float(v) for v in f(*vals))
    vals[names.index("alpha")] = np.array([[2.0 * du * np.sign(E2)]])  # |alpha| = 2 delta_u
    vdot, slope_v, *_ = (float(v) for v in f(*vals))
    bound = float(vdot3_bound_function(design)(E1, E2, dh))
    ok = abs(slope_v - E2) < 1e-12 and vdot > bound
    return AttributionTerm(
        "alpha exceeding delta_u (Assumption 4 violated)", True,
        "+ E2 alpha (dV3_dot/dalpha = E2, derived); the bound used E2 alpha <= |E2| delta_u",
        f"with |alpha| = 2 delta_u, sign(alpha) = sign(E2), E2 = {E2:.3g}: V3_dot = "
        f"{vdot:.4g} exceeds the bound {bound:.4g} by |E2| delta_u = {abs(E2) * du:.4g}",
        ok, f"excess {vdot - bound:.4g}")


def _saturation(design: Design) -> AttributionTerm:
    u = ca.SX.sym("u")
    held = closed_loop(design, held_delta=u)
    s = held.symbols
    syms, names = s.inputs()
    slope = ca.jacobian(held.vdot3, u)
    sat_cl = closed_loop(design, saturated=True)
    unsat_cl = closed_loop(design)
    f_sat = sat_cl.function(("vdot3", "E2", "delta"))
    f_uns = unsat_cl.function(("vdot3", "E2", "delta"))
    f_slope = ca.Function("s", [*syms, u], [slope, held.E2, held.B_bar])
    # an exhibit: the first of a few states (E2 = -3 or 3, yaw rates 0.4, -0.4, 0) where the
    # limit raises V3_dot; which sign of E2 does so depends on the gains (with a large K1 the
    # -K1 E1_dot term of eq. (24) outweighs -K2 E2)
    for E2_target, x2 in ((-3.0, 0.4), (3.0, -0.4), (3.0, 0.4), (-3.0, -0.4), (-3.0, 0.0),
                          (3.0, 0.0)):
        vals = _state(unsat_cl, 13, E2_target=E2_target, x2=x2)
        sl, E2v, nominal_b = (float(v) for v in f_slope(*vals, 0.0))
        vs, _, d_sat = (float(v) for v in f_sat(*vals))
        vu, _, d_uns = (float(v) for v in f_uns(*vals))
        if vs > vu:
            break
    active = design.params.saturated
    ok = abs(sl - E2v * nominal_b) < 1e-9 and (not active or vs > vu)
    return AttributionTerm(
        "rudder saturation", active,
        f"+ E2 B_bar (sat(delta) - delta), B_bar = {nominal_b:.4g} (dV3_dot/du = E2 B_bar, "
        "derived)",
        (f"at E2 = {E2v:.3g} the law asks delta = {d_uns:.3g} rad, the rudder gives "
         f"{d_sat:.3g}: V3_dot rises from {vu:.4g} to {vs:.4g}") if active
        else "delta_max = inf: no saturation in this design",
        ok, f"+{vs - vu:.4g}" if active else "0")


def _sampling(design: Design) -> AttributionTerm:
    def held_weights(grad, E2, lam, *, lambda1, lambda2):
        return 0 * grad, 0 * lam  # between samples the weights do not move

    between = cancellation_check(design, adaptation=held_weights)
    left = f"{between.data['terms_left']}/{between.data['terms']} A_tilde terms left"
    ok = not between.passed and between.data["terms_left"] > 0
    return AttributionTerm(
        "sampling (T > 0)", True,
        "+ E2 B_bar (delta(t_n) - delta(t)) from the held command; between samples "
        "A_hat_dot = 0, so E2 A_tilde^T dOmega_hat/dA_hat is left uncancelled",
        f"T = {design.params.T:g} s; with held weights {left} (derived): the "
        "cancellation of Theorem 1 only holds for the continuous law",
        ok, left)


def _monotone_growth(design: Design, adaptation: AdaptationHook | None = None
                     ) -> AttributionTerm:
    s = sympy_closed_loop(design, symbolic=("k1", "k2", "lambda1", "lambda2", "beta")
                          if design.params.beta > 0 else ("k1", "k2", "lambda1", "lambda2"),
                          adaptation=adaptation)
    lam2 = s.sym["lambda2"]
    pos = sp.Symbol("lambda2_pos", positive=True)
    comps = [c.subs(lam2, pos) for c in s.expr["theta_u_hat_dot"]]
    nonneg = [bool(c.is_nonnegative) for c in comps]
    first = vanishes(comps[0] - pos * sp.Abs(s.sym["E2"]), s.sym["E2"])
    ok = all(nonneg) and first
    return AttributionTerm(
        "monotone growth of delta_u_hat", True,
        "theta_u_hat_dot >= 0 componentwise (proved by sympy on the law in use, eq. 26), so "
        "delta_u_hat = theta_u_hat^T Lambda_u never decreases and the boundary-layer term "
        "delta_u_hat beta |E2|/(|E2|+beta) grows with it",
        f"{sum(nonneg)}/{len(comps)} components proved >= 0; the first is lambda2 |E2|, so "
        "|E2| >= eps > 0 makes theta_u_hat_1 grow at least like lambda2 eps t (drift)",
        ok, f"{sum(nonneg)}/{len(comps)} >= 0")


def attribution(design: Design, *, adaptation: AdaptationHook | None = None
                ) -> list[AttributionTerm]:
    """Name every term that can make V3_dot positive in a real run, with evidence.

    Parameters
    ----------
    design : Design
    adaptation : callable, optional
        Adaptation hook (see :func:`srwnn.symbolic.laws.closed_loop.closed_loop`) whose
        theta_u_hat law the monotone-growth proof examines; eq. (26) by default.

    Returns
    -------
    list of AttributionTerm
        Boundary layer, alpha exceeding delta_u, rudder saturation, sampling, and the
        monotone growth of delta_u_hat, in that order.
    """
    # the terms are of the error dynamics near the reference: a wrapped heading error is
    # read on its chart |E1| < pi, where it is E1 (the states below reach |E1| ~ 7 rad)
    design = proof_chart(require_design(design))
    return [
        _boundary_layer(design), _alpha_excess(design), _saturation(design),
        _sampling(design), _monotone_growth(design, adaptation),
    ]


def attribution_results(design: Design, quick: bool) -> list[CheckResult]:
    """Every way a real run makes V3_dot positive, with its derived evidence (the registry's
    check)."""
    terms = attribution(design)
    n_active = sum(t.active for t in terms)
    return [CheckResult(
        name="attribution of positive V3_dot terms",
        passed=all(t.established for t in terms), figure=n_active,
        detail=f"{n_active}/{len(terms)} active: " + "; ".join(
            f"{t.name}: {'active' if t.active else 'inactive'}, {t.figure}" for t in terms),
        source=source_of(attribution),
        data={t.name: {"active": t.active, "established": t.established} for t in terms})]
