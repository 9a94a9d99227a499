"""A rigorous bound of the rounding error of the generated C step, by forward error analysis.

The C that :mod:`srwnn.numeric.codegen.sources` writes is CasADi's SX algorithm of the step, one C
statement per instruction, in that order (no fast-math; ``-ffp-contract=off``). This module
walks the same instruction list and, for every work variable, carries

* ``V``: an enclosure (python-flint ``arb`` ball) of the *exact* value over the operating
  box :class:`OperatingBox`, and
* ``E``: an upper bound of ``|computed - exact|``, the floating-point value the C holds minus
  the exact real value of the same expression at the same (exactly representable) inputs.

Per instruction ``v = op(a, b)``, with ``W = V +- E`` the set the computed operands lie in,
the standard model of IEEE arithmetic (round to nearest, unit roundoff ``u``; ``2^-24`` in
single, ``2^-53`` in double), and an underflow allowance ``eta = 2^-149`` (single) /
``2^-1074`` (double) on every op that can round into the subnormal range:

==================  =========================================================================
op                  E(v)
==================  =========================================================================
input               0 (the inputs are numbers of the C's type; rounding the caller's data to
                    it is the caller's quantisation, outside this bound)
constant c          ``|c - fl(c)|`` (the literal in the C is ``fl(c)``, exactly)
a +- b              ``Ea + Eb + u |Wa +- Wb| ``
a * b               ``|Va| Eb + |Vb| Ea + Ea Eb + u |Wa Wb| + eta``
a / b               ``(Ea + |Va / Vb| Eb) / |Wb| + u |Wa / Wb| + eta`` (needs 0 outside Wb)
a^2                 ``Ea (2 |Va| + Ea) + u |Wa|^2 + eta``
-a, |a|, 2a         ``Ea``, ``Ea``, ``2 Ea`` (exact operations)
fmin, fmax          ``min(max(Ea, Eb), width of op(Wa, Wb))`` (exact; 1-Lipschitz)
exp a               ``exp(sup Wa) Ea + ULP_LIBM * 2u |exp Wa| + eta``
sin a, cos a        ``Ea + ULP_LIBM * 2u + eta`` (|derivative| <= 1, |value| <= 1)
sqrt a              ``Ea / (2 sqrt(inf Wa)) + u |sqrt Wa|`` (correctly rounded)
1 / a               as ``1 / a`` above with ``a = 1, Ea = 0``
sign a              0 if ``Wa`` excludes 0, else 2 (the jump)
==================  =========================================================================

``ULP_LIBM = 1``: glibc documents ``expf``/``sinf``/``cosf`` (x86-64) within 1 ulp and
newlib's float functions (fdlibm's) claim less than 1 ulp. Measured on 10^5 arguments in
[-20, 0] against ``(float)exp((double)x)`` (and sin, cos): glibc 2.36 differs on 55 (expf),
1361 (sinf), 1302 (cosf) of them, newlib 4.3 (Debian's arm-none-eabi, under QEMU) on about
9800, 9900, 9100, every difference 1 ulp. One ulp of ``y`` is at most ``2u|y|`` for a
normal ``y``. The allowance is the documented accuracy of the library, not a proof of it.
Any
other op raises: the analysis refuses what it cannot bound. The bound is sound but not tight:
interval enclosures ignore the correlation of operands (the dependency problem).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
from flint import arb

from srwnn.numeric.codegen.precision import UNIT_ROUNDOFF, check_precision
from srwnn.symbolic.design import Design, require_design
from srwnn.verification.certificates.rounding_affine import affine_rounding_bound
from srwnn.verification.certificates.rounding_model import (  # noqa: F401 (public names)
    ETA,
    STEP_INPUTS,
    ULP_LIBM,
    OperatingBox,
    RoundingBoundError,
    step_function,
)

_OPS = {getattr(ca, k): k[3:].lower() for k in dir(ca) if k.startswith("OP_")}


def _ball(lo: float, hi: float) -> arb:
    return arb.union(arb(float(lo)), arb(float(hi)))


def _ends(v: arb) -> tuple[arb, arb]:
    return v.lower(), v.upper()


def _contains_zero(v: arb) -> bool:
    lo, hi = _ends(v)
    return not (lo > 0 or hi < 0)


def _widen(v: arb, e: arb) -> arb:
    return v + arb(0, e.abs_upper())


def _abs_hull(v: arb) -> arb:
    lo, hi = _ends(v)
    if _contains_zero(v):
        return arb.union(arb(0), v.abs_upper())
    return arb.union(abs(lo), abs(hi))


def _sq_hull(v: arb) -> arb:
    # arb squares a ball as mid^2 +- (...), which reaches below 0 for a ball holding 0.
    if _contains_zero(v):
        return arb.union(arb(0), v.abs_upper() ** 2)
    lo, hi = _ends(v)
    return arb.union(lo * lo, hi * hi)


def _minmax(a: arb, b: arb, op: str) -> arb:
    (la, ua), (lb, ub) = _ends(a), _ends(b)

    def choose(p: arb, q: arb) -> arb:
        # Undecided comparisons of balls: the union holds either choice.
        if p < q:
            return p if op == "fmin" else q
        if q < p:
            return q if op == "fmin" else p
        return arb.union(p, q)

    return arb.union(choose(la, lb), choose(ua, ub))


@dataclass(frozen=True)
class RoundingBound:
    """The bound per output entry of the step, with what it assumed.

    Attributes
    ----------
    precision : str
    unit_roundoff : float
    outputs : dict
        ``{output name: [bound per entry]}`` (floats, rounded up).
    flops : dict
        Floating-point operations per step by op, counted from the instruction list.
    box : OperatingBox
    """

    precision: str
    unit_roundoff: float
    outputs: dict[str, list[float]]
    flops: dict[str, int]
    box: OperatingBox
    method: str = "affine"

    def to_dict(self) -> dict[str, object]:
        """Strict-JSON form (what the manifest records); an entry without a bound is null."""
        def fin(v: float) -> float | None:
            return v if math.isfinite(v) else None

        return {"precision": self.precision, "unit_roundoff": self.unit_roundoff,
                "ulp_libm": ULP_LIBM, "method": METHODS[self.method],
                "box": dict(self.box.__dict__),
                "outputs": {k: [fin(x) for x in v] for k, v in self.outputs.items()},
                "max_per_output": {k: fin(max(v, default=0.0))
                                   for k, v in self.outputs.items()},
                "flops": self.flops}


#: What each analysis is (the manifest's ``method``).
METHODS = {
    "interval": "forward error analysis on the SX instruction list with python-flint arb "
                "intervals (verification/certificates/rounding.py)",
    "affine": "forward error analysis on the SX instruction list with affine forms, "
              "relative and absolute errors and proved ranges "
              "(verification/certificates/rounding_affine.py)",
}


#: Ops that do floating-point arithmetic on the target (moves, inputs, outputs, constants
#: and the exact sign flips are not counted).
_FLOPS = {"add", "sub", "mul", "div", "sq", "twice", "exp", "sin", "cos", "sqrt", "inv",
          "fmin", "fmax", "fabs", "tanh", "log", "pow", "sign"}


_BINARY = {"add", "sub", "mul", "div", "fmin", "fmax", "pow", "atan2"}


def count_flops(f: ca.Function) -> dict[str, int]:
    """Floating-point operations of one call of SX Function ``f``, by op, and ``"total"``."""
    counts: dict[str, int] = {}
    for k in range(f.n_instructions()):
        op = _OPS.get(f.instruction_id(k), "?")
        if op in _FLOPS:
            counts[op] = counts.get(op, 0) + 1
    counts["total"] = sum(counts.values())
    return counts


def _op(op: str, a: tuple[arb, arb], b: tuple[arb, arb] | None, u: arb, eta: arb
        ) -> tuple[arb, arb]:
    """``(V, E)`` of one instruction (table of the module docstring)."""
    va, ea = a
    wa = _widen(va, ea)
    vb, eb = b if b is not None else (arb(0), arb(0))
    wb = _widen(vb, eb)
    if op in ("add", "sub"):
        v = va + vb if op == "add" else va - vb
        w = wa + wb if op == "add" else wa - wb
        return v, ea + eb + u * w.abs_upper()
    if op == "mul":
        return va * vb, (va.abs_upper() * eb + vb.abs_upper() * ea + ea * eb
                         + u * (wa * wb).abs_upper() + eta)
    if op in ("div", "inv"):
        if op == "inv":
            va, ea, wa, vb, eb, wb = arb(1), arb(0), arb(1), va, ea, wa
        if _contains_zero(wb):
            raise RoundingBoundError("a divisor's enclosure contains 0 over the box")
        q = va / vb
        return q, ((ea + q.abs_upper() * eb) / wb.abs_lower()
                   + u * (wa / wb).abs_upper() + eta)
    if op == "sq":
        return _sq_hull(va), (ea * (2 * va.abs_upper() + ea)
                                    + u * wa.abs_upper() ** 2 + eta)
    if op == "neg":
        return -va, ea
    if op == "fabs":
        return _abs_hull(va), ea
    if op == "twice":
        return 2 * va, 2 * ea
    if op in ("fmin", "fmax"):
        # Exact ops, 1-Lipschitz; and both the exact and the computed result lie in
        # op(Wa, Wb), so its width caps the error too.
        hull = _minmax(wa, wb, op)
        width = hull.upper() - hull.lower()
        return _minmax(va, vb, op), arb.union(ea, eb).abs_upper().min(width.abs_upper())
    libm = ULP_LIBM * 2 * u
    if op == "exp":
        ew = wa.upper().exp()
        # exp is monotone: the enclosure from the end points (a ball's own exp would lose
        # the sign information of a wide argument such as -x^2/2).
        return arb.union(va.lower().exp(), va.upper().exp()), ew * ea + libm * ew + eta
    if op in ("sin", "cos"):
        return (va.sin() if op == "sin" else va.cos()), ea + libm + eta
    if op == "sqrt":
        if not wa.lower() > 0:
            raise RoundingBoundError("sqrt of an enclosure reaching 0 over the box")
        return va.sqrt(), ea / (2 * wa.lower().sqrt()) + u * wa.sqrt().abs_upper()
    if op == "sign":
        v = arb.union(arb(-1), arb(1)) if _contains_zero(va) else va / va.abs_upper()
        return v, arb(0) if not _contains_zero(wa) else arb(2)
    raise RoundingBoundError(f"the rounding analysis has no rule for CasADi op {op!r}")


def rounding_bound(design: Design, precision: str = "single",
                   box: OperatingBox | None = None, method: str = "affine") -> RoundingBound:
    """Bound ``|C step - exact step|`` per output entry over the operating box.

    Parameters
    ----------
    design : Design
    precision : {"single", "double"}
        The arithmetic of the C.
    box : OperatingBox, optional
    method : {"affine", "interval"}
        ``"affine"`` (default): :func:`srwnn.verification.certificates.rounding_affine.
        affine_rounding_bound` (it keeps correlations; an output without a bound, such as
        the float projection update at A_hat = 0, is ``inf``); ``"interval"``: the arb
        interval analysis of this module.

    Returns
    -------
    RoundingBound

    Raises
    ------
    RoundingBoundError
        An op without a rule, or (interval, or the command delta in either) an enclosure
        that makes the bound infinite.
    """
    precision = check_precision(precision)
    design = require_design(design)
    box = OperatingBox() if box is None else box
    if method not in METHODS:
        raise ValueError(f"method must be one of {tuple(METHODS)}, got {method!r}")
    f = step_function(design)
    if method == "affine":
        outs = affine_rounding_bound(design, precision, box, f=f)
        if not all(math.isfinite(v) for v in outs["delta"]):
            raise RoundingBoundError("no finite bound for the command delta over the box")
        return RoundingBound(precision, UNIT_ROUNDOFF[precision], outs, count_flops(f), box,
                             "affine")
    u, eta = arb(UNIT_ROUNDOFF[precision]), arb(ETA[precision])
    bounds = box.bounds(design)
    inputs = [bounds[name] for name in f.name_in()]
    work: dict[int, tuple[arb, arb]] = {}
    out = {f.name_out(i): [0.0] * f.nnz_out(i) for i in range(f.n_out())}
    for k in range(f.n_instructions()):
        op = _OPS.get(f.instruction_id(k), "?")
        o, i = f.instruction_output(k), f.instruction_input(k)
        if op == "input":
            lo, hi = inputs[i[0]]
            work[o[0]] = (_ball(lo[i[1]], hi[i[1]]), arb(0))
        elif op == "const":
            c = f.instruction_constant(k)
            fl = float(np.float32(c)) if precision == "single" else c
            if not math.isfinite(fl):
                raise RoundingBoundError(f"the constant {c!r} overflows {precision}")
            work[o[0]] = (arb(c), abs(arb(c) - arb(fl)))
        elif op == "output":
            e = work[i[0]][1]
            up = float(e.abs_upper())
            if not math.isfinite(up):
                raise RoundingBoundError(f"no finite bound for {f.name_out(o[0])}[{o[1]}]")
            out[f.name_out(o[0])][o[1]] = math.nextafter(up, math.inf)
        else:
            b = work[i[1]] if op in _BINARY else None
            work[o[0]] = _op(op, work[i[0]], b, u, eta)
    return RoundingBound(precision, UNIT_ROUNDOFF[precision], out, count_flops(f), box,
                         "interval")


def measured_error(design: Design, precision: str = "single", n: int = 10_000,
                   *, seed: int = 0, box: OperatingBox | None = None,
                   inputs: dict[str, np.ndarray] | None = None,
                   ctrl: object | None = None) -> dict[str, list[float]]:
    """Max ``|C step - CasADi VM (double)|`` per output entry over ``n`` points of the box.

    The points (``box.sample``, or ``inputs``: ``{name: n x size}``) are first rounded to the
    C's type, so both sides evaluate the same numbers; the VM then runs them in double.

    Returns
    -------
    dict
        ``{output name: [max error per entry]}``.
    """
    from srwnn.numeric.codegen.load import build_controller

    design = require_design(design)
    box = OperatingBox() if box is None else box
    pts = box.sample(design, n, np.random.default_rng(seed)) if inputs is None else inputs
    dt = np.float32 if check_precision(precision) == "single" else np.float64
    pts = {k: np.asarray(v, dtype=dt).astype(float) for k, v in pts.items()}
    n = next(iter(pts.values())).shape[0]
    f = step_function(design)
    names = tuple(f.name_in())
    # A matrix input (dmem_dA, N_mem x N_A) maps as N_mem x (n N_A): one block per point;
    # each point's row holds CasADi's column-major vec.
    args = []
    for i, k in enumerate(names):
        r, c = f.size_in(i)
        blocks = pts[k].reshape(n, c, r).transpose(0, 2, 1)
        args.append(np.concatenate(list(blocks), axis=1))
    vm = []
    for i, v in enumerate(f.map(n)(*args)):
        r, c = f.size_out(i)
        blocks = np.asarray(v).reshape(r, n, c).transpose(1, 2, 0)  # n x c x r
        vm.append(blocks.reshape(n, r * c).T)
    if ctrl is None:  # else: a CompiledController of the package under test
        ctrl = build_controller(design, precision=precision)
    err = [np.zeros(f.nnz_out(i)) for i in range(f.n_out())]
    for j in range(n):
        outs = ctrl.step(**{k: pts[k][j] for k in names})
        for i, o in enumerate(outs[:f.n_out()]):
            c = np.asarray(o, dtype=float).reshape(-1, order="F")
            err[i] = np.maximum(err[i], np.abs(c - vm[i][:, j]))
    return {f.name_out(i): err[i].tolist() for i in range(f.n_out())}
