"""The laws solved from V3 alone equal eqs. (25)-(26), proved for every gain value.

:func:`srwnn.symbolic.law_derivation.derive_adaptation_laws` solves the adaptation laws from
the Lyapunov candidate (eq. 27) by cancelling the A_tilde and theta_u_tilde coefficients of
the worst-case V3_dot; the solve does not involve the robust modification (a stated term
added after it). Here sympy proves the solved laws equal the paper's printed eqs. (25)-(26)
(:func:`srwnn.verification.proofs.cancellation.paper_adaptation_laws`), with the network's
gradient: CasADi's for the SRWNN, the network's own ``dy_dA`` for another one, so a wrong
``dy_dA`` makes the laws differ.
"""

from __future__ import annotations

import sympy as sp

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.law_derivation import derive_adaptation_laws
from srwnn.symbolic.laws.error_dynamics import symbolic_gains
from srwnn.verification.proofs.cancellation import paper_adaptation_laws, proof_betas
from srwnn.verification.proofs.designs import design_label, srwnn_variants
from srwnn.verification.proofs.sympy_loop import GAINS, sympy_closed_loop, vanishes
from srwnn.verification.result import CheckResult, source_of


def derived_law_check(design: Design) -> CheckResult:
    """Prove that the laws derived from V3 alone equal eqs. (25)-(26) for every gain value.

    The gradient in eq. (25) is the one the law is given (``approximator.law_gradient``):
    CasADi's Jacobian for the SRWNN, the network's own ``dy_dA`` for a user's network.
    """
    design = require_design(design)
    gains = symbolic_gains(GAINS)
    d = derive_adaptation_laws(design.replace(beta=proof_betas(design)[0]), gains=gains)
    cl = d.closed
    A_25, th_26 = paper_adaptation_laws(cl.domega_dA, cl.E2, cl.law.Lambda_u,
                                        lambda1=gains["lambda1"], lambda2=gains["lambda2"])
    s = sympy_closed_loop(design, closed=cl, extra={
        "diff_A": d.A_hat_dot - A_25, "diff_theta": d.theta_u_hat_dot - th_26,
    }, extra_inputs={"rate_A": d.rate_A, "rate_theta": d.rate_theta})
    E2 = s.sym["E2"]
    diffs = list(s.expr["diff_A"]) + list(s.expr["diff_theta"])
    differing = sum(not vanishes(sp.sympify(e), E2) for e in diffs)
    grad = ("CasADi's dOmega_hat/dA_hat" if design.approximator.law_gradient == "ad"
            else "the network's own dy_dA")
    return CheckResult(
        name=f"derived laws = eqs. (25)-(26) ({design_label(design)})",
        passed=differing == 0, figure=differing,
        detail=f"{differing}/{len(diffs)} entries differ: A_hat_dot and theta_u_hat_dot "
        "solved from V3 (eq. 27) alone, by cancelling the A_tilde and theta_u_tilde "
        f"coefficients of the worst-case V3_dot, against lambda1 E2 x {grad} and "
        "lambda2 |E2| Lambda_u (gains symbolic)",
        source=source_of(derived_law_check))


def derived_law_results(design: Design, quick: bool) -> list[CheckResult]:
    """:func:`derived_law_check` for the design (the SRWNN: every N_w, gradient pair)."""
    return [derived_law_check(variant) for variant in srwnn_variants(design)]


__all__ = ["derived_law_check", "derived_law_results"]
