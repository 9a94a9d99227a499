"""The one linear solve of the law derivations: ``coef(unknown) = 0`` for an affine coef.

Both laws solve their adaptation rates this way: the paper's from V3
(:mod:`srwnn.symbolic.law_derivation`) and the strict-feedback law's from V_n, step by step
(:mod:`srwnn.symbolic.laws.strict_feedback.derivation`).
"""

from __future__ import annotations

import casadi as ca

from srwnn.symbolic.errors import SrwnnError


class DerivationError(SrwnnError):
    """No implementable adaptation law cancels the parameter-error terms."""


def solve_affine(coef: ca.SX, unknown: ca.SX, what: str) -> ca.SX:
    """Solve ``coef(unknown) = 0`` for an affine ``coef``; raise if it has no unique root.

    Raises
    ------
    DerivationError
        If ``coef`` is not affine in ``unknown`` or its Jacobian is singular.
    """
    J = ca.jacobian(coef, unknown)
    if ca.depends_on(J, unknown):
        raise DerivationError(f"the {what} coefficient is not affine in the unknown rate")
    c0 = ca.substitute(coef, unknown, ca.DM.zeros(unknown.shape))
    sp = J.sparsity()
    if sp.is_diag() and J.nnz() == unknown.numel():
        # a diagonal system (the usual case, e.g. -I/lambda1): divide, keep the law readable
        return -c0 / ca.diag(J)
    if J.nnz() == 0 or ca.sprank(sp) < unknown.numel():
        raise DerivationError(
            f"no {what} rate cancels the {what} terms: their coefficient does not depend on it "
            "(the Lyapunov candidate needs a term in that parameter error)"
        )
    return ca.solve(J, -c0)


__all__ = ["DerivationError", "solve_affine"]
