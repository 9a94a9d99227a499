"""Steps 1-2 of the ultimate-bound proof: V3_dot of the modified loop, by AD, and its structure.

V3_dot of the modified loop is derived by AD as for the paper's design
(:func:`srwnn.symbolic.laws.closed_loop.closed_loop` with the laws of
:func:`srwnn.symbolic.laws.adaptation.design_adaptation`, the modification included), every gain
(and the modification's leakage settings) symbolic, and translated into sympy. The structure
proved is

    V3_dot = V3_dot_paper + A_tilde^T c_A + theta_tilde^T c_th,

with ``c_A = -(A_hat_dot - lambda1 g E2) / lambda1``, ``c_th = (theta_hat_dot - lambda2 |E2|
Lambda_u) / lambda2`` (the graph's own rates) and ``V3_dot_paper`` the closed form of
:func:`srwnn.verification.proofs.cancellation.claimed_vdot3`; for a leakage argument also the
stated term (sigma: ``c_A = sigma1 A_hat``, ``c_th = -sigma2 theta_hat``; e: the same times
``|E2|``).
"""

from __future__ import annotations

import casadi as ca
import sympy as sp

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.closed_loop import closed_loop
from srwnn.symbolic.laws.error_dynamics import symbolic_gains
from srwnn.verification.proofs.bound_forms import BoundArgument, argument_of
from srwnn.verification.proofs.cancellation import claimed_vdot3
from srwnn.verification.proofs.designs import design_label
from srwnn.verification.proofs.sympy_loop import (
    SympyClosedLoop,
    proof_chart,
    sympy_closed_loop,
    vanishes,
)
from srwnn.verification.result import CheckResult, source_of


def modified_sympy_loop(design: Design, argument: BoundArgument) -> SympyClosedLoop:
    """The modified closed loop in sympy, the gains and the argument's settings symbolic."""
    gains = symbolic_gains(("k1", "k2", "lambda1", "lambda2")
                           + (("beta",) if design.params.beta > 0 else ()))
    gains.update({name: ca.SX.sym(name) for name in argument.symbolic})
    design = proof_chart(design)  # a wrapped heading error read on |E1| < pi
    cl = closed_loop(design, gains=gains)
    return sympy_closed_loop(design, closed=cl)


def opaque_extrema(expr: dict[str, object]) -> dict[str, object]:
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


def structure_check(design: Design) -> CheckResult:
    """Steps 1-2: V3_dot (AD) = paper closed form + the modification's stated terms.

    Raises
    ------
    ValueError
        If the design's modification names no known ultimate-bound argument.
    """
    design = require_design(design)
    arg = argument_of(design)
    if arg is None:
        raise ValueError(f"no ultimate-bound argument for modification "
                         f"{design.modification.name!r}")
    s = modified_sympy_loop(design, arg)
    y, e = s.sym, opaque_extrema(s.expr)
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
    stated = True
    if arg.leakage:
        scale = sp.Integer(1) if arg.leakage == "constant" else sp.Abs(E2)
        s1, s2 = y["sigma1"], y["sigma2"]
        stated = all(vanishes(c - s1 * scale * a, E2)
                     for c, a in zip(c_A, y["A_hat"], strict=True)) and all(
            vanishes(c + s2 * scale * t, E2) for c, t in zip(c_th, y["theta_u_hat"],
                                                              strict=True))
    ok = not left and slice_ok and stated
    what = {"constant": "c_A = sigma1 A_hat, c_th = -sigma2 theta_hat",
            "|E2|": "c_A = sigma1 |E2| A_hat, c_th = -sigma2 |E2| theta_hat"}.get(
        arg.leakage, "c_A, c_th the modification's own rate changes")
    mod = design.modification.name
    return CheckResult(
        name=f"ultimate bound: V3_dot structure ({mod}, {design_label(design)})",
        passed=ok, figure=len(left),
        detail="V3_dot by AD = V3_dot_paper + A_tilde^T c_A + theta_tilde^T c_th, " + what
        + ("" if ok else f": FAILED ({len(left)} A_tilde coefficients off, slice "
           f"{'ok' if slice_ok else 'off'}, stated term {'ok' if stated else 'off'})"),
        source=source_of(structure_check),
        data={"coefficients_off": len(left), "slice": slice_ok, "stated_term": stated})


__all__ = ["modified_sympy_loop", "opaque_extrema", "structure_check"]
