"""Rigorous region certificate for the V3_dot bound (issue 3, item 6).

The proved bound (:func:`srwnn.symbolic.laws.error_dynamics.vdot3_bound_function`)

    bound(E1, E2, delta_u_hat) = -K1 E1^2 - K2 E2^2 + delta_u_hat beta |E2| / (|E2| + beta)

is translated exactly into sympy (:mod:`srwnn.verification.proofs.sympy_bridge`) and evaluated in
interval arithmetic on python-flint ``arb`` balls (midpoint-radius, outward rounding), with
tight enclosures of ``|.|`` and even powers taken from the ball's end points. A branch-and-bound
over a user box in (E1, E2, delta_u_hat) bisects until each box is certified (the ball of the
bound lies entirely below 0) or is small enough to join the residual set. The residual set is
reported with a concrete point inside it where the bound is >= 0, evaluated exactly in
rational arithmetic.

With the target ``"theorem1"`` the claim certified is Theorem 1's ``bound <= -K1 E1^2 - K2
E2^2``; the difference is simplified exactly by sympy first, so that the cancelling squares
do not widen the intervals.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import flint
import sympy as sp

from srwnn.symbolic.design import Design, as_design
from srwnn.symbolic.laws.error_dynamics import vdot3_bound_function
from srwnn.symbolic.params import ControllerParams
from srwnn.verification.proofs.sympy_bridge import TranslationError, function_to_sympy

#: Default box: E1 in [-2, 2] rad, E2 in [-2, 2] rad/s, delta_u_hat in [0, 1].
DEFAULT_BOX: tuple[tuple[float, float], ...] = ((-2.0, 2.0), (-2.0, 2.0), (0.0, 1.0))
BOX_NAMES = ("E1", "E2", "delta_u_hat")
TARGETS = ("negative", "theorem1")

Arb = flint.arb


def _interval(lo: float, hi: float) -> Arb:
    """A ball that contains ``[lo, hi]`` (outward rounded)."""
    return Arb(lo).union(Arb(hi))


def _abs(x: Arb) -> Arb:
    # arb's own abs keeps a ball around 0 when x straddles 0; this one gives [0, max |x|]
    if x >= 0:
        return x
    if x <= 0:
        return -x
    return Arb(0).union(abs(x).upper())


def _pow_int(x: Arb, n: int) -> Arb:
    if n == 0:
        return Arb(1)
    if n < 0:
        return 1 / _pow_int(x, -n)
    base = _abs(x) if n % 2 == 0 else x
    lo, hi = base.lower(), base.upper()  # x^n is monotone on the (nonnegative) base
    if n % 2 == 0 and not base >= 0:
        # the ball [0, max |x|] of _abs reaches a little below 0 (midpoint-radius form), and
        # lo^n > 0 would then leave out the values near x = 0
        lo = Arb(0)
    return (lo**n).union(hi**n)


def _sign(x: Arb) -> Arb:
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
                return lambda v: _pow_int(b(v), n)
            exv = build(ex)
            return lambda v: b(v) ** exv(v)
        if isinstance(e, sp.Abs):
            return lambda v: _abs(args[0](v))
        if isinstance(e, sp.sign):
            return lambda v: _sign(args[0](v))
        if isinstance(e, sp.exp):
            return lambda v: args[0](v).exp()
        if isinstance(e, sp.log):
            return lambda v: args[0](v).log()
        raise TranslationError(f"arb evaluation: sympy {type(e).__name__} is not supported")

    return build(sp.sympify(expr))


@dataclass(frozen=True)
class Certificate:
    """Outcome of a branch-and-bound certification over a box.

    Attributes
    ----------
    target : str
        ``"negative"`` (bound < 0) or ``"theorem1"`` (bound <= -K1 E1^2 - K2 E2^2).
    claim : str
        The claim certified, in words.
    box : tuple
        The user box, ``((lo, hi),) * 3`` in (E1, E2, delta_u_hat).
    certified : bool
        Whether the claim holds on the whole box.
    n_certified, n_residual, n_refuted, n_evaluations : int
        Boxes certified, boxes in the residual set, residual boxes on which the claim
        provably fails everywhere (not split further), interval evaluations.
    certified_fraction : float
        Volume fraction of the box that is certified.
    residual_bounding_box : tuple or None
        Smallest box containing every residual box.
    residual_radius : float or None
        Largest ``sqrt(E1^2 + E2^2)`` over the residual set (an enclosing radius).
    counterexample : dict or None
        A point of the residual set where the claim fails, with the exact value (``value``
        as a rational string, ``value_float``) of the checked quantity there.
    residual_boxes : tuple
        The residual boxes themselves.
    """

    target: str
    claim: str
    box: tuple[tuple[float, float], ...]
    certified: bool
    n_certified: int
    n_residual: int
    n_refuted: int
    n_evaluations: int
    certified_fraction: float
    residual_bounding_box: tuple[tuple[float, float], ...] | None
    residual_radius: float | None
    counterexample: dict[str, object] | None
    residual_boxes: tuple[tuple[tuple[float, float], ...], ...] = field(repr=False)

    def summary(self) -> str:
        """One line: the claim, the verdict and the residual set."""
        if self.certified:
            return f"{self.claim}: certified on the whole box ({self.n_certified} boxes)"
        bb = ", ".join(f"{n} in [{lo:.4g}, {hi:.4g}]"
                       for n, (lo, hi) in zip(BOX_NAMES, self.residual_bounding_box,
                                              strict=True))
        ce = self.counterexample
        ce_txt = "" if ce is None else (
            f"; counterexample E1={ce['E1']:.6g}, E2={ce['E2']:.6g}, "
            f"delta_u_hat={ce['delta_u_hat']:.6g} gives {ce['value_float']:.3e}"
        )
        return (
            f"{self.claim}: not certified on {self.n_residual} boxes "
            f"({self.n_refuted} provably failing) "
            f"({100 * (1 - self.certified_fraction):.3g}% of the volume) inside {bb}, "
            f"radius {self.residual_radius:.4g}{ce_txt}"
        )


def _validate_box(box: Sequence[Sequence[float]]) -> tuple[tuple[float, float], ...]:
    try:
        pairs = tuple((float(lo), float(hi)) for lo, hi in box)
    except (TypeError, ValueError):
        raise ValueError(f"box must be three (lo, hi) pairs, got {box!r}") from None
    if len(pairs) != 3:
        raise ValueError(f"box must have 3 (lo, hi) pairs (E1, E2, delta_u_hat), got {box!r}")
    for name, (lo, hi) in zip(BOX_NAMES, pairs, strict=True):
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ValueError(f"box {name} must be a finite interval lo < hi, got {(lo, hi)!r}")
    return pairs


def checked_expression(params: ControllerParams, target: str) -> tuple[sp.Expr, list]:
    """The exact sympy quantity that the certificate bounds, and its three symbols.

    ``"negative"``: the translated bound; ``"theorem1"``: bound + K1 E1^2 + K2 E2^2, simplified
    exactly (which must be <= 0).
    """
    if target not in TARGETS:
        raise ValueError(f"target must be one of {TARGETS}, got {target!r}")
    syms = [sp.Symbol("E1", real=True), sp.Symbol("E2", real=True),
            sp.Symbol("delta_u_hat", real=True)]
    [bound] = function_to_sympy(vdot3_bound_function(params), [[s] for s in syms])
    expr = bound[0, 0]
    if target == "theorem1":
        expr = sp.simplify(
            expr + sp.Rational(params.k1) * syms[0] ** 2 + sp.Rational(params.k2) * syms[1] ** 2
        )
    return expr, syms


def certify_region(
    params: Design | ControllerParams | None = None,
    box: Sequence[Sequence[float]] = DEFAULT_BOX,
    *,
    target: str = "negative",
    max_depth: int = 15,
    max_evaluations: int = 20000,
) -> Certificate:
    """Certify the V3_dot bound over ``box`` by interval branch-and-bound.

    Parameters
    ----------
    params : Design or ControllerParams, optional
        The design whose gains K1, K2 and beta enter the bound (Table 1 by default; the
        bound does not depend on the plant or the network).
    box : three (lo, hi) pairs
        Ranges of E1, E2 and delta_u_hat.
    target : {"negative", "theorem1"}
        ``"negative"``: certify ``bound < 0``; ``"theorem1"``: certify
        ``bound <= -K1 E1^2 - K2 E2^2`` (holds on every box when beta = 0).
    max_depth : int
        Bisections per box at most (each splits the relatively widest side).
    max_evaluations : int
        Interval evaluations at most; unfinished boxes join the residual set.

    Returns
    -------
    Certificate

    Raises
    ------
    ValueError
        If the box, target or limits are invalid.
    """
    params = as_design(params).params
    root = _validate_box(box)
    if max_depth < 0 or max_evaluations < 1:
        raise ValueError(
            f"max_depth must be >= 0 and max_evaluations >= 1, got {max_depth}, "
            f"{max_evaluations}"
        )
    expr, syms = checked_expression(params, target)
    evaluate = arb_compile(expr, syms)
    widths = [hi - lo for lo, hi in root]

    def ok(val: Arb) -> bool:
        return bool(val < 0) if target == "negative" else bool(val <= 0)

    def refuted(val: Arb) -> bool:  # the claim fails at every point of the box
        return bool(val >= 0) if target == "negative" else bool(val > 0)

    stack = [(root, 0)]
    certified: list = []
    residual: list = []
    n_refuted = 0
    n_eval = 0
    while stack:
        b, depth = stack.pop()
        if n_eval >= max_evaluations:
            residual.append(b)
            continue
        n_eval += 1
        val = evaluate([_interval(lo, hi) for lo, hi in b])
        if ok(val):
            certified.append(b)
        elif refuted(val):
            n_refuted += 1
            residual.append(b)
        elif depth >= max_depth:
            residual.append(b)
        else:
            i = max(range(3), key=lambda k: (b[k][1] - b[k][0]) / widths[k])
            lo, hi = b[i]
            # the halves share the float split point, so they cover the box exactly
            mid = 0.5 * (lo + hi)
            left, right = list(b), list(b)
            left[i], right[i] = (lo, mid), (mid, hi)
            stack += [(tuple(right), depth + 1), (tuple(left), depth + 1)]

    def volume(bs: list) -> float:
        return sum(math.prod(hi - lo for lo, hi in x) for x in bs)

    total = math.prod(widths)
    bbox = radius = ce = None
    if residual:
        bbox = tuple(
            (min(x[k][0] for x in residual), max(x[k][1] for x in residual)) for k in range(3)
        )
        radius = max(
            math.hypot(max(abs(x[0][0]), abs(x[0][1])), max(abs(x[1][0]), abs(x[1][1])))
            for x in residual
        )
        ce = _counterexample(expr, syms, residual, target)
    claim = (
        "V3_dot bound < 0" if target == "negative"
        else "V3_dot bound <= -K1 E1^2 - K2 E2^2 (Theorem 1)"
    )
    return Certificate(
        target=target, claim=f"{claim} (beta = {params.beta:g})", box=root,
        certified=not residual, n_certified=len(certified), n_residual=len(residual),
        n_refuted=n_refuted,
        n_evaluations=n_eval, certified_fraction=volume(certified) / total,
        residual_bounding_box=bbox, residual_radius=radius, counterexample=ce,
        residual_boxes=tuple(residual),
    )


def _counterexample(expr: sp.Expr, syms: list, residual: list, target: str):
    """A residual point where the claim provably fails.

    Points are ranked by a float evaluation, then decided in exact rational arithmetic (or,
    for a value that is not rational, on an outward-rounded arb ball).
    """
    f = sp.lambdify(syms, expr, modules="math")
    candidates = []
    for b in residual:
        points = [tuple(lo + frac * (hi - lo) for lo, hi in b) for frac in (0.5, 0.25, 0.75)]
        # the box point nearest to E1 = E2 = 0, where the bound is largest for small errors
        points.append(tuple(min(max(0.0, lo), hi) for lo, hi in b[:2]) + (b[2][1],))
        for pt in points:
            try:
                candidates.append((f(*pt), pt))
            except (ZeroDivisionError, ValueError):
                continue
    candidates.sort(key=lambda c: -c[0])
    evaluate = arb_compile(expr, syms)
    for _, pt in candidates[:20]:
        exact = expr.subs({s: sp.Rational(v) for s, v in zip(syms, pt, strict=True)})
        if exact.is_Rational:
            fails = bool(exact >= 0 if target == "negative" else exact > 0)
            value, value_float = str(exact), float(exact)
        else:
            # not a rational number (e.g. an exp in a user's bound): decide on an arb ball
            # around the exact value, never on a rounded guess of it
            ball = evaluate([Arb(v) for v in pt])
            fails = bool(ball >= 0 if target == "negative" else ball > 0)
            value, value_float = ball.str(radius=True), float(ball.mid())
        if fails:
            return {
                "E1": pt[0], "E2": pt[1], "delta_u_hat": pt[2],
                "value": value, "value_float": value_float,
            }
    return None
