"""Rigorous region certificate for the V3_dot bound (issue 3, item 6).

The proved bound (:func:`srwnn.symbolic.laws.error_dynamics.vdot3_bound_function`)

    bound(E1, E2, delta_u_hat) = -K1 E1^2 - K2 E2^2 + delta_u_hat beta |E2| / (|E2| + beta)

is translated exactly into sympy (:mod:`srwnn.verification.proofs.sympy_bridge`) and
evaluated in interval arithmetic on python-flint ``arb`` balls
(:mod:`srwnn.verification.certificates.arb`). A branch-and-bound over a user box in (E1, E2,
delta_u_hat) bisects until each box is certified (the ball of the bound lies entirely below
0) or is small enough to join the residual set. The residual set is
reported with a concrete point inside it where the bound is >= 0, evaluated exactly in
rational arithmetic.

With the target ``"theorem1"`` the claim certified is Theorem 1's ``bound <= -K1 E1^2 - K2
E2^2``; the difference is simplified exactly by sympy first, so that the cancelling squares
do not widen the intervals.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import sympy as sp

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.error_dynamics import vdot3_bound_function
from srwnn.verification.certificates.arb import Arb, arb_compile, interval
from srwnn.verification.proofs.sympy_bridge import function_to_sympy
from srwnn.verification.result import CheckResult, source_of

#: Default box: E1 in [-2, 2] rad, E2 in [-2, 2] rad/s, delta_u_hat in [0, 1].
DEFAULT_BOX: tuple[tuple[float, float], ...] = ((-2.0, 2.0), (-2.0, 2.0), (0.0, 1.0))
BOX_NAMES = ("E1", "E2", "delta_u_hat")
TARGETS = ("negative", "theorem1")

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


def checked_expression(design: Design, target: str) -> tuple[sp.Expr, list]:
    """The exact sympy quantity that the certificate bounds, and its three symbols.

    ``"negative"``: the translated bound; ``"theorem1"``: bound + K1 E1^2 + K2 E2^2, simplified
    exactly (which must be <= 0).
    """
    if target not in TARGETS:
        raise ValueError(f"target must be one of {TARGETS}, got {target!r}")
    syms = [sp.Symbol("E1", real=True), sp.Symbol("E2", real=True),
            sp.Symbol("delta_u_hat", real=True)]
    [bound] = function_to_sympy(vdot3_bound_function(design), [[s] for s in syms])
    expr = bound[0, 0]
    p = design.params
    if target == "theorem1":
        expr = sp.simplify(
            expr + sp.Rational(p.k1) * syms[0] ** 2 + sp.Rational(p.k2) * syms[1] ** 2
        )
    return expr, syms


def certify_region(
    design: Design,
    box: Sequence[Sequence[float]] = DEFAULT_BOX,
    *,
    target: str = "negative",
    max_depth: int = 15,
    max_evaluations: int = 20000,
) -> Certificate:
    """Certify the V3_dot bound over ``box`` by interval branch-and-bound.

    Parameters
    ----------
    design : Design
        The design whose gains K1, K2 and beta enter the bound (the bound does not depend
        on the plant or the network).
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
    design = require_design(design)
    root = _validate_box(box)
    if max_depth < 0 or max_evaluations < 1:
        raise ValueError(
            f"max_depth must be >= 0 and max_evaluations >= 1, got {max_depth}, "
            f"{max_evaluations}"
        )
    expr, syms = checked_expression(design, target)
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
        val = evaluate([interval(lo, hi) for lo, hi in b])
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
        ce = counterexample(expr, syms, residual, target)
    claim = (
        "V3_dot bound < 0" if target == "negative"
        else "V3_dot bound <= -K1 E1^2 - K2 E2^2 (Theorem 1)"
    )
    return Certificate(
        target=target, claim=f"{claim} (beta = {design.params.beta:g})", box=root,
        certified=not residual, n_certified=len(certified), n_residual=len(residual),
        n_refuted=n_refuted,
        n_evaluations=n_eval, certified_fraction=volume(certified) / total,
        residual_bounding_box=bbox, residual_radius=radius, counterexample=ce,
        residual_boxes=tuple(residual),
    )


def counterexample(expr: sp.Expr, syms: list, residual: list, target: str
                   ) -> dict[str, object] | None:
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


def region_results(design: Design, quick: bool) -> list[CheckResult]:
    """Interval certificates of the V3_dot bound at the design's gains (the registry's check):
    ``bound < 0`` outside a residual set, Theorem 1's claim for beta = 0, and, for beta > 0,
    a counterexample to Theorem 1's claim."""
    src = source_of(certify_region)
    depth = 12 if quick else 15
    beta = design.params.beta
    cert = certify_region(design, DEFAULT_BOX, max_depth=depth)
    ce = cert.counterexample
    consistent = cert.certified or (ce is not None and ce["value_float"] >= 0)
    bb = cert.residual_bounding_box
    residual = (f"; residual |E2| <= {max(abs(bb[1][0]), abs(bb[1][1])):.3g}, radius "
                f"{cert.residual_radius:.3g}" if bb else "")
    out = [CheckResult(
        name=f"region certificate, V3_dot bound < 0 (beta = {beta:g})",
        passed=consistent and cert.certified_fraction > 0, figure=cert.certified_fraction,
        detail=f"{100 * cert.certified_fraction:.1f}% certified{residual}. {cert.summary()}",
        source=src)]
    zero = certify_region(design.replace(beta=0.0), DEFAULT_BOX, target="theorem1",
                          max_depth=depth)
    out.append(CheckResult(
        name="region certificate, beta = 0: bound <= -K1 E1^2 - K2 E2^2",
        passed=zero.certified, figure=zero.certified_fraction,
        detail=f"{100 * zero.certified_fraction:.0f}% of the box certified. {zero.summary()}",
        source=src))
    if beta > 0:
        pos = certify_region(design, DEFAULT_BOX, target="theorem1", max_depth=6,
                             max_evaluations=2000)
        ce = pos.counterexample
        refuted = not pos.certified and ce is not None and ce["value_float"] > 0
        out.append(CheckResult(
            name=f"region certificate, beta = {beta:g}: Theorem 1's bound refuted",
            passed=refuted, figure=None if ce is None else ce["value_float"],
            detail=(f"counterexample excess {ce['value_float']:.3g}" if ce else
                    "no counterexample") + f". {pos.summary()}",
            source=src))
    return out


__all__ = ["BOX_NAMES", "DEFAULT_BOX", "TARGETS", "Certificate", "certify_region",
           "checked_expression", "counterexample", "region_results"]
