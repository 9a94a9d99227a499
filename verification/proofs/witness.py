"""Random points and exact-enough evaluation for the case splits of
:mod:`srwnn.verification.proofs.piecewise`: the search for a counterexample.

:func:`evaluate` walks a sympy expression node by node in mpmath (30 digits here), faster
than ``lambdify`` on the unevaluated branches the CasADi translation produces (``lambdify``
rebuilds them, and sympy's ``Max`` asks its assumptions about every argument).
:func:`find_witness` draws points at several scales (positive symbols stay positive) until
one satisfies a region's conditions and makes an entry visibly nonzero.
"""

from __future__ import annotations

import random

import mpmath
import sympy as sp
from sympy.core.relational import Relational

#: |value| above which a 30-digit evaluation counts as nonzero (the identities are exact).
ZERO_TOL = 1e-20

#: The truth of ``d op 0`` for each relation operator.
RELATION_TRUTH = {">": lambda d: d > 0, ">=": lambda d: d >= 0, "<": lambda d: d < 0,
        "<=": lambda d: d <= 0, "==": lambda d: d == 0, "!=": lambda d: d != 0}


def _variables(exprs: list[sp.Expr]) -> list[sp.Symbol]:
    syms: set[sp.Symbol] = set()
    for e in exprs:
        syms |= e.free_symbols
    return sorted(syms, key=lambda x: x.name)


def sample_value(sym: sp.Symbol, rng: random.Random) -> float:
    mag = 10.0 ** rng.randint(-2, 1) * rng.randint(100, 999) / 100
    if sym.is_positive or sym.is_nonnegative:
        return mag
    return mag if rng.random() < 0.5 else -mag


_FUNCTIONS = {sp.exp: mpmath.exp, sp.log: mpmath.log, sp.sin: mpmath.sin, sp.cos: mpmath.cos,
              sp.tan: mpmath.tan, sp.atan: mpmath.atan, sp.tanh: mpmath.tanh,
              sp.Abs: abs, sp.sign: mpmath.sign, sp.atan2: mpmath.atan2}


def evaluate(expr: sp.Basic, point: dict[sp.Symbol, object],
             memo: dict[sp.Basic, object] | None = None) -> object:
    """``expr`` at ``point`` in mpmath (the caller's precision), node by node.

    Faster than ``lambdify`` on the unevaluated branches the CasADi translation produces
    (``lambdify`` rebuilds them, and sympy's ``Max`` asks its assumptions about every
    argument). Raises ``ZeroDivisionError``/``ValueError`` where the expression is not
    defined, ``TypeError`` for a node it does not know.
    """
    memo = {} if memo is None else memo
    if expr in memo:
        return memo[expr]
    if expr in point:
        value = point[expr]
    elif expr.is_Number:
        value = mpmath.mpf(expr.p) / expr.q if expr.is_Rational else mpmath.mpf(str(expr))
    elif expr is sp.true or expr is sp.false:
        value = bool(expr)
    elif expr is sp.pi:
        value = mpmath.pi
    else:
        args = [evaluate(a, point, memo) for a in expr.args] if not isinstance(
            expr, sp.Piecewise) else None
        if isinstance(expr, sp.Add):
            value = mpmath.fsum(args)
        elif isinstance(expr, sp.Mul):
            value = mpmath.fprod(args)
        elif isinstance(expr, sp.Pow):
            value = args[0] ** args[1]
        elif isinstance(expr, sp.Max):
            value = max(args)
        elif isinstance(expr, sp.Min):
            value = min(args)
        elif isinstance(expr, Relational):
            value = bool(RELATION_TRUTH[expr.rel_op](args[0] - args[1]))
        elif isinstance(expr, sp.And):
            value = all(args)
        elif isinstance(expr, sp.Or):
            value = any(args)
        elif isinstance(expr, sp.Not):
            value = not args[0]
        elif isinstance(expr, sp.Piecewise):
            value = mpmath.nan
            for e, c in expr.args:
                if evaluate(c, point, memo):
                    value = evaluate(e, point, memo)
                    break
        elif expr.func in _FUNCTIONS:
            value = _FUNCTIONS[expr.func](*args)
        else:
            raise TypeError(f"no numeric value for {type(expr).__name__}")
    memo[expr] = value
    return value


def find_witness(expr: sp.Tuple, conditions: list[tuple[sp.Expr, bool]], back: dict,
                 rng: random.Random, tries: int) -> dict[str, float] | None:
    """A point where every condition holds (``g > 0`` strict, else ``g >= 0``) and an entry
    of ``expr`` is not 0, or None if none was found in ``tries`` random points (at 30
    digits). The point is given in the original symbols: ``back`` maps each to the
    expression it became in the region (a symbol split by substitution)."""
    syms = _variables([*expr, *[g for g, _ in conditions], *back.values()])
    with mpmath.workdps(30):
        for _ in range(tries):
            point = {x: mpmath.mpf(sample_value(x, rng)) for x in syms}
            memo: dict[sp.Basic, object] = {}
            try:
                if not all(evaluate(g, point, memo) > 0 if strict else
                           evaluate(g, point, memo) >= 0 for g, strict in conditions):
                    continue
                vals = [evaluate(e, point, memo) for e in expr]
                if any(mpmath.isfinite(v) and abs(v) > ZERO_TOL for v in vals):
                    return {str(k): float(evaluate(v, point, memo)) for k, v in back.items()}
            except (ZeroDivisionError, ValueError, TypeError, OverflowError):
                continue
    return None


__all__ = ["RELATION_TRUTH", "ZERO_TOL", "evaluate", "find_witness", "sample_value"]
