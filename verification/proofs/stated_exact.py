"""The exact steps of the stated-term check (:mod:`srwnn.verification.proofs.stated_terms`).

Without Max/Min/Piecewise in the residual it is decided directly (the sign of E2 split). With
them (projection, dead zone) the claim is the sum of two exact steps: the loop step,
``dV3_dot/dA_tilde + H (rates(y) - y) = 0`` along the design's loop with every branch atom
opaque (the same atoms on both sides), and the operator step, ``rates(y) - y =
stated_change(y)`` for free ``y``, weights, E2, gains and settings, decided by case splits
(:func:`srwnn.verification.proofs.piecewise.decide_zero`; floating constants read as the
decimals they are written as, each setting on its validated domain). Every step runs
within a wall-clock budget (:func:`srwnn.verification.proofs.budget.within_budget`) and
reports "undecided" when it is spent.
"""

from __future__ import annotations

import functools

import casadi as ca
import sympy as sp

from srwnn.symbolic.design import Design
from srwnn.symbolic.laws.error_dynamics import AdaptationHook, symbolic_gains
from srwnn.symbolic.laws.modifications import Modification, RateContext
from srwnn.verification.proofs.budget import within_budget
from srwnn.verification.proofs.piecewise import Decision, decide_zero, opaque_branches
from srwnn.verification.proofs.stated_terms import StatedTerms, settings_symbols, stated_terms
from srwnn.verification.proofs.sympy_bridge import function_to_sympy
from srwnn.verification.proofs.sympy_loop import proof_chart, sympy_closed_loop, vanishes

#: Wall-clock budget of each exact step, s (the paper's designs take a few seconds).
EXACT_BUDGET = 60.0


def setting_symbol(modification: Modification, name: str) -> sp.Expr:
    """A sympy symbol for a setting on its validated domain (``low + excess`` where the
    modification declares ``lower_bounds``)."""
    low = type(modification).lower_bounds.get(name)
    if low is not None:
        return sp.Rational(repr(float(low))) + sp.Symbol(f"{name}_excess", positive=True)
    if name in modification.positive_settings:
        return sp.Symbol(name, positive=True)
    return sp.Symbol(name, nonnegative=True)


@functools.lru_cache(maxsize=32)
def operator_step(modification: Modification, n_A: int, positive: tuple[int, ...]
                  ) -> Decision:
    """``rates(y) - y = stated_change(y)`` for free ``y``, weights, E2, gains and settings.

    Decided by :func:`srwnn.verification.proofs.piecewise.decide_zero` (floating constants
    read as decimals). Cached: it depends only on the modification and the network's size.
    """
    yA, yt = ca.SX.sym("y_A", n_A), ca.SX.sym("y_theta", 3)
    A, th = ca.SX.sym("A_hat", n_A), ca.SX.sym("theta_u_hat", 3)
    E2, l1, l2 = ca.SX.sym("E2"), ca.SX.sym("lambda1"), ca.SX.sym("lambda2")
    sets = settings_symbols(modification)
    ctx = RateContext(A_hat=A, theta_u_hat=th, E2=E2, lambda1=l1, lambda2=l2,
                      positive=positive, overrides=sets)
    R = modification.rates(yA, yt, ctx)
    S = modification.stated_change(yA, yt, ctx)
    f = ca.Function("operator_step", [yA, yt, A, th, E2, l1, l2, *sets.values()],
                    [ca.vertcat(R[0] - yA - S[0], R[1] - yt - S[1])])

    def vec(name: str, n: int) -> list[sp.Symbol]:
        return [sp.Symbol(f"{name}_{k}", real=True) for k in range(n)]

    inputs = [vec("y_A", n_A), vec("y_theta", 3), vec("A_hat", n_A), vec("theta_u_hat", 3),
              [sp.Symbol("E2", real=True)], [sp.Symbol("lambda1", positive=True)],
              [sp.Symbol("lambda2", positive=True)],
              *[[setting_symbol(modification, n)] for n in sets]]
    [out] = function_to_sympy(f, inputs, constants="decimal")
    return decide_zero(list(out))


def loop_step(design: Design, terms: StatedTerms, *, branches: bool) -> tuple[str, int]:
    """The loop's residual decided exactly: ``("proved" | "disproved", entries off)``.

    ``branches``: the residual has Max/Min/Piecewise atoms; then ``terms.loop_residual``
    (``rates(y) - y`` in place of the stated change) is decided with each atom opaque.
    """
    out = terms.loop_residual if branches else terms.residual
    s = sympy_closed_loop(design, closed=terms.closed, extra={"residual": out},
                          only_extra=True)
    entries = s.expr["residual"]
    entries = entries if isinstance(entries, list) else [entries]
    if branches:
        entries = opaque_branches(entries)
    E2 = s.sym["E2"]
    off = sum(not vanishes(sp.sympify(e), E2) for e in entries)
    return ("proved" if off == 0 else "disproved"), off


def has_branches(expr: ca.SX) -> bool:
    """Whether a CasADi expression uses fmin, fmax, comparisons or if-else."""
    ops = {ca.OP_FMIN, ca.OP_FMAX, ca.OP_LT, ca.OP_LE, ca.OP_EQ, ca.OP_NE,
           ca.OP_IF_ELSE_ZERO, ca.OP_NOT, ca.OP_AND, ca.OP_OR}
    f = ca.Function("probe", ca.symvar(expr), [expr])
    return any(f.instruction_id(k) in ops for k in range(f.n_instructions()))


def exact_proof(design: Design, *, adaptation: AdaptationHook | None = None,
                symbolic: tuple[str, ...] | None = None, budget: float = EXACT_BUDGET
                ) -> dict[str, object]:
    """The exact steps, each within ``budget`` seconds.

    Returns
    -------
    dict
        ``verdict`` ("proved", "disproved", "undecided"), ``steps`` (what each step gave),
        ``why`` (for undecided or disproved), ``witness`` (a counterexample of the operator
        step, symbol name -> value), ``seconds``.
    """
    chart = proof_chart(design)
    beta = chart.params.beta
    if symbolic is None:
        symbolic = ("k1", "k2", "lambda1", "lambda2") + (("beta",) if beta > 0 else ())
    gains: dict[str, object] = dict(symbolic_gains(symbolic))
    gains.update(settings_symbols(chart.modification))
    terms = stated_terms(chart, gains=gains, adaptation=adaptation)
    branches = has_branches(terms.residual)
    steps: dict[str, str] = {}
    seconds = 0.0
    loop = within_budget(lambda: loop_step(chart, terms, branches=branches), budget)
    seconds += loop.seconds
    if loop.timed_out:
        steps["loop"] = f"undecided (budget of {budget:g} s spent)"
        return {"verdict": "undecided", "steps": steps, "why": steps["loop"],
                "witness": None, "seconds": seconds}
    verdict, off = loop.value
    steps["loop"] = verdict + (f" ({off} entries off)" if off else "")
    if verdict == "disproved":
        return {"verdict": "disproved", "steps": steps, "why": f"{off} coefficient entries "
                "differ from the stated terms", "witness": None, "seconds": seconds}
    if not branches:
        return {"verdict": "proved", "steps": steps, "why": "", "witness": None,
                "seconds": seconds}
    net = chart.approximator
    op = within_budget(lambda: operator_step(chart.modification, net.n_A, net.positive),
                       budget)
    seconds += op.seconds
    if op.timed_out:
        steps["operator"] = f"undecided (budget of {budget:g} s spent)"
        return {"verdict": "undecided", "steps": steps, "why": steps["operator"],
                "witness": None, "seconds": seconds}
    d: Decision = op.value
    steps["operator"] = f"{d.verdict} ({d.cases} cases, {d.infeasible} impossible)"
    why = {"disproved": "rates(y) - y differs from stated_change(y)",
           "undecided": d.why}.get(d.verdict, "")
    return {"verdict": d.verdict, "steps": steps, "why": why, "witness": d.witness,
            "seconds": seconds}


__all__ = ["EXACT_BUDGET", "exact_proof", "has_branches", "loop_step", "operator_step",
           "setting_symbol"]
