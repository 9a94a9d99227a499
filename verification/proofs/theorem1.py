"""Exact sympy proofs about V3_dot (item 3 of issue 3): what Theorem 1 really gives.

On the closed loop in sympy (:mod:`srwnn.verification.proofs.sympy_loop`), with every gain
symbolic, the proofs show exactly and for every value of the symbols:

1. every A_tilde term cancels (:mod:`srwnn.verification.proofs.cancellation`);
2. ``V3_dot = -K1 E1^2 - K2 E2^2 + E2 alpha - delta_u_hat E2^2/(|E2|+beta)
   + theta_u_tilde^T Lambda_u |E2|``;
3. ``V3_dot = bound + (E2 alpha - |E2| delta_u)`` with
   ``bound = -K1 E1^2 - K2 E2^2 + delta_u_hat beta |E2|/(|E2|+beta)``, and
   ``E2 alpha - |E2| delta_u <= 0`` whenever ``|alpha| <= delta_u`` (Assumption 4);
4. ``beta = 0`` (the ``sign(E2)`` controller): ``V3_dot <= -K1 E1^2 - K2 E2^2``, Theorem 1's
   claim, holds exactly;
5. ``beta > 0``: the bound is attained (alpha = delta_u sign(E2)) and exceeds
   ``-K1 E1^2 - K2 E2^2`` by ``delta_u_hat beta |E2|/(|E2|+beta) > 0``, so Theorem 1's
   inequality fails; what is proved instead is ``V3_dot <= -K1 E1^2 - K2 E2^2 +
   delta_u_hat beta``, which gives uniform ultimate boundedness of (E1, E2) only while
   delta_u_hat stays bounded (eq. 26 never lets it decrease; that is not proved here).

The closed forms in 2-5 are the claims being proved, never used to compute anything.
Absolute values and signs of E2 are handled by splitting E2 > 0, E2 < 0, E2 = 0. Theorem 1 is
a statement about the paper's laws (eqs. 25-26): for a design with a robust modification the
verdict says so instead of proving it (the modification's own result is its ultimate bound,
:mod:`srwnn.verification.proofs.ultimate_bound`).
"""

from __future__ import annotations

import casadi as ca
import sympy as sp

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.error_dynamics import AdaptationHook, vdot3_bound_function
from srwnn.symbolic.laws.structures import DEFAULT_LAW
from srwnn.verification.proofs.cancellation import (
    a_tilde_left,
    cancellation_check,
    proof_betas,
)
from srwnn.verification.proofs.designs import design_label, srwnn_variants
from srwnn.verification.proofs.sympy_bridge import function_to_sympy
from srwnn.verification.proofs.sympy_loop import SympyClosedLoop, sympy_closed_loop, vanishes
from srwnn.verification.result import CheckResult, source_of


def alpha_lemma() -> CheckResult:
    """Prove ``E2 alpha - |E2| delta_u <= 0`` for every ``|alpha| <= delta_u`` (Assumption 4).

    Every admissible alpha is ``s delta_u`` with ``s`` in [-1, 1]; write ``s = 1 - q`` or
    ``s = q - 1`` with ``q`` in [0, 2] and split the sign of E2. In each case sympy decides
    the sign of the product of nonnegative symbols.
    """
    du = sp.Symbol("delta_u", nonnegative=True)
    e = sp.Symbol("e", positive=True)
    q = sp.Symbol("q", nonnegative=True)
    s = sp.Symbol("s", real=True)
    # E2 > 0 needs only s <= 1 (s = 1 - q), E2 < 0 only s >= -1 (s = q - 1); E2 = 0 is 0.
    cases = [
        sp.factor(sp.expand((E2 * s * du - sp.Abs(E2) * du).subs(s, sval)))
        for E2, sval in ((e, 1 - q), (-e, q - 1), (sp.Integer(0), s))
    ]
    n_ok = sum(bool(c.is_nonpositive) for c in cases)
    return CheckResult(
        name="Assumption 4 lemma", passed=n_ok == len(cases), figure=n_ok,
        detail=f"{n_ok}/{len(cases)} cases <= 0: E2 alpha - |E2| delta_u <= 0 whenever "
        "|alpha| <= delta_u (sign of E2 split)", source=source_of(alpha_lemma))


def bound_sympy(s: SympyClosedLoop, beta: object, dhat: sp.Expr | None = None) -> sp.Expr:
    """Translate :func:`vdot3_bound_function` with symbolic K1, K2 (and beta) into sympy.

    ``dhat`` replaces delta_u_hat (the closed loop's ``theta_u_hat^T Lambda_u`` by default).
    """
    gains = {"k1": ca.SX.sym("k1"), "k2": ca.SX.sym("k2")}
    dhat = s.expr["delta_u_hat"] if dhat is None else dhat
    inputs = [[s.sym["E1"]], [s.sym["E2"]], [dhat], [s.sym["k1"]], [s.sym["k2"]]]
    if beta != 0:
        gains["beta"] = ca.SX.sym("beta")
        inputs.append([s.sym["beta"]])
    design = s.closed.design.replace(beta=0.0 if beta == 0 else 1.0)
    f = vdot3_bound_function(design, gains=gains)
    return function_to_sympy(f, inputs)[0][0, 0]


def bound_proofs(design: Design, *, adaptation: AdaptationHook | None = None
                 ) -> list[CheckResult]:
    """Prove the V3_dot bound, Theorem 1 for beta = 0, and what beta > 0 leaves (UUB).

    The identities are decided on the slice A* = A_hat, which is exact only because each
    proof first establishes that V3_dot does not depend on A* (no A_tilde term left).

    Parameters
    ----------
    design : Design
    adaptation : callable, optional
        Adaptation hook of :func:`srwnn.symbolic.laws.closed_loop.closed_loop`; a wrong law
        must make these proofs fail.

    Returns
    -------
    list of CheckResult
        ``V3_dot bound`` (beta symbolic), ``Theorem 1, beta = 0`` (sign controller),
        ``Theorem 1, beta > 0`` (bound attained and above Theorem 1's, UUB).
    """
    design = require_design(design)
    label, src = design_label(design), source_of(bound_proofs)
    lemma = alpha_lemma()
    # beta > 0, symbolic: V3_dot = bound + (E2 alpha - |E2| delta_u)
    s = sympy_closed_loop(design.replace(beta=proof_betas(design)[0]), adaptation=adaptation)
    free = not a_tilde_left(s)[0]
    y = s.sym
    E1, E2, beta = y["E1"], y["E2"], y["beta"]
    bound = bound_sympy(s, beta)
    slack = E2 * y["alpha"] - sp.Abs(E2) * s.expr["delta_u"]
    ident = free and vanishes(s.expr["vdot3"] - bound - slack, E2)
    out = [CheckResult(
        name=f"V3_dot bound ({label})", passed=ident and lemma.passed, figure=None,
        detail=("residual 0" if ident else (
            "residual nonzero" if free else "A_tilde terms left: no bound"))
        + ": V3_dot = -K1 E1^2 - K2 E2^2 + delta_u_hat beta |E2|/(|E2|+beta) "
        "+ (E2 alpha - |E2| delta_u), and the bracket is <= 0 under Assumption 4"
        + ("" if ident else ": the identity FAILED"), source=src,
        data={"A_tilde_free": free, "identity": ident})]
    # beta = 0: the sign controller, Theorem 1's inequality
    s0 = sympy_closed_loop(design.replace(beta=0.0),
                           symbolic=("k1", "k2", "lambda1", "lambda2"), adaptation=adaptation)
    free0 = not a_tilde_left(s0)[0]
    y0 = s0.sym
    theorem = -y0["k1"] * y0["E1"] ** 2 - y0["k2"] * y0["E2"] ** 2
    slack0 = y0["E2"] * y0["alpha"] - sp.Abs(y0["E2"]) * s0.expr["delta_u"]
    ok0 = free0 and vanishes(s0.expr["vdot3"] - theorem - slack0, y0["E2"]) and vanishes(
        bound_sympy(s0, 0) - theorem, y0["E2"])
    out.append(CheckResult(
        name=f"Theorem 1, beta = 0 ({label})", passed=ok0 and lemma.passed, figure=None,
        detail=("V3_dot <= -K1 E1^2 - K2 E2^2" if ok0 else "identity failed")
        + ": with the sign(E2) robust term, V3_dot = -K1 E1^2 - K2 E2^2 + (E2 alpha - "
        "|E2| delta_u) <= -K1 E1^2 - K2 E2^2 exactly", source=src,
        data={"A_tilde_free": free0, "identity": ok0}))
    # beta > 0: the extra term is attained, positive, and bounded by delta_u_hat beta
    tight = free and vanishes(
        (s.expr["vdot3"] - bound).subs(y["alpha"], sp.sign(E2) * s.expr["delta_u"]), E2)
    # the same bound with delta_u_hat as a plain symbol, to decide signs with assumptions
    pb, pe, pd = (sp.Symbol(n, positive=True) for n in ("b", "e", "d"))
    nd = sp.Symbol("d", nonnegative=True)
    theorem = -y["k1"] * E1**2 - y["k2"] * E2**2
    extra = (bound_sympy(s, beta, dhat=pd) - theorem).subs(beta, pb)
    positive = extra.has(pd) and all(
        sp.factor(extra.subs(E2, v)).is_positive for v in (pe, -pe)
    )
    uub_gap = (bound_sympy(s, beta, dhat=nd) - (theorem + nd * beta)).subs(beta, pb)
    uub = all(
        sp.factor(sp.together(uub_gap.subs(E2, v))).is_nonpositive
        for v in (pe, -pe, sp.Integer(0))
    )
    okp = bool(tight and positive and uub)
    out.append(CheckResult(
        name=f"Theorem 1, beta > 0 ({label})", passed=okp, figure=None,
        detail="bound attained, exceeds Theorem 1 by delta_u_hat beta |E2|/(|E2|+beta) > 0: "
        "for beta > 0 the worst admissible alpha = delta_u sign(E2) attains the bound, "
        "which exceeds -K1 E1^2 - K2 E2^2 whenever delta_u_hat > 0 and E2 != 0: Theorem 1's "
        "inequality fails; V3_dot <= -K1 E1^2 - K2 E2^2 + delta_u_hat beta, which gives "
        "uniform ultimate boundedness of (E1, E2) at most, while delta_u_hat stays bounded"
        + ("" if okp else f" (tight={tight}, positive={positive}, uub={uub})"), source=src,
        data={"tight": bool(tight), "positive": bool(positive), "uub": bool(uub)}))
    return out


def theorem1_proofs(design: Design, variants: list[Design] | None = None
                    ) -> list[CheckResult]:
    """Every exact proof: cancellation (beta symbolic and beta = 0) and the bounds.

    Each of ``variants`` (:func:`srwnn.verification.proofs.designs.srwnn_variants` of the
    design by default: N_w in {1, 2} x both gradient modes for the SRWNN, the design itself
    for another network) gets the cancellation proofs; the bound proofs run on ``design``.
    """
    design = require_design(design)
    variants = srwnn_variants(design) if variants is None else variants
    results = []
    for variant in variants:
        results += [cancellation_check(variant.replace(beta=b)) for b in proof_betas(design)]
    results.append(alpha_lemma())
    results.extend(bound_proofs(design))
    return results


THEOREM1_BOUND = (
    r"\dot V_3 \le -K_1 E_1^2 - K_2 E_2^2 + \hat\delta_u \frac{\beta |E_2|}{|E_2| + \beta}"
)

#: Verdicts per design content (:meth:`Design.key`); the design is kept beside its verdict so
#: that the ids in the key stay its own.
_VERDICTS: dict[tuple, tuple[tuple[bool, str], Design]] = {}


def _verdict(design: Design) -> tuple[bool, str]:
    key = design.key()
    if key not in _VERDICTS:
        failed = [r.name for r in theorem1_proofs(design, [design]) if not r.passed]
        if len(_VERDICTS) >= 8:
            _VERDICTS.pop(next(iter(_VERDICTS)))
        _VERDICTS[key] = ((not failed, "; ".join(failed)), design)
    return _VERDICTS[key][0]


BETA_ZERO = (
    "With beta = 0 (robust term delta_u_hat sign(E2)) and |alpha| <= delta_u, V3_dot <= "
    "-K1 E1^2 - K2 E2^2 holds exactly: Theorem 1's inequality (31) is proved.")
BETA_POSITIVE = (
    "With beta > 0 the worst admissible alpha gives V3_dot = -K1 E1^2 - K2 E2^2 + "
    "delta_u_hat beta |E2|/(|E2|+beta), which is > -K1 E1^2 - K2 E2^2 whenever delta_u_hat "
    "> 0 and E2 != 0, so inequality (31) and the asymptotic stability claim do not follow; "
    "V3_dot <= -K1 E1^2 - K2 E2^2 + delta_u_hat beta gives at most uniform ultimate "
    "boundedness of (E1, E2), to a set that grows with delta_u_hat beta, and only while "
    "delta_u_hat stays bounded, which eq. (26) does not ensure (it never decreases).")


def theorem1_verdict(design: Design) -> dict[str, object]:
    """What Theorem 1 gives, as proved by sympy for ``design``.

    Returns
    -------
    dict
        ``beta_zero``, ``beta_positive`` (plain-language statements), ``bound`` (LaTeX),
        ``proved`` (whether every proof behind the statements passed), ``applies`` (which
        case the design's beta falls in). For a design with a robust modification
        ``proved`` is false and ``applies`` says that Theorem 1 is not about its laws.
    """
    design = require_design(design)
    out = {"beta_zero": BETA_ZERO, "beta_positive": BETA_POSITIVE, "bound": THEOREM1_BOUND}
    if design.law.name != DEFAULT_LAW:
        return {**out, "proved": False,
                "applies": f"not to this design: Theorem 1 is about the paper's law, eq. (24), "
                f"and this design runs the {design.law.title} (its own proofs are in the "
                "checks)"}
    mod = design.modification
    if mod.name != "none":
        return {**out, "proved": False,
                "applies": f"not to this design: Theorem 1 is about the laws of eqs. (25)-(26)"
                f" without a modification, and this design adds the {mod.title} (its "
                "result is its ultimate bound, srwnn derive --modification)"}
    proved, failed = _verdict(design)
    beta = design.params.beta
    applies = (
        "beta = 0: Theorem 1's inequality holds" if beta == 0 else
        f"beta = {beta:g} > 0: at most uniform ultimate boundedness; V3_dot < 0 is "
        "certain only outside K1 E1^2 + K2 E2^2 <= delta_u_hat beta |E2|/(|E2|+beta)"
    )
    return {**out, "proved": proved,
            "applies": applies + ("" if proved else f" (FAILED: {failed})")}


# ---- the registry's checks ---------------------------------------------------------------

def bound_results(design: Design, quick: bool) -> list[CheckResult]:
    """The V3_dot bound, Theorem 1 for beta = 0, and what beta > 0 leaves."""
    return bound_proofs(design)


def verdict_results(design: Design, quick: bool) -> list[CheckResult]:
    """What Theorem 1 gives for this design (every proof behind it passed)."""
    v = theorem1_verdict(design)
    return [CheckResult(
        name="Theorem 1 verdict", passed=bool(v["proved"]), figure=None,
        detail=("beta = 0: holds; beta > 0: UUB only. " if v["proved"] else "NOT proved. ")
        + str(v["applies"]), source=source_of(theorem1_verdict))]


__all__ = ["BETA_POSITIVE", "BETA_ZERO", "THEOREM1_BOUND", "alpha_lemma", "bound_proofs",
           "bound_results", "bound_sympy", "theorem1_proofs", "theorem1_verdict",
           "verdict_results"]
