"""The paper's A_tilde cancellation (item 1 of the proof of Theorem 1), proved exactly.

With the laws of eqs. (25)-(26), every A_tilde term of V3_dot cancels (the coefficient of each
A_tilde entry is identically 0, for every value of the symbolic gains), and V3_dot equals the
closed form :func:`claimed_vdot3` exactly. This holds for the laws without a robust
modification; a modification adds its stated term by design (its generalisation, "the
A_tilde and theta_tilde terms of V3_dot are exactly the modification's stated terms", is
issue 15 item 3). The registry (:mod:`srwnn.verification.checks`) declares that scope.

A deliberately wrong law (:func:`adaptation_hooks`) must make the proof fail, and does.
"""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca
import sympy as sp

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.error_dynamics import AdaptationHook
from srwnn.verification.proofs.designs import design_label, weight_names
from srwnn.verification.proofs.sympy_loop import SympyClosedLoop, sympy_closed_loop, vanishes
from srwnn.verification.result import CheckResult, source_of


def claimed_vdot3(s: SympyClosedLoop) -> sp.Expr:
    """The claimed closed form of V3_dot (issue 3, item 3), in the symbols of ``s``.

    ``-K1 E1^2 - K2 E2^2 + E2 alpha - delta_u_hat E2 r(E2) + theta_u_tilde^T Lambda_u |E2|``
    where ``r(E2) = E2/(|E2|+beta)``, or ``sign(E2)`` for the number ``beta = 0``. This is
    the statement under proof, written from the issue, not from the derivation.
    """
    y = s.sym
    E1, E2, beta = y["E1"], y["E2"], y["beta"]
    x1 = E1 + y["psi_d"]
    x2 = E2 - y["k1"] * E1 + y["psi_d_dot"]
    lam = [sp.Integer(1), sp.Abs(x1), sp.Abs(x2)]
    th_hat, th_star = y["theta_u_hat"], y["theta_u_star"]
    dhat = sum(t * lk for t, lk in zip(th_hat, lam, strict=True))
    tilde = sum((a - b) * lk for a, b, lk in zip(th_hat, th_star, lam, strict=True))
    robust = sp.sign(E2) if beta == 0 else E2 / (sp.Abs(E2) + beta)
    return (
        -y["k1"] * E1**2 - y["k2"] * E2**2 + E2 * y["alpha"] - dhat * E2 * robust
        + tilde * sp.Abs(E2)
    )


def a_tilde_left(s: SympyClosedLoop) -> tuple[list[int], list[int]]:
    """Indices of the A_tilde coefficients of V3_dot that are not identically 0.

    Returns sympy's own (differentiating the translated V3_dot; A_tilde = A* - A_hat, so
    d/dA_tilde = d/dA* at fixed A_hat; a coefficient that still contains A* counts as left)
    and CasADi's (its Jacobian of the same graph), which must agree. Only when none is left
    is V3_dot free of A*, and so the slice A* = A_hat of ``s.expr`` exact.
    """
    E2 = s.sym["E2"]
    a_star = set(s.sym["A_star"])
    coefs = [sp.diff(s.expr["vdot3_any"], a) for a in s.sym["A_star"]]
    left = [i for i, c in enumerate(coefs) if c.free_symbols & a_star or not vanishes(c, E2)]
    left_ad = [i for i, c in enumerate(s.expr["coef_A_tilde"]) if not vanishes(c, E2)]
    return left, left_ad


def cancellation_check(
    design: Design,
    *,
    adaptation: AdaptationHook | None = None,
    symbolic: tuple[str, ...] | None = None,
) -> CheckResult:
    """Prove that every A_tilde term of V3_dot cancels and the closed form holds.

    Parameters
    ----------
    design : Design
        With ``beta == 0`` beta stays the number 0 (the sign controller).
    adaptation : callable, optional
        An adaptation hook of :func:`srwnn.symbolic.laws.closed_loop.closed_loop` instead of
        the design's laws; a wrong law must make this check fail.
    symbolic : tuple of str, optional
        Gains kept symbolic; all of them by default (``beta`` only if ``beta > 0``).

    Returns
    -------
    CheckResult
        ``figure`` counts the A_tilde coefficients that are not identically zero; ``detail``
        names them; ``data`` holds ``terms_left``, ``terms``, ``closed_form`` (whether the
        closed form holds) and ``casadi_agrees``.
    """
    design = require_design(design)
    beta = design.params.beta
    if symbolic is None:
        symbolic = ("k1", "k2", "lambda1", "lambda2") + (("beta",) if beta > 0 else ())
    s = sympy_closed_loop(design, symbolic=symbolic, adaptation=adaptation)
    E2 = s.sym["E2"]
    left, left_ad = a_tilde_left(s)
    agree = left == left_ad
    identity = vanishes(s.expr["vdot3"] - claimed_vdot3(s), E2)
    n_a = len(s.expr["coef_A_tilde"])
    passed = not left and identity and agree
    beta_txt = "beta symbolic" if "beta" in symbolic else f"beta = {beta:g}"
    names = weight_names(design)
    which = ", ".join(names[i] if i < len(names) else str(i) for i in left[:12])
    which += ", ..." if len(left) > 12 else ""
    label = design_label(design)
    detail = (
        f"{len(left)}/{n_a} A_tilde terms left: {label}, gains "
        f"{', '.join(symbolic) or 'numeric'} symbolic, {beta_txt}: "
        + ("every A_tilde term cancels and V3_dot equals the closed form exactly"
           if passed else
           f"{len(left)} of {n_a} A_tilde coefficients are not identically 0"
           + (f" (those of {which})" if left else "")
           + f"; closed form {'holds' if identity else 'does not hold'}")
        + ("" if agree else f"; CasADi's Jacobian leaves {len(left_ad)} (DISAGREES)")
    )
    return CheckResult(
        name=f"A_tilde cancellation ({label}, {beta_txt})", passed=passed,
        figure=len(left), detail=detail, source=source_of(cancellation_check),
        data={"terms_left": len(left), "terms": n_a, "closed_form": identity,
              "casadi_agrees": agree})


def paper_adaptation_laws(
    domega_dA: ca.SX, E2: ca.SX, Lambda_u: ca.SX, *, lambda1: object, lambda2: object
) -> tuple[ca.SX, ca.SX]:
    """Eqs. (25)-(26) as the paper prints them, typed: the oracle the derived laws must meet.

    ``A_hat_dot = lambda1 dOmega_hat/dA_hat E2`` and ``theta_u_hat_dot = lambda2 |E2|
    Lambda_u`` (the paper writes the second as a law for delta_u_hat). The product never
    runs these: its laws are solved from V3
    (:func:`srwnn.symbolic.laws.adaptation.design_adaptation`).
    """
    return lambda1 * domega_dA * E2, lambda2 * ca.fabs(E2) * Lambda_u


def adaptation_hooks() -> dict[str, Callable[..., tuple[ca.SX, ca.SX]]]:
    """Deliberately wrong adaptation laws that the cancellation check must reject.

    ``flipped_sign``: ``-lambda1 dOmega_hat/dA_hat E2``; ``double_lambda1``: lambda1
    doubled in the law but not in V3; ``dropped_component``: the first gradient component
    set to 0.
    """

    def flipped(grad, E2, lam, *, lambda1, lambda2):
        return -lambda1 * grad * E2, lambda2 * ca.fabs(E2) * lam

    def doubled(grad, E2, lam, *, lambda1, lambda2):
        return 2 * lambda1 * grad * E2, lambda2 * ca.fabs(E2) * lam

    def dropped(grad, E2, lam, *, lambda1, lambda2):
        g = ca.vertcat(0, grad[1:])
        return lambda1 * g * E2, lambda2 * ca.fabs(E2) * lam

    return {"flipped_sign": flipped, "double_lambda1": doubled, "dropped_component": dropped}


# ---- the registry's checks ---------------------------------------------------------------

def proof_betas(design: Design) -> tuple[float, float]:
    """The two cases every proof covers: beta symbolic (a value > 0) and beta = 0."""
    return max(design.params.beta, 1.0), 0.0


def own_gradient_results(design: Design, quick: bool) -> list[CheckResult]:
    """Eq. (25) fed the network's own ``dy_dA``: a wrong ``dy_dA`` leaves A_tilde terms."""
    out = []
    for b in proof_betas(design):
        r = cancellation_check(design.replace(beta=b), adaptation=paper_adaptation_laws)
        name = r.name.replace("A_tilde cancellation", "A_tilde cancellation with the "
                              "network's own dy_dA in eq. (25)")
        out.append(CheckResult(name, r.passed, r.figure, r.detail,
                               source_of(own_gradient_results), r.data))
    return out


__all__ = ["a_tilde_left", "adaptation_hooks", "cancellation_check", "claimed_vdot3",
           "own_gradient_results", "paper_adaptation_laws", "proof_betas"]
