"""Translate CasADi SX graphs into sympy, instruction by instruction.

The translator walks the algorithm of an ``SXFunction`` (``n_instructions``,
``instruction_id``, ``instruction_input``, ``instruction_output``, ``instruction_constant``)
and replays each ``casadi.OP_*`` operation on sympy objects; nothing is printed and
re-parsed, so what sympy proves is a statement about the very graph CasADi evaluates.
Floating-point constants become the exact rationals of their binary values; with
``constants="decimal"`` they become the shortest decimals that round to them (``0.1`` reads
as 1/10), which is how a statement is proved about the operator the code *writes* when two
independent writings of it fold their constants differently in floating point (the
projection's ``(1 + eps)/(eps h^2)`` and ``1/eps``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence

import casadi as ca
import sympy as sp

from srwnn.symbolic.errors import SrwnnError


class TranslationError(SrwnnError):
    """The CasADi graph uses an operation the sympy translator does not know."""


#: How :func:`function_to_sympy` reads a floating constant.
CONSTANT_READINGS = ("binary", "decimal")


def _exact(value: float, constants: str = "binary") -> sp.Expr:
    if math.isnan(value):
        return sp.nan
    if math.isinf(value):
        return sp.oo if value > 0 else -sp.oo
    if constants == "decimal":
        return sp.Rational(repr(value))  # the shortest decimal that rounds to the value
    return sp.Rational(value)  # the exact binary value, no decimal rounding


def _piecewise_bool(cond: sp.Basic) -> sp.Expr:
    # unevaluated: sympy's simplification of branches at construction asks its assumptions
    # about every argument, which costs seconds on a projection's graph; the proofs that
    # meet branches split them themselves (verification/proofs/piecewise.py)
    return sp.Piecewise((sp.Integer(1), cond), (sp.Integer(0), True), evaluate=False)


def _relation(kind: type) -> Callable[[sp.Expr, sp.Expr], sp.Expr]:
    return lambda a, b: _piecewise_bool(kind(a, b, evaluate=False))


_UNARY: dict[int, Callable[[sp.Expr], sp.Expr]] = {
    ca.OP_ASSIGN: lambda a: a,
    ca.OP_NEG: lambda a: -a,
    ca.OP_EXP: sp.exp,
    ca.OP_LOG: sp.log,
    ca.OP_SQRT: sp.sqrt,
    ca.OP_SQ: lambda a: a**2,
    ca.OP_TWICE: lambda a: 2 * a,
    ca.OP_INV: lambda a: 1 / a,
    ca.OP_SIN: sp.sin,
    ca.OP_COS: sp.cos,
    ca.OP_TAN: sp.tan,
    ca.OP_ASIN: sp.asin,
    ca.OP_ACOS: sp.acos,
    ca.OP_ATAN: sp.atan,
    ca.OP_SINH: sp.sinh,
    ca.OP_COSH: sp.cosh,
    ca.OP_TANH: sp.tanh,
    ca.OP_ASINH: sp.asinh,
    ca.OP_ACOSH: sp.acosh,
    ca.OP_ATANH: sp.atanh,
    ca.OP_FABS: sp.Abs,
    ca.OP_SIGN: sp.sign,
    ca.OP_FLOOR: sp.floor,
    ca.OP_CEIL: sp.ceiling,
    ca.OP_ERF: sp.erf,
    ca.OP_LOG1P: lambda a: sp.log(1 + a),
    ca.OP_EXPM1: lambda a: sp.exp(a) - 1,
    ca.OP_NOT: lambda a: _piecewise_bool(sp.Eq(a, 0)),
}

_BINARY: dict[int, Callable[[sp.Expr, sp.Expr], sp.Expr]] = {
    ca.OP_ADD: lambda a, b: a + b,
    ca.OP_SUB: lambda a, b: a - b,
    ca.OP_MUL: lambda a, b: a * b,
    ca.OP_DIV: lambda a, b: a / b,
    ca.OP_POW: lambda a, b: a**b,
    ca.OP_CONSTPOW: lambda a, b: a**b,
    ca.OP_FMIN: lambda a, b: sp.Min(a, b, evaluate=False),
    ca.OP_FMAX: lambda a, b: sp.Max(a, b, evaluate=False),
    ca.OP_ATAN2: sp.atan2,
    ca.OP_HYPOT: lambda a, b: sp.sqrt(a**2 + b**2),
    ca.OP_COPYSIGN: lambda a, b: sp.Abs(a) * sp.Piecewise((-1, b < 0), (1, True)),
    ca.OP_LT: _relation(sp.StrictLessThan),
    ca.OP_LE: _relation(sp.LessThan),
    ca.OP_EQ: _relation(sp.Eq),
    ca.OP_NE: _relation(sp.Ne),
    ca.OP_AND: lambda a, b: _piecewise_bool(sp.And(sp.Ne(a, 0), sp.Ne(b, 0))),
    ca.OP_OR: lambda a, b: _piecewise_bool(sp.Or(sp.Ne(a, 0), sp.Ne(b, 0))),
    ca.OP_IF_ELSE_ZERO: lambda c, a: sp.Piecewise((a, sp.Ne(c, 0, evaluate=False)), (0, True),
                                                  evaluate=False),
}


_RELATIONS = {ca.OP_LT: sp.StrictLessThan, ca.OP_LE: sp.LessThan, ca.OP_EQ: sp.Eq,
              ca.OP_NE: sp.Ne}


def _condition(op: int, ins: Sequence[int], work: Mapping[int, sp.Expr],
               conditions: Mapping[int, sp.Basic]) -> sp.Basic | None:
    """The condition an instruction's 0/1 result stands for, or None if it is no such."""
    if op in _RELATIONS:
        return _RELATIONS[op](work[ins[0]], work[ins[1]], evaluate=False)
    known = [conditions.get(i) for i in ins[:2]]
    if op == ca.OP_MUL and all(c is not None for c in known):
        return sp.And(*known, evaluate=False)
    if op == ca.OP_AND and all(c is not None for c in known):
        return sp.And(*known, evaluate=False)
    if op == ca.OP_OR and all(c is not None for c in known):
        return sp.Or(*known, evaluate=False)
    if op == ca.OP_NOT and known[0] is not None:
        return sp.Not(known[0], evaluate=False)
    if op == ca.OP_ASSIGN and known[0] is not None:
        return known[0]
    return None


def input_symbols(f: ca.Function, **assumptions: bool) -> list[list[sp.Symbol]]:
    """One sympy symbol per structural nonzero of each input of ``f``.

    Names follow the Function's input names: a scalar input ``alpha`` gives ``alpha``, a
    vector input ``x`` gives ``x_0, x_1, ...`` (the nonzero index). Symbols are real unless
    ``assumptions`` say otherwise.
    """
    assumptions = {"real": True, **assumptions}
    out = []
    for i in range(f.n_in()):
        name, nnz = f.name_in(i), f.nnz_in(i)
        if nnz == 1 and f.numel_in(i) == 1:
            out.append([sp.Symbol(name, **assumptions)])
        else:
            out.append([sp.Symbol(f"{name}_{k}", **assumptions) for k in range(nnz)])
    return out


def function_to_sympy(
    f: ca.Function, inputs: Sequence[Sequence[sp.Expr]] | None = None, *,
    constants: str = "binary",
) -> list[sp.Matrix]:
    """Replay an ``SXFunction`` on sympy expressions.

    Parameters
    ----------
    f : casadi.Function
        An SX Function (MX Functions are expanded first).
    inputs : sequence of sequences of sympy expressions, optional
        The value of each structural nonzero of each input; :func:`input_symbols` by default.
    constants : {"binary", "decimal"}
        Floating constants as the exact rationals of their binary values (the graph CasADi
        evaluates), or as the shortest decimals that round to them (the operator as written).

    Returns
    -------
    list of sympy.Matrix
        One matrix per output, with the output's shape; structural zeros are 0.

    Raises
    ------
    ValueError
        If ``inputs`` does not match the Function's inputs.
    TranslationError
        If the graph contains an operation with no sympy counterpart here.
    """
    if constants not in CONSTANT_READINGS:
        raise ValueError(f"constants must be one of {CONSTANT_READINGS}, got {constants!r}")
    if not f.is_a("SXFunction"):
        f = f.expand()
    if inputs is None:
        inputs = input_symbols(f)
    if len(inputs) != f.n_in():
        raise ValueError(f"inputs must have {f.n_in()} entries, got {len(inputs)}")
    for i, vals in enumerate(inputs):
        if len(vals) != f.nnz_in(i):
            raise ValueError(
                f"inputs[{i}] ({f.name_in(i)}) must have {f.nnz_in(i)} values, got {len(vals)}"
            )
    work: dict[int, sp.Expr] = {}
    # the condition of each work entry that holds a 0/1 comparison result (a product of
    # them is the conjunction): an if-else on one then takes the plain condition, where
    # sympy would otherwise fold the Piecewise of Ne(indicator, 0), which takes seconds
    conditions: dict[int, sp.Basic] = {}
    nz_out: list[list[sp.Expr]] = [[sp.Integer(0)] * f.nnz_out(i) for i in range(f.n_out())]
    for k in range(f.n_instructions()):
        op = f.instruction_id(k)
        ins = f.instruction_input(k)
        outs = f.instruction_output(k)
        given = conditions.get(ins[0]) if op == ca.OP_IF_ELSE_ZERO else None
        if op != ca.OP_OUTPUT:
            cond = _condition(op, ins, work, conditions)
            conditions.pop(outs[0], None)  # CasADi reuses its work entries
            if cond is not None:
                conditions[outs[0]] = cond
                work[outs[0]] = _piecewise_bool(cond)
                continue
        if given is not None:
            work[outs[0]] = sp.Piecewise((work[ins[1]], given), (0, True), evaluate=False)
        elif op == ca.OP_INPUT:
            work[outs[0]] = sp.sympify(inputs[ins[0]][ins[1]])
        elif op == ca.OP_OUTPUT:
            nz_out[outs[0]][outs[1]] = work[ins[0]]
        elif op == ca.OP_CONST:
            work[outs[0]] = _exact(f.instruction_constant(k), constants)
        elif op in _UNARY:
            work[outs[0]] = _UNARY[op](work[ins[0]])
        elif op in _BINARY:
            work[outs[0]] = _BINARY[op](work[ins[0]], work[ins[1]])
        else:
            raise TranslationError(
                f"sympy translation: CasADi operation code {op} is not supported"
            )
    result = []
    for i in range(f.n_out()):
        sparsity = f.sparsity_out(i)
        mat = sp.zeros(sparsity.size1(), sparsity.size2())
        rows, cols = sparsity.get_triplet()
        for r, c, val in zip(rows, cols, nz_out[i], strict=True):
            mat[r, c] = val
        result.append(mat)
    return result


def sx_to_sympy(
    exprs: Sequence[ca.SX],
    symbols: Sequence[ca.SX],
    values: Sequence[Sequence[sp.Expr]] | Mapping[int, Sequence[sp.Expr]] | None = None,
) -> list[sp.Matrix]:
    """Translate SX expressions of the given symbols into sympy.

    Parameters
    ----------
    exprs : sequence of casadi.SX
        Expressions to translate.
    symbols : sequence of casadi.SX
        Every free symbol the expressions use (purely symbolic SX, each a vector).
    values : sequence, optional
        The sympy value of each nonzero of each symbol; fresh real symbols named after the
        CasADi ones by default.

    Returns
    -------
    list of sympy.Matrix
    """
    names = [f"s{i}" for i in range(len(symbols))]
    f = ca.Function("sx_to_sympy", list(symbols), list(exprs), names,
                    [f"o{i}" for i in range(len(exprs))])
    if values is None:
        values = [
            [sp.Symbol(str(s.nz[k]) if s.numel() > 1 else str(s), real=True)
             for k in range(s.nnz())]
            for s in symbols
        ]
    return function_to_sympy(f, list(values))
