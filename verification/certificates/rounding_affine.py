"""A rounding bound of the generated C step that keeps correlations (issue 16, item 4).

The same instruction walk as :mod:`rounding` (the C is CasADi's SX algorithm, one statement
per instruction), with three changes that make it tighter:

1. **Values as affine forms** (:mod:`affine`): the enclosure ``V`` of each exact value keeps
   its correlation with the inputs, so ``x - x``, ``E2 / (|E2| + beta)`` or the wavelet's
   ``z exp(-z^2 / 2)`` are not bounded as if their operands were independent.
2. **Relative and absolute error, whichever is smaller**: each value carries ``Ea`` (absolute)
   and ``Er`` (relative: ``|computed - exact| <= Er |exact|``). Products, quotients, squares
   and ``exp`` propagate relative errors without the magnitudes (``(1 + Ra)(1 + Rb)(1 + u) -
   1``), which is what keeps long product chains (the wavelet products, ``w_j Phi_j``) tight;
   sums use the absolute ones (or the relative ones when no cancellation can occur).
3. **Sub-boxes**: the operating box is split along the inputs that the output is most
   sensitive to (``psi``, ``r`` and, for the SRWNN, each dilation ``d``) and the bound is the
   largest over the pieces.

The comparison ``a < b`` (the projection's mask) is exact where the computed operands cannot
cross, else its error is 1. The model of arithmetic (round to nearest, unit roundoff ``u``,
underflow ``eta``, libm within ``ULP_LIBM`` ulp) is :mod:`rounding`'s.
"""

from __future__ import annotations

import itertools
import math

import casadi as ca
import numpy as np

from srwnn.numeric.codegen.precision import UNIT_ROUNDOFF, check_precision
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.networks.wavelet import ParameterLayout
from srwnn.verification.certificates import affine as aa
from srwnn.verification.certificates.rounding_hints import range_hints
from srwnn.verification.certificates.rounding_model import (
    ETA,
    ULP_LIBM,
    OperatingBox,
    RoundingBoundError,
    step_function,
)
from srwnn.verification.certificates.weight_sets import srwnn_wavelets, wavelet_maxima

_INF = np.inf


def _mag(v: aa.Affine) -> np.ndarray:
    return np.maximum(np.abs(v.lo), np.abs(v.hi))


def _mini(v: aa.Affine) -> np.ndarray:
    lo, hi = v.lo, v.hi
    return np.where((lo > 0) | (hi < 0), np.minimum(np.abs(lo), np.abs(hi)), 0.0)


class _Node:
    __slots__ = ("V", "Ea", "Er")

    def __init__(self, V: aa.Affine, Ea: np.ndarray, Er: np.ndarray) -> None:
        self.V, self.Ea, self.Er = V, Ea, Er

    @property
    def eff(self) -> np.ndarray:
        with np.errstate(invalid="ignore"):
            rel = np.where(np.isfinite(self.Er), self.Er * _mag(self.V), _INF)
        return np.minimum(self.Ea, rel)


def _relmul(ra: np.ndarray, rb: np.ndarray, u: float) -> np.ndarray:
    with np.errstate(invalid="ignore", over="ignore"):
        return np.where(np.isfinite(ra) & np.isfinite(rb), (1 + ra) * (1 + rb) * (1 + u) - 1,
                        _INF) * aa.UP


def _step(op: str, a: _Node, b: _Node | None, u: float, eta: float,
          hint: tuple[float, float] | None = None) -> _Node:
    """One instruction: value, absolute and relative error (module docstring).

    ``hint``: a proved range of the exact value (the mother wavelet's, for the memory).
    """
    libm = ULP_LIBM * 2 * u
    ea = a.eff
    if op in ("add", "sub"):
        V = (aa.add if op == "add" else aa.sub)(a.V, b.V)
        eb = b.eff
        big = _mag(V) + ea + eb
        Ea = (ea + eb + u * big) * aa.UP
        sa, sb = np.sign(a.V.lo) * (a.V.lo * a.V.hi > 0), np.sign(b.V.lo) * (b.V.lo * b.V.hi > 0)
        same = (sa * sb > 0) if op == "add" else (sa * sb < 0)
        Er = np.where(same, np.maximum(a.Er, b.Er) * (1 + u) + u, _INF)
        return _Node(V, Ea, Er)
    if op == "mul":
        V = aa.mul(a.V, b.V)
        if hint is not None:
            V = aa.clip(V, *hint)
        eb = b.eff
        pv = _mag(V)
        # a b - A B = (a - A) b + A (b - B): whichever factor has the relative error, the
        # product's magnitude (not the factors') carries it
        with np.errstate(invalid="ignore"):
            plain = _mag(a.V) * eb + _mag(b.V) * ea + ea * eb
            via_b = ea * (_mag(b.V) + eb) + np.where(np.isfinite(b.Er), pv * b.Er, _INF)
            via_a = eb * (_mag(a.V) + ea) + np.where(np.isfinite(a.Er), pv * a.Er, _INF)
        e = np.minimum(plain, np.minimum(via_a, via_b))
        Ea = (e + u * (pv + e) + eta) * aa.UP
        return _Node(V, Ea, _relmul(a.Er, b.Er, u))
    if op in ("div", "inv"):
        num, den = (a, b) if op == "div" else (None, a)
        V = aa.div(num.V, den.V) if op == "div" else aa.inv(den.V)
        if hint is not None:
            V = aa.clip(V, *hint)
        ed = den.eff
        dmin = _mini(den.V) - ed
        if np.any(dmin <= 0):
            raise RoundingBoundError("a divisor's computed range can reach 0 over the box")
        en = num.eff if num is not None else 0.0
        Ea = ((en + _mag(V) * ed) / dmin + u * (_mag(V) + (en + _mag(V) * ed) / dmin)
              + eta) * aa.UP
        rn = num.Er if num is not None else np.zeros_like(den.Er)
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            Er = np.where(np.isfinite(rn) & (den.Er < 1),
                          (1 + rn) * (1 + u) / (1 - den.Er) - 1, _INF) * aa.UP
        return _Node(V, Ea, Er)
    if op == "sq":
        V = aa.sq(a.V)
        Ea = (ea * (2 * _mag(a.V) + ea) + u * (_mag(a.V) + ea) ** 2 + eta) * aa.UP
        return _Node(V, Ea, _relmul(a.Er, a.Er, u))
    if op == "neg":
        V = aa.neg(a.V)
        return _Node(aa.clip(V, *hint) if hint is not None else V, a.Ea, a.Er)
    if op == "fabs":
        return _Node(aa.fabs(a.V), a.Ea, a.Er)
    if op == "twice":
        return _Node(aa.scale(a.V, 2.0), 2 * a.Ea, a.Er)
    if op in ("fmin", "fmax"):
        V = (aa.fmin if op == "fmin" else aa.fmax)(a.V, b.V)
        eb = b.eff
        width = V.hi - V.lo + ea + eb
        Ea = np.minimum(np.maximum(ea, eb), width)
        d = aa.sub(a.V, b.V)
        first = (d.lo - ea - eb > 0) if op == "fmax" else (d.hi + ea + eb < 0)
        second = (d.hi + ea + eb < 0) if op == "fmax" else (d.lo - ea - eb > 0)
        Er = np.where(first, a.Er, np.where(second, b.Er, _INF))
        return _Node(V, Ea, Er)
    if op in ("lt", "le"):
        V = aa.less(a.V, b.V, strict=op == "lt")
        d = aa.sub(a.V, b.V)
        margin = ea + b.eff
        decided = (d.hi + margin < 0) | (d.lo - margin > 0)
        return _Node(V, np.where(decided, 0.0, 1.0), np.where(decided, 0.0, _INF))
    if op == "exp":
        V = aa.exp(a.V)
        with np.errstate(over="ignore"):
            Er = (np.expm1(ea) * (1 + libm) + libm) * aa.UP
        return _Node(V, _mag(V) * Er + eta, Er)
    if op in ("sin", "cos"):
        V = (aa.sin if op == "sin" else aa.cos)(a.V)
        return _Node(V, (ea + libm + eta) * aa.UP, np.full_like(ea, _INF))
    if op == "sqrt":
        V = aa.sqrt(a.V)
        lo = a.V.lo - ea
        if np.any(lo <= 0):
            raise RoundingBoundError("sqrt of a computed range reaching 0 over the box")
        Ea = (ea / (2 * np.sqrt(lo)) + u * (_mag(V) + ea / (2 * np.sqrt(lo)))) * aa.UP
        with np.errstate(invalid="ignore"):
            Er = np.where(np.isfinite(a.Er) & (a.Er < 1), np.sqrt(1 + a.Er) * (1 + u) - 1 + u,
                          _INF)
        return _Node(V, Ea, Er)
    raise RoundingBoundError(f"the affine rounding analysis has no rule for CasADi op {op!r}")


def _split_boxes(design: Design, box: OperatingBox, splits: int
                 ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Sub-boxes: ``splits`` pieces of psi and r, and of every dilation (SRWNN)."""
    bounds = box.bounds(design)
    axes: list[tuple[str, int]] = [("x", 0), ("x", 1)]
    if srwnn_wavelets(design) is not None:
        sl = ParameterLayout(2, srwnn_wavelets(design)).slices["d"]
        d_idx = list(range(sl.start, sl.stop))
        if len(d_idx) <= 4:
            axes += [("A", i) for i in d_idx]
    pieces = [np.linspace(0, 1, splits + 1)] * len(axes)
    combos = list(itertools.product(range(splits), repeat=len(axes)))
    out = {}
    for name, (lo, hi) in bounds.items():
        L = np.repeat(lo[None, :], len(combos), axis=0)
        H = np.repeat(hi[None, :], len(combos), axis=0)
        for j, (an, ai) in enumerate(axes):
            if an != name:
                continue
            f = pieces[j]
            idx = np.array([c[j] for c in combos])
            w = hi[ai] - lo[ai]
            L[:, ai], H[:, ai] = lo[ai] + w * f[idx], lo[ai] + w * f[idx + 1]
        out[name] = (L, H)
    return out


def affine_rounding_bound(design: Design | object = None, precision: str = "single",
                          box: OperatingBox | None = None, splits: int = 3,
                          f: ca.Function | None = None, trace: list | None = None
                          ) -> dict[str, list[float]]:
    """Bound ``|C step - exact step|`` per output entry over ``box`` (module docstring).

    Returns
    -------
    dict
        ``{output name: [bound per entry]}``; ``inf`` for an entry that depends on a value
        without a bound (a divisor whose computed range reaches 0, an op without a rule).
    """
    precision = check_precision(precision)
    design = require_design(design)
    box = OperatingBox() if box is None else box
    f = step_function(design) if f is None else f
    u, eta = UNIT_ROUNDOFF[precision], ETA[precision]
    sub = _split_boxes(design, box, splits)
    names = tuple(f.name_in())  # the step names its inputs (dmem_dA, aux only if present)
    n = next(iter(sub.values()))[0].shape[0]
    K = sum(sub[k][0].shape[1] for k in names)
    inputs, s = [], 0
    for k in names:
        L, H = sub[k]
        row = []
        for j in range(L.shape[1]):
            row.append(_Node(aa.from_box(L[:, j], H[:, j], K, s), np.zeros(n), np.zeros(n)))
            s += 1
        inputs.append(row)
    hints, chains = range_hints(design, f)
    sup = wavelet_maxima(512) if chains else {}
    work: dict[int, _Node] = {}
    out = {f.name_out(i): [0.0] * f.nnz_out(i) for i in range(f.n_out())}
    for j, op in enumerate(aa.instruction_ops(f)):
        o, i = f.instruction_output(j), f.instruction_input(j)
        if op == "input":
            work[o[0]] = inputs[i[0]][i[1]]
        elif op == "const":
            c = f.instruction_constant(j)
            fl = float(np.float32(c)) if precision == "single" else c
            if not math.isfinite(fl):
                raise RoundingBoundError(f"the constant {c!r} overflows {precision}")
            err = abs(c - fl)
            # a literal that rounds to 0 (the projection's 1e-300 floor in single) is 0
            work[o[0]] = _Node(aa.constant(fl, n, K), np.full(n, 0.0),
                               np.full(n, 0.0 if err == 0 else err / max(abs(fl), 1e-300)))
        elif op == "output":
            e = work[i[0]].eff
            up = float(np.max(np.where(np.isnan(e), _INF, e)))  # NaN: inf * 0, no bound
            out[f.name_out(o[0])][o[1]] = math.nextafter(up, math.inf)
        else:
            a = work[i[0]]
            b = work[i[1]] if op in aa.BINARY_OPS else None
            try:
                node = _step(op, a, b, u, eta, hints.get(j))
                if j in chains:
                    q, n_round = chains[j]
                    zn = work[i[q]]
                    node = _Node(node.V, np.minimum(node.Ea, wavelet_error(
                        zn, n_round, u, eta, sup)), node.Er)
                work[o[0]] = node
            except (RoundingBoundError, aa.AffineError):
                # no bound for this value (a divisor reaching 0): only outputs that use it
                # are left without a finite bound
                work[o[0]] = _Node(a.V, np.full(n, _INF), np.full(n, _INF))
            if trace is not None:
                trace.append((j, op, float(np.max(work[o[0]].eff))))
    return out


def wavelet_error(z: _Node, n_round: int, u: float, eta: float, sup: dict[str, float]
                   ) -> np.ndarray:
    """Error of ``z exp(g(z))`` (``g(z) = -z^2/2`` with ``n_round`` roundings) from the
    error of ``z`` and its own roundings, not from interval magnitudes:

    ``|dphi/dz| <= sup|phi'|`` (mean value); with ``z`` exact, the exponent is off by at most
    ``n_round u z^2``, so the product is off by ``n_round u |z|^3 e^(-z^2/2)`` plus ``(2
    ULP_LIBM + 1) u |phi|`` (libm, the product) and the underflow ``2 eta |z|`` (bounds of
    ``|z|^3 e^(-z^2/2)`` and ``|phi|`` by :func:`weight_sets.wavelet_maxima`'s bisection).
    """
    zmax = _mag(z.V) + z.eff
    big = n_round * u * zmax * zmax
    ok = big < 0.5  # expm1(x) <= x (1 + x) used below needs a small exponent error
    own = (n_round * u * sup["z3_phi"] * (1 + 2 * big) + (2 * ULP_LIBM + 1) * u * sup["phi"]
           * (1 + 4 * u) + 2 * eta * zmax)
    return np.where(ok, (sup["dphi"] * z.eff + own) * aa.UP, _INF)


def delta_rounding(design: Design, precision: str, ref: object, x_abs: tuple[float, float],
                   ws: object, phi_max: float) -> float:
    """The rounding bound of the C step's ``delta`` over the sampled certificate's box.

    ``inf`` when no finite bound is found (the certificate is then not proved).
    """
    box = OperatingBox(
        psi=max(x_abs[0], 1e-6), r=max(x_abs[1], 1e-6),
        ref=max(ref.P0, ref.P1, ref.P2, 1e-6), weight=max(ws.entries_max, 1.0),
        d_min=min(ws.d_min, 0.1), theta=max(ws.entries_max, 1e-6), mem=phi_max * 1.0001,
        theta_u=max(*ws.theta_u_max, 1e-6))
    return affine_rounding_bound(design, precision, box)["delta"][0]
