"""Vectorised affine arithmetic over CasADi SX instruction lists, rounded outward.

A value is carried as ``x = c + sum_k g_k eps_k + [-e, e]`` with shared noise symbols
``eps_k`` in [-1, 1] (the inputs' uncertainty, kept correlated through the whole graph) and a
private error radius ``e`` (linearisation and rounding errors of this value). ``N`` such forms
are held at once (``c`` of shape ``(N,)``, ``g`` ``(N, K)``, ``e`` ``(N,)``), so one walk of an
SX Function's instruction list bounds it over ``N`` boxes (Stolfi and de Figueiredo,
*Self-Validated Numerical Methods and Applications*, 1997; the min-range approximations of
their chapter 3).

Why not python-flint here: arb balls are scalars, and the sampled certificate needs the same
graph over 10^4 - 10^5 cells; arb also has no shared noise symbols (the correlation this module
exists for). Soundness of the float arithmetic: every operation's new centre and coefficients
are computed in IEEE double (round to nearest, error at most ``2^-53`` relative each); the
error radius absorbs ``ROUND`` times the magnitude of every new coefficient, and ``e`` itself
is rounded up by the factor ``UP``. The transcendental functions come from NumPy's libm, within
a few ulp; ``LIBM`` (``2^-44`` relative, about 500 ulp) covers them with a wide margin. That is
an assumption about the library (as in :mod:`rounding`), not a proof of it.

Every op the controller graphs use has a rule; any other op raises
:class:`AffineError`: the analysis refuses what it cannot bound.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from srwnn.symbolic.errors import SrwnnError

#: Relative allowance for the rounding of each new centre and coefficient (4 units of 2^-53).
ROUND = 2.0 ** -51
#: Upward factor applied to every error radius (its own sums and products round too).
UP = 1.0 + 2.0 ** -48
#: Absolute floor added to every error radius (underflow of tiny products).
TINY = 2.0 ** -1000
#: Relative allowance for NumPy's exp, sin, cos, sqrt (module docstring).
LIBM = 2.0 ** -44
_OPS = {getattr(ca, k): k[3:].lower() for k in dir(ca) if k.startswith("OP_")}
BINARY_OPS = {"add", "sub", "mul", "div", "fmin", "fmax", "lt", "le", "pow", "atan2", "eq", "ne",
           "and", "or", "copysign", "if_else_zero"}


class AffineError(SrwnnError):
    """An op without an affine rule, or a division by a form whose range holds 0."""


@dataclass
class Affine:
    """``N`` affine forms over ``K`` shared noise symbols (module docstring)."""

    c: np.ndarray
    g: np.ndarray
    e: np.ndarray
    ilo: np.ndarray | None = None
    ihi: np.ndarray | None = None
    _rad: np.ndarray | None = field(default=None, repr=False, compare=False)

    @property
    def rad(self) -> np.ndarray:
        """Radius of each form: ``sum |g_k| + e`` (rounded up; computed once, the forms are
        not changed after they are made)."""
        if self._rad is None:
            self._rad = (np.abs(self.g).sum(axis=1) + self.e) * UP
        return self._rad

    @property
    def lo(self) -> np.ndarray:
        """Lower end of the range: the affine one, intersected with the interval one."""
        lo = self.c - self.rad - TINY
        return lo if self.ilo is None else np.maximum(lo, self.ilo)

    @property
    def hi(self) -> np.ndarray:
        """Upper end of the range (affine, intersected with the interval one)."""
        hi = self.c + self.rad + TINY
        return hi if self.ihi is None else np.minimum(hi, self.ihi)

    def __getitem__(self, idx: object) -> Affine:
        return Affine(self.c[idx], self.g[idx], self.e[idx],
                      None if self.ilo is None else self.ilo[idx],
                      None if self.ihi is None else self.ihi[idx])


def _iv(form: Affine, lo: np.ndarray, hi: np.ndarray, rel: float = 2.0 ** -50) -> Affine:
    """``form`` with the interval enclosure ``[lo, hi]`` (rounded outward) attached.

    The reduced product of affine and interval arithmetic: the affine form keeps the
    correlations, the interval keeps what it loses (the sign of a square, say).
    """
    with np.errstate(invalid="ignore"):
        lo = np.where(np.isnan(lo), -np.inf, lo - np.abs(lo) * rel - TINY)
        hi = np.where(np.isnan(hi), np.inf, hi + np.abs(hi) * rel + TINY)
        rad = form.rad
        # where the interval is less than half the affine range (a clipped value, say), the
        # interval's centre and radius replace the form: tighter downstream, uncorrelated
        collapse = np.isfinite(lo) & np.isfinite(hi) & (hi - lo < rad)
    if collapse.any():
        c, g, e = form.c.copy(), form.g.copy(), form.e.copy()
        mid = (lo + hi) / 2
        c[collapse] = mid[collapse]
        g[collapse] = 0.0
        e[collapse] = (np.maximum(hi - mid, mid - lo)[collapse] * UP + TINY)
        form = Affine(c, g, e)
    form.ilo, form.ihi = lo, hi
    return form


def clip(a: Affine, lo: float, hi: float) -> Affine:
    """``a`` intersected with a proved range ``[lo, hi]`` of its value."""
    return _iv(Affine(a.c, a.g, a.e), np.maximum(a.lo, lo), np.minimum(a.hi, hi), 0.0)


def constant(value: float | np.ndarray, n: int, k: int) -> Affine:
    """The exact constant ``value`` as ``n`` forms over ``k`` symbols."""
    c = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()
    return Affine(c, np.zeros((n, k)), np.zeros(n))


def from_box(lo: np.ndarray, hi: np.ndarray, k: int, symbol: int | None) -> Affine:
    """``[lo, hi]`` per form: on noise symbol ``symbol`` (shared), or private if ``None``."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    c = (lo + hi) / 2
    r = np.maximum(hi - c, c - lo) * UP
    g = np.zeros((c.size, k))
    if symbol is None:
        return Affine(c, g, r + TINY)
    g[:, symbol] = r
    return Affine(c, g, np.full(c.size, TINY))


def _fresh(c: np.ndarray, g: np.ndarray, e: np.ndarray) -> Affine:
    """A new form with the rounding of ``c`` and ``g`` absorbed into its error radius."""
    e = (e + ROUND * (np.abs(c) + np.abs(g).sum(axis=1))) * UP + TINY
    return Affine(c, g, e)


def add(a: Affine, b: Affine) -> Affine:
    """``a + b``."""
    return _iv(_fresh(a.c + b.c, a.g + b.g, a.e + b.e), a.lo + b.lo, a.hi + b.hi)


def sub(a: Affine, b: Affine) -> Affine:
    """``a - b``."""
    return _iv(_fresh(a.c - b.c, a.g - b.g, a.e + b.e), a.lo - b.hi, a.hi - b.lo)


def scale(a: Affine, s: float | np.ndarray) -> Affine:
    """``s a`` for a number (or one number per form) ``s``."""
    s = np.asarray(s, dtype=float)
    out = _fresh(a.c * s, a.g * s[..., None] if s.ndim else a.g * s, a.e * np.abs(s))
    p, q = a.lo * s, a.hi * s
    return _iv(out, np.minimum(p, q), np.maximum(p, q))


def shift(a: Affine, s: float | np.ndarray) -> Affine:
    """``a + s`` for a number (or one per form) ``s``."""
    return _fresh(a.c + s, a.g, a.e)


def widen(a: Affine, r: np.ndarray | float) -> Affine:
    """``a + [-r, r]`` (a private, uncorrelated addition)."""
    r = np.abs(r)
    return _iv(Affine(a.c, a.g, (a.e + r) * UP + TINY), a.lo - r, a.hi + r)


def on_symbol(a: Affine, symbol: int, r: np.ndarray | float) -> Affine:
    """``a + r eps_symbol``: a new uncertainty on a fresh shared symbol (its column of ``g``
    must be unused so far); unlike :func:`widen` it stays correlated downstream."""
    g = a.g.copy()
    g[:, symbol] += np.abs(r) * UP
    r = np.abs(r)
    return _iv(Affine(a.c, g, a.e), a.lo - r, a.hi + r)


def mul(a: Affine, b: Affine) -> Affine:
    """``a b``: the bilinear part exactly, the product of the deviations as error."""
    ra, rb = a.rad, b.rad
    c = a.c * b.c
    g = a.c[:, None] * b.g + b.c[:, None] * a.g
    # (ca + La)(cb + Lb) = ca cb + ca Lb + cb La + La Lb, |La Lb| <= ra rb; the private
    # errors are inside ra and rb, and their products with the centres are added here.
    e = np.abs(a.c) * b.e + np.abs(b.c) * a.e + ra * rb
    p = [a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi]
    return _iv(_fresh(c, g, e), np.minimum.reduce(p), np.maximum.reduce(p))


def sq(a: Affine) -> Affine:
    """``a^2``: ``(c + L)^2 = c^2 + 2 c L + L^2`` with ``L^2`` in ``[0, rad^2]``."""
    r = a.rad
    half = r * r / 2
    lo, hi = a.lo, a.hi
    m = np.maximum(np.abs(lo), np.abs(hi))
    low = np.where((lo > 0) | (hi < 0), np.minimum(np.abs(lo), np.abs(hi)), 0.0)
    return _iv(_fresh(a.c * a.c + half, 2 * a.c[:, None] * a.g, 2 * np.abs(a.c) * a.e + half),
               low * low, m * m)


def _affine_of(a: Affine, alpha: np.ndarray, zeta: np.ndarray, delta: np.ndarray) -> Affine:
    """``alpha a + zeta + [-delta, delta]`` (the min-range approximation of a unary op)."""
    c = alpha * a.c + zeta
    g = alpha[:, None] * a.g
    return _fresh(c, g, np.abs(alpha) * a.e + np.abs(delta))


def _libm(*vals: np.ndarray) -> np.ndarray:
    return LIBM * sum(np.abs(v) for v in vals)


def exp(a: Affine) -> Affine:
    """``exp(a)``: convex increasing; slope at the lower end (min-range)."""
    lo, hi = a.lo, a.hi
    elo, ehi = np.exp(lo), np.exp(hi)
    alpha = elo
    r_lo, r_hi = elo - alpha * lo, ehi - alpha * hi  # exp(x) - alpha x is increasing
    zeta, delta = (r_lo + r_hi) / 2, (r_hi - r_lo) / 2
    out = _affine_of(a, alpha, zeta, delta + _libm(elo, ehi) + ROUND * (np.abs(alpha * lo)
                                                                       + np.abs(alpha * hi)))
    return _iv(out, elo, ehi, LIBM)


def inv(a: Affine) -> Affine:
    """``1 / a`` for a form whose range excludes 0 (min-range approximation)."""
    lo, hi = a.lo, a.hi
    if np.any((lo <= 0) & (hi >= 0)):
        raise AffineError("a divisor's range contains 0")
    neg = hi < 0
    # on [l, h] > 0: 1/x + x/h^2 decreases from 1/l + l/h^2 to 2/h (alpha = -1/h^2)
    l_, h_ = np.where(neg, -hi, lo), np.where(neg, -lo, hi)
    alpha = -1 / (h_ * h_)
    top, bot = 1 / l_ + l_ / (h_ * h_), 2 / h_
    zeta, delta = (top + bot) / 2, (top - bot) / 2 + ROUND * (np.abs(top) + np.abs(bot))
    zeta = np.where(neg, -zeta, zeta)
    return _iv(_affine_of(a, alpha, zeta, delta), 1 / hi, 1 / lo)


def div(a: Affine, b: Affine) -> Affine:
    """``a / b`` as ``a (1 / b)``."""
    return mul(a, inv(b))


def fabs(a: Affine) -> Affine:
    """``|a|``: exact where the sign is known, else the chord through the end points."""
    lo, hi = a.lo, a.hi
    pos, neg = lo >= 0, hi <= 0
    mixed = ~(pos | neg)
    w = np.where(mixed, hi - lo, 1.0)
    alpha = np.where(pos, 1.0, np.where(neg, -1.0, (hi + lo) / w))
    # on a mixed range, |x| - alpha x lies in [0, -2 hi lo / (hi - lo)]
    top = np.where(mixed, -2 * hi * lo / w, 0.0)
    zeta = top / 2
    m = np.maximum(np.abs(lo), np.abs(hi))
    low = np.where(mixed, 0.0, np.minimum(np.abs(lo), np.abs(hi)))
    return _iv(_affine_of(a, alpha, zeta, top / 2 + ROUND * np.abs(top)), low, m)


def fmax(a: Affine, b: Affine) -> Affine:
    """``max(a, b) = (a + b + |a - b|) / 2`` (an identity; decided ranges pick one side)."""
    d = sub(a, b)
    out = scale(add(add(a, b), fabs(d)), 0.5)
    out = _iv(out, np.maximum(a.lo, b.lo), np.maximum(a.hi, b.hi))
    return _pick(out, a, b, d.lo >= 0, d.hi <= 0)


def fmin(a: Affine, b: Affine) -> Affine:
    """``min(a, b) = (a + b - |a - b|) / 2``."""
    d = sub(a, b)
    out = scale(sub(add(a, b), fabs(d)), 0.5)
    out = _iv(out, np.minimum(a.lo, b.lo), np.minimum(a.hi, b.hi))
    return _pick(out, b, a, d.lo >= 0, d.hi <= 0)


def _pick(out: Affine, first: Affine, second: Affine, take_first: np.ndarray,
          take_second: np.ndarray) -> Affine:
    c, g, e = out.c.copy(), out.g.copy(), out.e.copy()
    lo, hi = out.lo.copy(), out.hi.copy()
    for mask, src in ((take_first, first), (take_second, second)):
        c[mask], g[mask], e[mask] = src.c[mask], src.g[mask], src.e[mask]
        lo[mask], hi[mask] = src.lo[mask], src.hi[mask]
    return Affine(c, g, e, lo, hi)


def less(a: Affine, b: Affine, strict: bool = True) -> Affine:
    """``a < b`` (or ``<=``) as 0/1; ``[0, 1]`` where undecided."""
    d = sub(a, b)
    yes = d.hi < 0 if strict else d.hi <= 0
    no = d.lo >= 0 if strict else d.lo > 0
    n, k = d.c.size, d.g.shape[1]
    c = np.where(yes, 1.0, np.where(no, 0.0, 0.5))
    return Affine(c, np.zeros((n, k)), np.where(yes | no, 0.0, 0.5))


def _taylor1(a: Affine, f0: np.ndarray, f1: np.ndarray, f2_bound: np.ndarray | float
             ) -> Affine:
    """``f(c) + f'(c) (x - c) + [-M r^2 / 2, M r^2 / 2]`` with ``|f''| <= M`` on the range."""
    r = a.rad
    alpha = f1
    zeta = f0 - f1 * a.c
    return _affine_of(a, alpha, zeta, f2_bound * r * r / 2 + _libm(f0, f1 * a.c))


def sin(a: Affine) -> Affine:
    """``sin(a)`` (``|sin''| <= 1``), within [-1, 1]."""
    one = np.ones_like(a.c)
    return _iv(_taylor1(a, np.sin(a.c), np.cos(a.c), 1.0), -one, one)


def cos(a: Affine) -> Affine:
    """``cos(a)`` (``|cos''| <= 1``), within [-1, 1]."""
    one = np.ones_like(a.c)
    return _iv(_taylor1(a, np.cos(a.c), -np.sin(a.c), 1.0), -one, one)


def sqrt(a: Affine) -> Affine:
    """``sqrt(a)`` for a range in ``[0, inf)``: concave; chord slope (min-range)."""
    lo, hi = a.lo, a.hi
    if np.any(lo < 0):
        raise AffineError("sqrt of a range reaching below 0")
    slo, shi = np.sqrt(lo), np.sqrt(hi)
    w = np.where(hi > lo, hi - lo, 1.0)
    alpha = np.where(hi > lo, (shi - slo) / w, 0.0)
    # sqrt(x) - alpha x on [lo, hi]: equal at both ends, maximal at x = 1 / (4 alpha^2)
    end = slo - alpha * lo
    peak = np.where(alpha > 0, 1 / (4 * np.where(alpha > 0, alpha, 1.0)), end)
    zeta, delta = (end + peak) / 2, np.abs(peak - end) / 2
    return _iv(_affine_of(a, alpha, zeta, delta + _libm(slo, shi, end)), slo, shi, LIBM)


def sign(a: Affine) -> Affine:
    """``sign(a)``: -1, 0 or 1 where decided, else ``[-1, 1]``."""
    lo, hi = a.lo, a.hi
    n, k = a.c.size, a.g.shape[1]
    pos, neg_, zero = lo > 0, hi < 0, (lo == 0) & (hi == 0)
    c = np.where(pos, 1.0, np.where(neg_, -1.0, 0.0))
    e = np.where(pos | neg_ | zero, 0.0, 1.0)
    return Affine(c, np.zeros((n, k)), e)


def neg(a: Affine) -> Affine:
    """``-a`` (exact)."""
    return Affine(-a.c, -a.g, a.e, None if a.ihi is None else -a.ihi,
                  None if a.ilo is None else -a.ilo)


_UNARY = {"neg": neg, "twice": lambda a: scale(a, 2.0),
          "sq": sq, "exp": exp, "inv": inv, "fabs": fabs, "sin": sin, "cos": cos,
          "sqrt": sqrt, "sign": sign}


def instruction_ops(f: ca.Function) -> list[str]:
    """The op name of each instruction of SX Function ``f``."""
    return [_OPS.get(f.instruction_id(k), "?") for k in range(f.n_instructions())]


def evaluate(f: ca.Function, inputs: list[list[Affine]]) -> list[list[Affine]]:
    """Every output entry of SX Function ``f`` as affine forms.

    Parameters
    ----------
    f : casadi.Function
        An SX Function (the instruction list is walked in order).
    inputs : list of list of Affine
        One list per input of ``f``, one :class:`Affine` (``N`` forms) per entry.

    Returns
    -------
    list of list of Affine
        One list per output of ``f``, one entry per non-zero.

    Raises
    ------
    AffineError
        An op without a rule, or a division by a range holding 0.
    """
    n, k = inputs[0][0].c.size, inputs[0][0].g.shape[1]
    work: dict[int, Affine] = {}
    out: list[list[Affine | None]] = [[None] * f.nnz_out(i) for i in range(f.n_out())]
    for j, op in enumerate(instruction_ops(f)):
        o, i = f.instruction_output(j), f.instruction_input(j)
        if op == "input":
            work[o[0]] = inputs[i[0]][i[1]]
        elif op == "const":
            work[o[0]] = constant(f.instruction_constant(j), n, k)
        elif op == "output":
            out[o[0]][o[1]] = work[i[0]]
        elif op in ("add", "sub", "mul", "div", "fmin", "fmax"):
            fn = {"add": add, "sub": sub, "mul": mul, "div": div, "fmin": fmin,
                  "fmax": fmax}[op]
            work[o[0]] = fn(work[i[0]], work[i[1]])
        elif op in ("lt", "le"):
            work[o[0]] = less(work[i[0]], work[i[1]], strict=op == "lt")
        elif op in _UNARY:
            work[o[0]] = _UNARY[op](work[i[0]])
        else:
            raise AffineError(f"affine arithmetic has no rule for CasADi op {op!r}")
    zero = constant(0.0, n, k)
    return [[v if v is not None else zero for v in row] for row in out]
