"""Proved ultimate bounds ``V3_dot <= -c V3 + b`` of the robust modifications (issue 9).

V3_dot of the modified loop is derived by AD as for the paper's design
(:func:`srwnn.symbolic.laws.error_dynamics.closed_loop` with the laws of
:func:`srwnn.symbolic.laws.adaptation.design_adaptation`, the modification included), every gain
symbolic, and translated into sympy (:func:`srwnn.verification.proofs.theorem1.sympy_closed_loop`).
Each step below is an identity sympy reduces to 0 or an inequality shown as a sum of squares
(or a product of nonnegative symbols); none is a comment.

Assumptions (Assumption 4 made explicit): ``|alpha| <= delta_u = theta_u*^T Lambda_u``;
``||A*|| <= M``; ``||theta_u*|| <= Theta``; ``|psi_d| <= P0``, ``|psi_d_dot| <= P1`` (the
paper's reference: P0 = 3, P1 = 1.3); the law (24) unsaturated, continuous time.

1. structure: ``V3_dot = V3_dot_paper + A_tilde^T c_A + theta_tilde^T c_th`` with
   ``c_A = -(A_hat_dot - lambda1 g E2) / lambda1``, ``c_th = (theta_hat_dot - lambda2 |E2|
   Lambda_u) / lambda2`` (the graph's own rates), and ``V3_dot_paper`` the closed form of
   :func:`srwnn.verification.proofs.theorem1.claimed_vdot3`;
2. the modification's term (sigma: ``c_A = sigma1 A_hat``, ``c_th = -sigma2 theta_hat``;
   e: the same times ``|E2|``);
3. ``sigma A_tilde^T A_hat = sigma/2 (||A*||^2 - ||A_tilde||^2 - ||A_hat||^2)`` and
   ``-sigma theta_tilde^T theta_hat = -sigma/2 (||theta_tilde||^2 + ||theta_hat||^2 -
   ||theta*||^2)``;
4. Assumption 4 lemma; ``|E2| delta_u - delta_hat E2^2/(|E2|+beta) + theta_tilde^T Lambda
   |E2| = delta_hat beta |E2| / (|E2|+beta) <= beta sum |theta_hat_i| Lambda_i``;
5. ``|x1| <= |E1| + P0``, ``|x2| <= |E2| + K1 |E1| + P1`` (triangle inequality, by squares);
6. Young's inequalities, as one sum-of-squares identity;
7. ``-c V3 + b - (the bound) = sum of nonnegative coefficients times squares``, the
   coefficients nonnegative exactly when ``c <= min(K1, K2, lambda1 sigma1, lambda2
   sigma2)`` and ``sigma2 >= 4 beta^2 max(1/K1, K1 + 1/(2 K2))`` (checked in exact
   rationals at the design's values).

Projection: 2-3 are replaced by the projection lemma ``(theta - theta*)^T (Proj(theta, y) -
y) <= 0`` for ``theta*`` in the inner set, and the invariance of the outer set, which bounds
``|theta_hat_i| <= theta_u_max`` and ``||A_tilde||``. No bound of this form holds for
``none``, ``e`` and ``deadzone`` (nor sigma with sigma1 = 0): there V3_dot does not depend on
A_tilde at ``E2 = 0`` while ``-c V3`` goes to minus infinity with it; the counterexample is
evaluated on the CasADi graph (:func:`counterexample`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass

import casadi as ca
import numpy as np
import sympy as sp

from srwnn.symbolic.design import paper_design
from srwnn.symbolic.laws.error_dynamics import closed_loop, symbolic_gains
from srwnn.symbolic.laws.modifications import PROJECTION_EPS, dilation_indices
from srwnn.symbolic.params import PROJECTION_D_MIN, ControllerParams
from srwnn.verification.proofs.bound_algebra import (  # noqa: F401  (steps 3-7, re-exported)
    _zero,
    final_identity,
    projection_lemma,
    robust_term_steps,
    sigma_identities,
    triangle_lemma,
    young_projection,
    young_sigma,
)
from srwnn.verification.proofs.theorem1 import (
    alpha_lemma,
    claimed_vdot3,
    sympy_closed_loop,
    vanishes,
)

#: Modifications for which a bound ``V3_dot <= -c V3 + b`` is proved.
BOUNDED = ("sigma", "projection")


@dataclass(frozen=True)
class BoundAssumptions:
    """The stated bounds the ultimate bound is evaluated at.

    Attributes
    ----------
    psi_d_max, psi_d_dot_max : float
        ``|psi_d| <= P0`` and ``|psi_d_dot| <= P1`` (the paper's reference: 3 and 1.3).
    A_star_max : float
        ``||A*|| <= M`` (ideal SRWNN weights).
    theta_star_max : float
        ``||theta_u*|| <= Theta`` (ideal error-bound weights of Assumption 4).
    """

    psi_d_max: float = 3.0
    psi_d_dot_max: float = 1.3
    A_star_max: float = 2.0
    theta_star_max: float = 1.0


def parse_bounds(text: str | None) -> BoundAssumptions:
    """``"M,THETA,P0,P1"`` (the ``--bounds`` option) as :class:`BoundAssumptions`.

    Raises
    ------
    ValueError
        Naming ``bounds``, unless four finite numbers >= 0.
    """
    if text is None:
        return BoundAssumptions()
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        vals = []
    if len(vals) != 4 or not all(math.isfinite(v) and v >= 0 for v in vals):
        raise ValueError(f"bounds must be four numbers >= 0 M,THETA,P0,P1, got {text!r}")
    M, Th, P0, P1 = vals
    return BoundAssumptions(psi_d_max=P0, psi_d_dot_max=P1, A_star_max=M, theta_star_max=Th)


@dataclass(frozen=True)
class BoundCheck:
    """One step of the ultimate-bound proof (CheckResult-like for ``srwnn verify``)."""

    name: str
    passed: bool
    figure: float | None
    detail: str
    source: str = "verification/proofs/ultimate_bound.py"

    def to_dict(self) -> dict[str, object]:
        """``{"name", "passed", "figure", "detail", "source"}``."""
        return asdict(self)


# ---- step 1-2: the AD derivative of the modified loop ---------------------------------------

def modified_sympy_loop(params: ControllerParams):
    """The modified closed loop in sympy, gains (and sigma1, sigma2) symbolic."""
    gains = symbolic_gains(("k1", "k2", "lambda1", "lambda2")
                           + (("beta",) if params.beta > 0 else ()))
    if params.modification in ("sigma", "e"):
        gains.update(sigma1=ca.SX.sym("sigma1"), sigma2=ca.SX.sym("sigma2"))
    cl = closed_loop(paper_design(params=params), gains=gains)
    return sympy_closed_loop(params, closed=cl)


def _opaque(expr: dict[str, object]) -> dict[str, object]:
    """Replace each distinct ``Max``/``Min`` (the projection, the dead zone) by one symbol.

    Sound for an identity: equal atoms get the same symbol, so a difference that reduces to 0
    with the atoms as free symbols is 0 for every value they take.
    """
    atoms: set[sp.Expr] = set()
    for v in expr.values():
        for item in (v if isinstance(v, list) else [v]):
            atoms |= sp.sympify(item).atoms(sp.Max, sp.Min)
    if not atoms:
        return expr
    subs = {a: sp.Symbol(f"opaque_{i}", real=True)
            for i, a in enumerate(sorted(atoms, key=sp.default_sort_key))}

    def rep(item):
        return sp.sympify(item).xreplace(subs)

    return {k: [rep(i) for i in v] if isinstance(v, list) else rep(v) for k, v in expr.items()}


def structure_check(params: ControllerParams) -> BoundCheck:
    """Steps 1-2: V3_dot (AD) = paper closed form + the modification's stated terms."""
    s = modified_sympy_loop(params)
    y, e = s.sym, _opaque(s.expr)
    E2 = y["E2"]
    l1, l2 = y["lambda1"], y["lambda2"]
    g, Ad, Td, lam = e["domega_dA"], e["A_hat_dot"], e["theta_u_hat_dot"], e["Lambda_u"]
    c_A = [-(a - l1 * gi * E2) / l1 for a, gi in zip(Ad, g, strict=True)]
    c_th = [(t - l2 * sp.Abs(E2) * li) / l2 for t, li in zip(Td, lam, strict=True)]
    a_star = set(y["A_star"])
    left = [i for i, (ca_, ci) in enumerate(zip(e["coef_A_tilde"], c_A, strict=True))
            if ca_.free_symbols & a_star or not vanishes(ca_ - ci, E2)]
    tilde = [a - b for a, b in zip(y["theta_u_hat"], y["theta_u_star"], strict=True)]
    extra = sum(t * c for t, c in zip(tilde, c_th, strict=True))
    slice_ok = vanishes(e["vdot3"] - claimed_vdot3(s) - extra, E2)
    mod = params.modification
    stated = True
    if mod in ("sigma", "e"):
        scale = sp.Integer(1) if mod == "sigma" else sp.Abs(E2)
        s1, s2 = y["sigma1"], y["sigma2"]
        stated = all(vanishes(c - s1 * scale * a, E2)
                     for c, a in zip(c_A, y["A_hat"], strict=True)) and all(
            vanishes(c + s2 * scale * t, E2) for c, t in zip(c_th, y["theta_u_hat"],
                                                              strict=True))
    ok = not left and slice_ok and stated
    what = {"sigma": "c_A = sigma1 A_hat, c_th = -sigma2 theta_hat",
            "e": "c_A = sigma1 |E2| A_hat, c_th = -sigma2 |E2| theta_hat"}.get(
        mod, "c_A, c_th the modification's own rate changes")
    return BoundCheck(
        name=f"ultimate bound: V3_dot structure ({mod}, N_w = {params.n_wavelets})",
        passed=ok, figure=float(len(left)),
        detail="V3_dot by AD = V3_dot_paper + A_tilde^T c_A + theta_tilde^T c_th, " + what
        + ("" if ok else f": FAILED ({len(left)} A_tilde coefficients off, slice "
           f"{'ok' if slice_ok else 'off'}, stated term {'ok' if stated else 'off'})"))


def _typed_projection(theta: np.ndarray, y: np.ndarray, center: float, h: float
                      ) -> np.ndarray:
    """Lavretsky & Gibson's operator typed with its two branches (the oracle)."""
    u = theta - center
    f = ((1 + PROJECTION_EPS) * u @ u - h**2) / (PROJECTION_EPS * h**2)
    grad = 2 * (1 + PROJECTION_EPS) * u / (PROJECTION_EPS * h**2)
    if f > 0 and y @ grad > 0:
        return y - grad * (grad @ y) * f / (grad @ grad)
    return y


def rate_operator_check(params: ControllerParams, n: int = 30, seed: int = 0) -> BoundCheck:
    """The graph's projection / dead-zone rates = the typed operator on the derived rates.

    At ``n`` random points (weights partly outside the inner sets) the modified rates of
    ``controller_rates_function`` are compared with the operator applied, in NumPy, to the
    unmodified design's rates: what the lemmas of the proof are about is what runs.
    """
    from srwnn.symbolic.controller import controller_rates_function

    mod = params.modification
    f_mod = controller_rates_function(paper_design(params=params))
    f_none = controller_rates_function(paper_design(params=params.replace(modification="none")))
    n_A = f_mod.numel_in(2)
    d_idx = dilation_indices(params, n_A, True)
    rest = [i for i in range(n_A) if i not in d_idx]
    rng = np.random.default_rng(seed)
    worst, active = 0.0, 0
    for _ in range(n):
        x, ref = rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 3)
        # weights in the boundary layers, where the projection acts
        A = rng.normal(size=n_A)
        A *= rng.uniform(0.9, 1.0) * params.weight_bound / np.linalg.norm(A[rest])
        A[d_idx] = rng.choice([PROJECTION_D_MIN * 1.01, params.weight_bound * 0.99,
                               rng.uniform(PROJECTION_D_MIN, params.weight_bound)],
                              len(d_idx))
        th = rng.choice([-1, 1], 3) * rng.uniform(0.9, 1.0, 3) * params.theta_u_max
        mem = rng.uniform(-0.5, 0.5, f_mod.numel_in(3))
        if mod == "deadzone" and rng.random() < 0.7:  # E2 inside / across the dead zone
            x[1] = -params.k1 * (x[0] - ref[0]) + ref[1] + rng.uniform(-2.5, 2.5) * params.deadzone
        got = [np.asarray(v).ravel() for v in f_mod(x, ref, A, mem, th)[1:3]]
        yA, yt = (np.asarray(v).ravel() for v in f_none(x, ref, A, mem, th)[1:3])
        if mod == "projection":
            wA = yA.copy()
            wA[rest] = _typed_projection(A[rest], yA[rest], 0.0, params.weight_bound)
            lo, hi = PROJECTION_D_MIN, params.weight_bound
            for i in d_idx:
                wA[i] = _typed_projection(A[i:i + 1], yA[i:i + 1], (lo + hi) / 2,
                                          (hi - lo) / 2)[0]
            wt = np.array([_typed_projection(th[i:i + 1], yt[i:i + 1], 0.0,
                                             params.theta_u_max)[0] for i in range(3)])
        else:
            E2 = x[1] - (-params.k1 * (x[0] - ref[0]) + ref[1])
            kappa = min(max(abs(E2) / params.deadzone - 1, 0), 1)
            wA, wt = kappa * yA, kappa * yt
        active += not np.allclose(np.concatenate([wA, wt]), np.concatenate([yA, yt]))
        scale = 1 + np.abs(np.concatenate([wA, wt])).max()
        worst = max(worst, float(np.abs(np.concatenate([got[0] - wA, got[1] - wt])).max())
                    / scale)
    ok = worst < 1e-9 and active > 0
    return BoundCheck(
        name=f"ultimate bound: {mod} rates = the typed operator", passed=bool(ok),
        figure=float(worst),
        detail=f"{n} random points ({active} where the {mod} acts), largest relative "
        f"difference {worst:.2g}"
        + ("" if ok else ": the graph does not run the operator the proof is about"))


# ---- the closed forms at the design ---------------------------------------------------------

def _n_dilations(params: ControllerParams) -> int:
    n_A = paper_design(params=params).network.n_A
    return len(dilation_indices(params, n_A, True))


def closed_forms(params: ControllerParams, bounds: BoundAssumptions) -> dict[str, object]:
    """c, b, the conditions and the text/LaTeX of the bound for ``params.modification``."""
    k1, k2, l1, l2, beta = params.k1, params.k2, params.lambda1, params.lambda2, params.beta
    P0, P1, M, Th = (bounds.psi_d_max, bounds.psi_d_dot_max, bounds.A_star_max,
                     bounds.theta_star_max)
    mod = params.modification
    if mod == "sigma":
        s1, s2 = params.sigma1, params.sigma2
        c = min(k1, k2, l1 * s1, l2 * s2)
        q = max(1 / k1, k1 + 1 / (2 * k2))
        b = (s1 * M**2 / 2 + s2 * Th**2 / 2 + beta**2 * (1 + P0**2 + P1**2) / s2
             if s2 > 0 else math.inf)
        conds = {"c > 0 (sigma1, sigma2, lambda1, lambda2 > 0)": c > 0,
                 f"sigma2 >= 4 beta^2 max(1/K1, K1 + 1/(2 K2)) = {4 * beta**2 * q:.4g}":
                 s2 >= 4 * beta**2 * q}
        text = ("c = min(K1, K2, lambda1 sigma1, lambda2 sigma2), b = sigma1 M^2/2 + "
                "sigma2 Theta^2/2 + beta^2 (1 + P0^2 + P1^2)/sigma2")
        latex = (r"c = \min(K_1, K_2, \lambda_1\sigma_1, \lambda_2\sigma_2),\quad "
                 r"b = \frac{\sigma_1 M^2}{2} + \frac{\sigma_2\Theta^2}{2} + "
                 r"\frac{\beta^2(1 + P_0^2 + P_1^2)}{\sigma_2}")
    else:
        tm, MA, nd = params.theta_u_max, params.weight_bound, _n_dilations(params)
        c = min(k1, k2)
        b0 = (beta * tm * (1 + P0 + P1) + beta**2 * tm**2 * (1 + k1)**2 / (2 * k1)
              + beta**2 * tm**2 / (2 * k2))
        WA = M + math.sqrt(1 + nd) * MA
        WT = Th + math.sqrt(3) * tm
        b = b0 + c * WA**2 / (2 * l1) + c * WT**2 / (2 * l2)
        inner = 1 / math.sqrt(1 + PROJECTION_EPS)
        conds = {"lambda1, lambda2 > 0": l1 > 0 and l2 > 0,
                 f"||A*|| <= M_A / sqrt(1 + eps) = {MA * inner:.4g}": M <= MA * inner,
                 f"|theta*_i| <= theta_u_max / sqrt(1 + eps) = {tm * inner:.4g}":
                 Th <= tm * inner,
                 f"d*_jk in the inner interval of [{PROJECTION_D_MIN}, M_A] (assumed)": True,
                 "A_hat(0), theta_hat(0) in the projection sets (assumed)": True}
        text = ("c = min(K1, K2), b = b0 + c W_A^2/(2 lambda1) + c W_th^2/(2 lambda2), b0 = "
                "beta th_max (1 + P0 + P1) + beta^2 th_max^2 ((1+K1)^2/(2 K1) + 1/(2 K2)), "
                "W_A = M + sqrt(1 + n_d) M_A, W_th = Theta + sqrt(3) th_max")
        latex = (r"c = \min(K_1, K_2),\quad b = b_0 + \frac{c W_A^2}{2\lambda_1} + "
                 r"\frac{c W_\theta^2}{2\lambda_2},\quad b_0 = \beta\bar\theta(1 + P_0 + P_1)"
                 r" + \beta^2\bar\theta^2\Big(\frac{(1+K_1)^2}{2K_1} + \frac{1}{2K_2}\Big)")
    return {"c": c, "b": b, "conditions": conds, "text": text, "latex": latex,
            "b0": b0 if mod != "sigma" else None}


# ---- the counterexample where no bound holds ------------------------------------------------

def counterexample(params: ControllerParams, c: float | None = None, b: float = 1e6
                   ) -> dict[str, float]:
    """A point where ``V3_dot > -c V3 + b`` for the modified loop (CasADi graph).

    At ``E2 = 0`` (exactly: psi_d = 0.5, E1 = 0.25, r = -K1 E1 + psi_d_dot) V3_dot does not
    depend on A_tilde for ``none``, ``e``, ``deadzone`` and sigma with sigma1 = 0, while V3
    grows as ``||A_tilde||^2 / (2 lambda1)``; ``A* = A_hat + R e_1`` with R large breaks any
    ``c > 0`` (``c = min(K1, K2)`` by default) and any ``b``.
    """
    c = min(params.k1, params.k2) if c is None else c
    design = paper_design(params=params)
    f = closed_loop(design).function(("v3", "vdot3"))
    n_A = design.network.n_A
    psi_d, E1, dpsi = 0.5, 0.25, 0.25
    x = [psi_d + E1, -params.k1 * E1 + dpsi]
    ref = [psi_d, dpsi, 0.1]
    A = np.full(n_A, 0.3)
    th = np.array([0.2, 0.1, 0.1])
    mem = np.zeros(design.network.n_mem)

    def at(R: float) -> tuple[float, float]:
        A_star = A.copy()
        A_star[0] += R
        v, vd = f(x, ref, A, mem, th, A_star, th, 0.0)
        return float(v), float(vd)

    v0, vd0 = at(0.0)
    R = math.sqrt(2 * params.lambda1 * (b + abs(vd0) + 1) / c) if params.lambda1 > 0 else 1.0
    v, vd = at(R)
    return {"R": R, "V3": v, "V3_dot": vd, "V3_dot_at_R0": vd0, "c": c, "b": b,
            "violation": vd - (-c * v + b)}


# ---- putting it together --------------------------------------------------------------------

@functools.lru_cache(maxsize=16)
def _steps(params: ControllerParams, wavelets: tuple[int, ...]) -> tuple[BoundCheck, ...]:
    mod = params.modification
    out = [structure_check(params.replace(n_wavelets=nw)) for nw in wavelets]
    if mod in ("projection", "deadzone"):
        out.append(rate_operator_check(params))
    n_A = paper_design(params=params).network.n_A
    lemma = alpha_lemma()
    algebra: list[tuple[str, bool]] = [("Assumption 4 lemma", lemma.passed),
                                       ("robust-term identity and bound", robust_term_steps()),
                                       ("triangle inequality |x| <= |E| + P", triangle_lemma())]
    if mod == "sigma":
        algebra += [("sigma completing-the-square identities", sigma_identities(n_A)),
                    ("Young inequalities (sum of squares)", young_sigma()[0])]
    elif mod == "projection":
        algebra += [("projection lemma and invariance", projection_lemma()),
                    ("Young inequalities (sum of squares)", young_projection())]
    if mod in BOUNDED:
        algebra.append(("-c V3 + b - bound = nonnegative combination", final_identity(mod)))
    for name, ok in algebra:
        out.append(BoundCheck(name=f"ultimate bound: {name} ({mod})", passed=bool(ok),
                              figure=None, detail=name + (" holds" if ok else " FAILED")))
    return tuple(out)


def ultimate_bound(params: ControllerParams | None = None,
                   bounds: BoundAssumptions | None = None, *,
                   wavelets: tuple[int, ...] = (1,)) -> dict[str, object]:
    """The proved ultimate bound of ``params.modification`` at the stated ``bounds``.

    Returns
    -------
    dict
        ``modification``, ``c``, ``b``, ``E1_max``, ``E2_max`` (``sqrt(2 b / c)``),
        ``weight_error_max`` (``||A_tilde|| <= sqrt(2 lambda1 b / c)``, ``||theta_tilde||
        <= sqrt(2 lambda2 b / c)``), ``proved``, ``conditions``, ``assumptions``, ``text``,
        ``latex``, ``steps`` and, where no bound holds, ``counterexample``. Numbers are None
        where there is no bound (strict JSON).
    """
    params = ControllerParams() if params is None else params
    bounds = BoundAssumptions() if bounds is None else bounds
    mod = params.modification
    out: dict[str, object] = {"modification": mod, "assumptions": asdict(bounds)}
    steps = _steps(params, tuple(wavelets))
    out["steps"] = [s.to_dict() for s in steps]
    if mod in BOUNDED:
        cf = closed_forms(params, bounds)
        conds_ok = all(cf["conditions"].values())
        proved = conds_ok and all(s.passed for s in steps)
        c, b = cf["c"], cf["b"]
        finite = proved and c > 0 and math.isfinite(b)
        out.update(
            c=c if c > 0 else None, b=b if math.isfinite(b) else None, proved=proved,
            conditions={k: bool(v) for k, v in cf["conditions"].items()},
            text=cf["text"], latex=r"\dot V_3 \le -c V_3 + b,\quad " + cf["latex"],
            E1_max=math.sqrt(2 * b / c) if finite else None,
            E2_max=math.sqrt(2 * b / c) if finite else None,
            weight_error_max={
                "A_tilde": math.sqrt(2 * params.lambda1 * b / c) if finite else None,
                "theta_u_tilde": math.sqrt(2 * params.lambda2 * b / c) if finite else None},
            counterexample=None if c > 0 else counterexample(params.replace(sigma1=0.0)),
        )
        return out
    ce = counterexample(params)
    out.update(c=None, b=None, E1_max=None, E2_max=None,
               weight_error_max={"A_tilde": None, "theta_u_tilde": None}, proved=False,
               conditions={}, text="no bound V3_dot <= -c V3 + b: at E2 = 0 V3_dot does not "
               "depend on A_tilde (" + {"none": "eqs. (25)-(26) have no leakage",
                                        "e": "the e-modification's leakage vanishes with E2",
                                        "deadzone": "the dead zone stops adaptation"}[mod]
               + "), so -c V3 + b falls below it as ||A_tilde|| grows",
               latex="", counterexample=ce)
    return out


def ultimate_bound_checks(design: object = None, quick: bool = False) -> list[BoundCheck]:
    """The ultimate-bound checks of a design, for ``srwnn verify`` (the checks registry).

    For ``sigma`` and ``projection``: every proof step (N_w = 1 and 2 unless ``quick``) and
    the conditions at the design's gains; the check passes only if the bound is proved. For
    ``none``, ``e`` and ``deadzone`` the claim checked is that no such bound holds: it passes
    when the counterexample violates ``V3_dot <= -c V3 + b``.
    """
    from srwnn.symbolic.design import as_design

    params = as_design(design).params
    wavelets = (params.n_wavelets,) if quick else (1, 2)
    res = ultimate_bound(params, wavelets=wavelets)
    checks = [BoundCheck(**s) for s in res["steps"]]
    mod = params.modification
    if mod in BOUNDED:
        bad = [k for k, v in res["conditions"].items() if not v]
        checks.append(BoundCheck(
            name=f"ultimate bound proved ({mod})", passed=bool(res["proved"]),
            figure=res["c"],
            detail=(f"V3_dot <= -c V3 + b with c = {res['c']:.4g}, b = {res['b']:.4g}, "
                    f"E1_max = {res['E1_max']:.4g}" if res["proved"] else
                    "NOT proved" + (f": conditions fail: {'; '.join(bad)}" if bad else ""))))
    else:
        ce = res["counterexample"]
        checks.append(BoundCheck(
            name=f"no ultimate bound of this form ({mod})", passed=ce["violation"] > 0
            and abs(ce["V3_dot"] - ce["V3_dot_at_R0"]) < 1e-9 * (1 + abs(ce["V3_dot"])),
            figure=ce["violation"],
            detail=f"counterexample: E2 = 0, ||A_tilde|| = {ce['R']:.3g}: V3_dot = "
            f"{ce['V3_dot']:.3g} (unchanged from A_tilde = 0) > -c V3 + b = "
            f"{-ce['c'] * ce['V3'] + ce['b']:.3g} for c = {ce['c']:.3g}, b = {ce['b']:.3g}"))
    # the interval certificate of V3_dot < 0 outside the set (bound_certificate.py)
    from srwnn.verification.certificates.bound import certificate_checks

    if res["proved"]:
        checks += certificate_checks(params, quick=quick)
    return checks


def _fmt(v: object) -> str:
    return "none" if v is None else f"{v:.4g}"


def ultimate_bound_text(res: dict[str, object]) -> str:
    """Plain-text lines of :func:`ultimate_bound` for ``srwnn derive``."""
    a = res["assumptions"]
    lines = [
        f"ultimate bound ({res['modification']}): "
        + ("PROVED" if res["proved"] else "no bound V3_dot <= -c V3 + b"),
        f"  assumptions: |alpha| <= theta*^T Lambda_u, ||A*|| <= M = {a['A_star_max']:g}, "
        f"||theta*|| <= Theta = {a['theta_star_max']:g}, |psi_d| <= P0 = {a['psi_d_max']:g}, "
        f"|psi_d_dot| <= P1 = {a['psi_d_dot_max']:g}",
        f"  {res['text']}",
    ]
    if res["c"] is not None:
        w = res["weight_error_max"]
        lines.append(f"  c = {_fmt(res['c'])}, b = {_fmt(res['b'])}, E1_max = E2_max = "
                     f"{_fmt(res['E1_max'])}, ||A_tilde|| <= {_fmt(w['A_tilde'])}, "
                     f"||theta_tilde|| <= {_fmt(w['theta_u_tilde'])}")
    for name, ok in res["conditions"].items():
        lines.append(f"  condition {name}: {'holds' if ok else 'FAILS'}")
    ce = res.get("counterexample")
    if ce:
        lines.append(f"  counterexample: E2 = 0, ||A_tilde|| = {ce['R']:.3g}: V3_dot = "
                     f"{ce['V3_dot']:.3g} > -c V3 + b = {-ce['c'] * ce['V3'] + ce['b']:.3g} "
                     f"(c = {ce['c']:.3g}, b = {ce['b']:.3g}); any c > 0, b fail likewise")
    return "\n".join(lines) + "\n"


def ultimate_bound_markdown(res: dict[str, object]) -> str:
    """A Markdown/LaTeX section of :func:`ultimate_bound` for ``srwnn derive --latex``."""
    out = [f"\n## Ultimate bound ({res['modification']})\n"]
    if res["latex"]:
        out.append(f"$$ {res['latex']} $$\n")
    out.append("```\n" + ultimate_bound_text(res) + "```\n")
    return "\n".join(out)


def ultimate_bound_json(res: dict[str, object]) -> dict[str, object]:
    """Strict-JSON form of :func:`ultimate_bound` (the ``ultimate_bound`` key of derive)."""
    keep = ("modification", "c", "b", "E1_max", "E2_max", "weight_error_max", "proved",
            "conditions", "assumptions", "text", "latex", "counterexample")
    return {k: res[k] for k in keep}
