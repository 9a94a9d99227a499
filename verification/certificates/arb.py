"""Interval arithmetic on python-flint ``arb`` balls for the certificates.

:func:`arb_compile` turns a sympy expression into an evaluator on ``arb`` balls
(midpoint-radius, outward rounding), with tight enclosures of ``|.|`` and of even powers
taken from a ball's end points. The region certificate, the ultimate-bound certificate and
the plants' dissipation certificate evaluate their claims with it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import flint
import sympy as sp

from srwnn.verification.proofs.sympy_bridge import TranslationError

Arb = flint.arb


def interval(lo: float, hi: float) -> Arb:
    """A ball that contains ``[lo, hi]`` (outward rounded)."""
    return Arb(lo).union(Arb(hi))


def ball_abs(x: Arb) -> Arb:
    """``|x|`` as ``[0, max |x|]`` where ``x`` straddles 0 (tighter than arb's own)."""
    # arb's own abs keeps a ball around 0 when x straddles 0; this one gives [0, max |x|]
    if x >= 0:
        return x
    if x <= 0:
        return -x
    return Arb(0).union(abs(x).upper())


def pow_int(x: Arb, n: int) -> Arb:
    """``x^n`` from the end points of ``x`` (an even power of a ball around 0 keeps 0)."""
    if n == 0:
        return Arb(1)
    if n < 0:
        return 1 / pow_int(x, -n)
    base = ball_abs(x) if n % 2 == 0 else x
    lo, hi = base.lower(), base.upper()  # x^n is monotone on the (nonnegative) base
    if n % 2 == 0 and not base >= 0:
        # the ball [0, max |x|] of ball_abs reaches a little below 0 (midpoint-radius form), and
        # lo^n > 0 would then leave out the values near x = 0
        lo = Arb(0)
    return (lo**n).union(hi**n)


def ball_sign(x: Arb) -> Arb:
    """``sign(x)``: 1 or -1 where decided, else the ball [-1, 1]."""
    if x > 0:
        return Arb(1)
    if x < 0:
        return Arb(-1)
    return Arb(-1).union(Arb(1))


def arb_compile(expr: sp.Expr, symbols: Sequence[sp.Symbol]) -> Callable[[Sequence[Arb]], Arb]:
    """Compile a sympy expression into an ``arb`` interval evaluator of ``symbols``.

    Supported: numbers, symbols, ``+``, ``*``, integer and rational powers, ``Abs``,
    ``sign``, ``exp``, ``log``, ``sqrt``. Raises :class:`TranslationError` otherwise.
    """
    index = {s: i for i, s in enumerate(symbols)}

    def build(e: sp.Expr) -> Callable[[Sequence[Arb]], Arb]:
        if e in index:
            i = index[e]
            return lambda v: v[i]
        if e.is_Integer:
            c = Arb(int(e))
            return lambda v: c
        if e.is_Rational:
            c = Arb(int(e.p)) / int(e.q)
            return lambda v: c
        if e.is_Float:
            # a sympy Float may carry more bits than a double: take its exact binary value
            q = sp.Rational(e)
            c = Arb(int(q.p)) / int(q.q)
            return lambda v: c
        args = [build(a) for a in e.args]
        if e.is_Add:
            def add(v):
                acc = args[0](v)
                for a in args[1:]:
                    acc = acc + a(v)
                return acc
            return add
        if e.is_Mul:
            def mul(v):
                acc = args[0](v)
                for a in args[1:]:
                    acc = acc * a(v)
                return acc
            return mul
        if e.is_Pow:
            b, ex = args[0], e.args[1]
            if ex.is_Integer:
                n = int(ex)
                return lambda v: pow_int(b(v), n)
            exv = build(ex)
            return lambda v: b(v) ** exv(v)
        if isinstance(e, sp.Abs):
            return lambda v: ball_abs(args[0](v))
        if isinstance(e, sp.sign):
            return lambda v: ball_sign(args[0](v))
        if isinstance(e, sp.exp):
            return lambda v: args[0](v).exp()
        if isinstance(e, sp.log):
            return lambda v: args[0](v).log()
        raise TranslationError(f"arb evaluation: sympy {type(e).__name__} is not supported")

    return build(sp.sympify(expr))


__all__ = ["Arb", "arb_compile", "ball_abs", "ball_sign", "interval", "pow_int"]
