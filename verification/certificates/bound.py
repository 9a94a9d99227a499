"""Interval certificate of V3_dot < 0 outside the ultimate-bound set (issue 9, item 3).

The certified quantity is the proved upper bound of V3_dot of the modified loop, before the
Young steps, in the error coordinates that include the weight errors:

- sigma, in ``(E1, E2, a = ||A_tilde||, u = ||theta_tilde||)``::

    B = -K1 E1^2 - K2 E2^2 + beta^2 ||Lambda_bar||^2 / (2 sigma2)
        + sigma1/2 (M^2 - a^2) - sigma2/2 (u^2 - Theta^2),
    Lambda_bar = (1, |E1| + P0, |E2| + K1 |E1| + P1)

  (steps 1-5 of :mod:`srwnn.verification.proofs.ultimate_bound`, then Cauchy-Schwarz
  ``sum |theta_i| Lambda_i <= ||theta_hat|| ||Lambda||``, checked here as Lagrange's
  identity, and ``beta t L - sigma2/2 t^2 = beta^2 L^2/(2 sigma2) - sigma2/2 (t - beta
  L/sigma2)^2`` with ``t = ||theta_hat||``; the dropped ``-sigma1/2 ||A_hat||^2`` is <= 0);
- projection, in ``(E1, E2)`` (the weight errors are bounded by the projection sets and do
  not enter)::

    B = -K1 E1^2 - K2 E2^2 + beta theta_max (Lambda_bar_1 + Lambda_bar_2 + Lambda_bar_3),

  and the set is ``V2 = (E1^2 + E2^2)/2 <= b0 / min(K1, K2)`` (times the projection sets):
  the proof's ``V3_dot <= -K1/2 E1^2 - K2/2 E2^2 + b0`` is negative outside it.

The bound is translated into python-flint ``arb`` interval arithmetic
(:func:`srwnn.verification.certificates.arb.arb_compile`) and a branch-and-bound over a box
certifies ``B < 0`` box by box. Boxes left over must lie inside the ultimate-bound set
``V3 <= b / c`` (checked on intervals too); a left-over box that does not is a failure, with
a concrete point where ``B >= 0`` outside the set if one is found.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp

from srwnn.symbolic.design import Design, require_design
from srwnn.verification.certificates.arb import Arb, arb_compile, interval
from srwnn.verification.proofs.bound_forms import (
    BoundAssumptions,
    argument_of,
    closed_forms,
    missing_argument,
)
from srwnn.verification.result import CheckResult, source_of

#: Default boxes per proving argument: errors of 3 rad and 3 rad/s; weight errors past the
#: bound's own radii.
DEFAULT_BOXES = {
    "sigma": ((-3.0, 3.0), (-3.0, 3.0), (0.0, 20.0), (0.0, 40.0)),
    "projection": ((-10.0, 10.0), (-10.0, 10.0)),
}


@dataclass(frozen=True)
class BoundCertificate:
    """Outcome of :func:`certify_ultimate_bound`.

    Attributes
    ----------
    modification : str
        The argument certified (``"sigma"`` or ``"projection"``).
    names : tuple of str
        The coordinates of the box.
    box : tuple
    certified : bool
        Whether ``B < 0`` was certified on every part of the box outside ``V3 <= b/c``.
    certified_fraction : float
        Volume fraction of the box where ``B < 0`` is certified.
    inside_fraction : float
        Volume fraction of the left-over boxes, all inside the ultimate-bound set (those
        are refined too, on half the budget, so that the fraction measures where
        ``B < 0`` really fails to be certified).
    n_boxes, n_evaluations : int
    counterexample : dict or None
        A point outside the set with ``B >= 0`` (exact value), if the certificate failed.
    rho : float
        The level ``b / c`` of the set.
    """

    modification: str
    names: tuple[str, ...]
    box: tuple[tuple[float, float], ...]
    certified: bool
    certified_fraction: float
    inside_fraction: float
    n_boxes: int
    n_evaluations: int
    counterexample: dict[str, float] | None
    rho: float

    def summary(self) -> str:
        """One line for ``srwnn verify``."""
        return (f"V3_dot < 0 certified on {self.certified_fraction:.1%} of the box "
                f"{dict(zip(self.names, self.box, strict=True))}; the rest "
                f"({self.inside_fraction:.1%}) lies inside "
                f"{'V3 <= b/c' if self.modification == 'sigma' else 'V2 <= b0/c'} = "
                f"{self.rho:.4g}"
                + ("" if self.certified else
                   f"; NOT certified outside the set (counterexample {self.counterexample})"))


def cauchy_schwarz_identity(n: int = 3) -> bool:
    """Lagrange's identity ``|a|^2 |b|^2 - (a.b)^2 = sum_{i<j} (a_i b_j - a_j b_i)^2``."""
    a = sp.symbols(f"a0:{n}", real=True)
    b = sp.symbols(f"b0:{n}", real=True)
    lhs = sum(x**2 for x in a) * sum(y**2 for y in b) - sum(x * y for x, y in zip(a, b,
                                                                                  strict=True))**2
    rhs = sum((a[i] * b[j] - a[j] * b[i])**2 for i in range(n) for j in range(i + 1, n))
    return sp.expand(lhs - rhs) == 0


def completing_square_identity() -> bool:
    """``beta t L - s/2 t^2 = beta^2 L^2/(2 s) - s/2 (t - beta L/s)^2`` (the t-maximum)."""
    beta, t, L, s = sp.symbols("beta t L s", positive=True)
    return sp.expand(beta * t * L - s / 2 * t**2
                     - (beta**2 * L**2 / (2 * s) - s / 2 * (t - beta * L / s)**2)) == 0


def bound_expression(design: Design, bounds: BoundAssumptions
                     ) -> tuple[sp.Expr, list[sp.Symbol], sp.Expr]:
    """``B`` of the module docstring, its coordinates and ``V3`` in them (exact rationals).

    Raises
    ------
    ValueError
        If the design's modification names no argument with a certificate here.
    """
    R = sp.Rational
    p, mod, arg = design.params, design.modification, argument_of(design)
    k1, k2, l1, l2, beta = (R(getattr(p, n)) for n in ("k1", "k2", "lambda1", "lambda2",
                                                       "beta"))
    P0, P1 = R(bounds.psi_d_max), R(bounds.psi_d_dot_max)
    E1, E2 = sp.Symbol("E1", real=True), sp.Symbol("E2", real=True)
    lam = [sp.Integer(1), sp.Abs(E1) + P0, sp.Abs(E2) + k1 * sp.Abs(E1) + P1]
    name = None if arg is None else arg.name
    if name == "sigma":
        a, u = sp.Symbol("a", nonnegative=True), sp.Symbol("u", nonnegative=True)
        M, Th, s1, s2 = (R(bounds.A_star_max), R(bounds.theta_star_max), R(mod.sigma1),
                         R(mod.sigma2))
        B = (-k1 * E1**2 - k2 * E2**2 + beta**2 * sum(x**2 for x in lam) / (2 * s2)
             + s1 / 2 * (M**2 - a**2) - s2 / 2 * (u**2 - Th**2))
        V3 = E1**2 / 2 + E2**2 / 2 + a**2 / (2 * l1) + u**2 / (2 * l2)
        return B, [E1, E2, a, u], V3
    if name == "projection":
        tm = R(mod.theta_u_max)
        B = -k1 * E1**2 - k2 * E2**2 + beta * tm * sum(lam)
        return B, [E1, E2], E1**2 / 2 + E2**2 / 2
    raise ValueError(f"modification must name the argument 'sigma' or 'projection' for a "
                     f"certificate, got {mod.name!r}"
                     + (f" ({missing_argument(design)})" if arg is None else ""))


def certify_ultimate_bound(design: Design,
                           box: Sequence[Sequence[float]] | None = None, *,
                           bounds: BoundAssumptions | None = None, rho: float | None = None,
                           max_depth: int = 24, max_evaluations: int = 20000
                           ) -> BoundCertificate:
    """Certify ``B < 0`` on ``box`` outside ``V3 <= rho`` (``rho = b / c`` proved).

    Parameters
    ----------
    design : Design
        Its modification names the argument "sigma" or "projection".
    box : sequence of (lo, hi), optional
        One pair per coordinate (:data:`DEFAULT_BOXES`).
    bounds : BoundAssumptions, optional
    rho : float, optional
        The level of the set; the proved ``b / c`` by default (a smaller one makes the
        certificate fail where B >= 0: its test).
    max_depth, max_evaluations : int
        Branch-and-bound limits; unfinished boxes count as not certified.
    """
    design = require_design(design)
    bounds = BoundAssumptions() if bounds is None else bounds
    B, syms, V3 = bound_expression(design, bounds)
    arg = argument_of(design).name
    box = tuple(tuple(map(float, p)) for p in (DEFAULT_BOXES[arg] if box is None else box))
    if len(box) != len(syms) or any(not (math.isfinite(lo) and math.isfinite(hi) and lo < hi)
                                    for lo, hi in box):
        raise ValueError(f"box must be {len(syms)} finite (lo, hi) pairs for "
                         f"{[str(s) for s in syms]}, got {box!r}")
    if rho is None:
        cf = closed_forms(design, bounds)
        if not (cf["c"] > 0 and math.isfinite(cf["b"])):
            raise ValueError(f"no proved ultimate bound for {design.modification.name!r}: "
                             f"c = {cf['c']!r}, b = {cf['b']!r}")
        rho = cf["b"] / cf["c"]
        if arg == "projection":  # the E-part: V2 <= b0 / min(K1, K2)
            rho = cf["b0"] / min(design.params.k1, design.params.k2)
    fB, fV = arb_compile(B, syms), arb_compile(V3, syms)
    widths = [hi - lo for lo, hi in box]
    total = math.prod(widths)

    def split(b: tuple, depth: int) -> list:
        i = max(range(len(b)), key=lambda k: (b[k][1] - b[k][0]) / widths[k])
        lo, hi = b[i]
        mid = 0.5 * (lo + hi)  # the halves share the float split point: an exact cover
        left, right = list(b), list(b)
        left[i], right[i] = (lo, mid), (mid, hi)
        return [(tuple(right), depth + 1), (tuple(left), depth + 1)]

    stack = [(box, 0)]
    vol_cert = vol_inside = 0.0
    outside: list = []
    inside: list = []
    n_eval = n_boxes = 0
    while stack:  # the claim: B < 0 on every box not inside the set
        b, depth = stack.pop()
        n_boxes += 1
        balls = [interval(lo, hi) for lo, hi in b]
        n_eval += 1
        if n_eval <= max_evaluations and bool(fB(balls) < 0):
            vol_cert += math.prod(hi - lo for lo, hi in b)
        elif bool(fV(balls) <= rho):
            inside.append((b, depth))
        elif depth >= max_depth or n_eval >= max_evaluations:
            outside.append(b)
        else:
            stack += split(b, depth)
    # the measure only: refine inside the set too, on its own budget, for the fraction where
    # B < 0 is certified (a box left here is inside the set, so it never fails the claim)
    budget = max_evaluations // 2
    while inside:
        b, depth = inside.pop()
        vol = math.prod(hi - lo for lo, hi in b)
        if budget > 0 and depth < max_depth:
            budget -= 1
            n_eval += 1
            if bool(fB([interval(lo, hi) for lo, hi in b]) < 0):
                vol_cert += vol
                continue
            inside += split(b, depth)
            continue
        vol_inside += vol
    ce = counterexample(B, V3, syms, outside, rho)
    return BoundCertificate(
        modification=arg, names=tuple(str(s) for s in syms), box=box,
        certified=not outside, certified_fraction=vol_cert / total,
        inside_fraction=vol_inside / total, n_boxes=n_boxes, n_evaluations=n_eval,
        counterexample=ce, rho=float(rho))


def counterexample(B: sp.Expr, V3: sp.Expr, syms: list, boxes: list, rho: float
                    ) -> dict[str, float] | None:
    """A point of the left-over boxes outside the set where ``B >= 0`` (decided on arb)."""
    fB, fV = arb_compile(B, syms), arb_compile(V3, syms)
    for b in boxes[:200]:
        for frac in (0.5, 0.0, 1.0, 0.25, 0.75):
            pt = [lo + frac * (hi - lo) for lo, hi in b]
            vals = [Arb(v) for v in pt]
            if bool(fB(vals) >= 0) and bool(fV(vals) > rho):
                return {**{str(s): v for s, v in zip(syms, pt, strict=True)},
                        "B": float(fB(vals).mid())}
    return None


def certificate_checks(design: Design, quick: bool = False) -> list[CheckResult]:
    """The certificate as a check for ``srwnn verify`` (the proving arguments only; ``[]``
    for any other modification)."""
    arg = argument_of(require_design(design))
    if arg is None or arg.name not in DEFAULT_BOXES:
        return []
    cert = certify_ultimate_bound(design, max_evaluations=4000 if quick else 20000)
    cs = cauchy_schwarz_identity() and completing_square_identity()
    return [CheckResult(
        name=f"ultimate bound: interval certificate ({design.modification.name})",
        passed=bool(cert.certified and cs), figure=cert.certified_fraction,
        detail=cert.summary() + ("" if cs else "; Cauchy-Schwarz step FAILED"),
        source=source_of(certify_ultimate_bound),
        data={"rho": cert.rho, "inside_fraction": cert.inside_fraction,
              "n_boxes": cert.n_boxes})]


__all__ = ["DEFAULT_BOXES", "BoundCertificate", "bound_expression", "cauchy_schwarz_identity",
           "certificate_checks", "certify_ultimate_bound", "completing_square_identity",
           "counterexample"]
