"""Decide a piecewise identity exactly: case splits on the conditions of Max, Min, Piecewise.

A projection or a dead zone makes the terms of a proof piecewise: ``Max(f, 0)``,
``Min(Max(|E2|/e0 - 1, 0), 1)``, ``Piecewise((1, f > 0), (0, True))``. sympy alone does not
decide such identities (it can run for hours on them). :func:`decide_zero` splits instead:

1. every leaf condition (the comparison of a ``Max``/``Min``, the relation of a
   ``Piecewise``, the sign of an ``Abs``) is reduced to the sign of a canonical *key*
   polynomial (positive factors divided out, so ``f > 0`` and ``Max(c f, 0)`` with ``c > 0``
   meet on one key); a key that is one symbol is split by substituting ``s = +p``, ``-p`` or
   0 with ``p > 0``, any other key by its region (``> 0``, ``< 0``, ``= 0``; the region
   ``= 0`` is merged into a neighbour where every atom of the key agrees there, as it does
   for ``Max``);
2. in each region the atoms of the key are replaced by their branch, and the split goes on
   until no atom is left;
3. each leaf must be identically 0 as an expression; a leaf that is not is either a region
   that cannot occur (shown by a nonnegative combination of two of its conditions that is a
   negative constant: :func:`infeasible`) or a counterexample, searched for at random
   points of the region.

The answer is ``"proved"`` (every region decided), ``"disproved"`` (a point where the
expression is not 0, evaluated at 30 digits) or ``"undecided"`` (a region neither proved
nor refuted, or the case limit reached); the caller's wall-clock budget
(:mod:`srwnn.verification.proofs.budget`) bounds the whole.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field

import sympy as sp
from sympy.core.relational import Relational
from sympy.polys.polyerrors import CoercionFailed, GeneratorsNeeded, PolynomialError

from srwnn.verification.proofs.witness import RELATION_TRUTH, find_witness

#: Leaves examined at most before the answer is "undecided".
MAX_CASES = 512

#: Random points tried per region in the search for a counterexample.
WITNESS_TRIES = 60



@dataclass(frozen=True)
class Decision:
    """The answer of :func:`decide_zero`.

    Attributes
    ----------
    verdict : {"proved", "disproved", "undecided"}
    cases : int
        Leaves (regions) examined.
    infeasible : int
        Leaves shown not to occur.
    witness : dict or None
        For a disproof: ``{symbol name: value}`` of a point where the expression is not 0.
    why : str
        For "undecided": what was left.
    """

    verdict: str
    cases: int = 0
    infeasible: int = 0
    witness: dict[str, float] | None = None
    why: str = ""


@dataclass
class _State:
    cases: int = 0
    infeasible: int = 0
    undecided: list[str] = field(default_factory=list)
    rng: random.Random = field(default_factory=lambda: random.Random(0))


class _Disproved(Exception):  # noqa: N818 - control flow, caught in decide_zero
    def __init__(self, witness: dict[str, float]) -> None:
        self.witness = witness


def canonical(p: sp.Expr) -> tuple[sp.Expr, int]:
    """``(key, s)`` with ``sign(p) = s sign(key)``: ``p`` with its positive factors dropped.

    The key is expanded and its sign normalised, so conditions written differently (``f >
    0`` and ``c f > 0`` with ``c > 0``; ``a < b`` and ``b - a > 0``) meet on one key.
    """
    num, den = sp.fraction(sp.together(sp.expand(p)))
    s = 1
    if den.is_negative:
        s = -s
    elif not den.is_positive:
        num = num * den  # sign(p) = sign(num den) wherever p is defined
    num = sp.expand(num)
    if num.is_number:
        return num, s
    content, prim = num.as_content_primitive()
    if content.is_negative:
        s = -s
    coeff, factors = sp.factor_terms(prim).as_coeff_mul()
    if coeff.is_negative:
        s = -s
    keep = []
    for f in factors:
        if f.is_positive:
            continue
        if f.is_negative:
            s = -s
            continue
        keep.append(f)
    key = sp.expand(sp.Mul(*keep))
    if key.could_extract_minus_sign():
        key, s = sp.expand(-key), -s
    return key, s



def _has_branch(e: sp.Expr) -> bool:
    return bool(e.atoms(sp.Max, sp.Min, sp.Piecewise))


def leaf_atoms(expr: sp.Expr) -> list[sp.Basic]:
    """The atoms a split can act on: Max/Min/relations with branch-free arguments, and
    Abs/sign of a single symbol."""
    out: list[sp.Basic] = []
    for a in expr.atoms(sp.Max, sp.Min):
        if not any(_has_branch(x) or x.atoms(Relational) for x in a.args):
            out.append(a)
    for r in expr.atoms(Relational):
        if r.rel_op in RELATION_TRUTH and not (_has_branch(r.lhs) or _has_branch(r.rhs)):
            out.append(r)
    for a in expr.atoms(sp.Abs, sp.sign):
        if a.args[0].is_Symbol:
            out.append(a)
    return out


def _atom_key(atom: sp.Basic) -> tuple[sp.Expr, int]:
    if isinstance(atom, (sp.Max, sp.Min)):
        return canonical(atom.args[0] - atom.args[1])
    if isinstance(atom, Relational):
        return canonical(atom.lhs - atom.rhs)
    return canonical(atom.args[0])  # Abs, sign


def _branch(atom: sp.Basic, s: int, region: int) -> sp.Expr:
    """The atom's value where ``sign(key) = region`` (``s``: the atom's orientation)."""
    d = s * region  # sign of the atom's own difference
    if isinstance(atom, sp.Max):
        a, b, *rest = atom.args
        return sp.Max(b if d < 0 else a, *rest)
    if isinstance(atom, sp.Min):
        a, b, *rest = atom.args
        return sp.Min(a if d <= 0 else b, *rest)
    if isinstance(atom, Relational):
        return sp.true if RELATION_TRUTH[atom.rel_op](d) else sp.false
    return atom  # Abs, sign: split by substitution (a symbol key), never here


def _zero_merge(atoms: list[tuple[sp.Basic, int]]) -> int | None:
    """The region (+1 or -1) the key's zero merges into, or None if it must be its own."""
    rels = [(a, s) for a, s in atoms if isinstance(a, Relational)]
    for side in (1, -1):
        if all(RELATION_TRUTH[a.rel_op](0) == RELATION_TRUTH[a.rel_op](s * side) for a, s in rels):
            return side
    return None


def is_zero_polynomial(e: sp.Expr) -> bool:
    """Whether ``e`` (or every entry of a Tuple) is identically 0: its numerator over one
    denominator, as a polynomial in its atoms (sympy's sparse polynomials expand far
    faster than ``expand``).

    Each non-polynomial atom (``Abs(E2)``, ``exp(...)``) counts as a symbol of its own, so
    a True is a proof; a False only means "not shown this way".
    """
    if isinstance(e, sp.Tuple):
        return all(is_zero_polynomial(x) for x in e)
    if e == 0:
        return True
    num, _ = sp.fraction(sp.together(e))
    if num.is_number:
        return bool(num == 0)
    try:
        return sp.Poly(num).is_zero
    except (PolynomialError, GeneratorsNeeded, CoercionFailed):
        return sp.expand(num) == 0


def infeasible(conditions: list[tuple[sp.Expr, bool]]) -> bool:
    """Whether the conditions ``g > 0`` (strict) / ``g >= 0`` cannot hold together.

    Shown by one condition whose sign is decided against it, or two, ``g_j + lam g_i``
    with ``lam >= 0``, that sum to a constant of the wrong sign: every symbol of unknown
    sign cancels, and the constant's sign follows from the assumptions (e.g. ``f > 0`` and
    ``||u||^2 <= 1e-300`` with ``f = 11 ||u||^2/M^2 - 10`` and ``M > 0.05``).
    """
    for g, strict in conditions:
        if g.is_negative or (strict and g.is_nonpositive):
            return True
    lam = sp.Symbol("lam_combination")
    for i, (gi, si) in enumerate(conditions):
        for j, (gj, sj) in enumerate(conditions):
            if i == j:
                continue
            comb = sp.expand(gj + lam * gi)
            free = [v for v in comb.free_symbols - {lam}
                    if v.is_positive is not True and v.is_nonnegative is not True]
            if not free:
                continue
            try:
                poly = sp.Poly(comb, *free)
            except (PolynomialError, GeneratorsNeeded, CoercionFailed):
                continue
            eqs = [c for m, c in poly.terms() if any(m)]
            if not eqs:
                continue
            sol = sp.solve(eqs, lam, dict=True)
            if len(sol) != 1 or lam not in sol[0]:
                continue
            value = sol[0][lam]
            if not value.is_nonnegative:
                continue
            const = sp.expand(poly.as_expr().subs(lam, value))
            if const.free_symbols & set(free):
                continue
            if const.is_negative or ((si or sj) and const.is_nonpositive):
                return True
    return False


def _split(expr: sp.Expr, conditions: list[tuple[sp.Expr, bool]], back: dict,
           st: _State) -> None:
    atoms = leaf_atoms(expr)
    keyed: dict[sp.Expr, list[tuple[sp.Basic, int]]] = {}
    for a in atoms:
        key, s = _atom_key(a)
        if key.is_number:  # the condition is decided already
            expr = expr.xreplace({a: _branch(a, s, int(sp.sign(key)))})
            return _split(expr, conditions, back, st)
        keyed.setdefault(key, []).append((a, s))
    if not keyed:
        return _leaf(expr, conditions, back, st)
    key = min(keyed, key=lambda k: (not k.is_Symbol, sp.count_ops(k), sp.default_sort_key(k)))
    group = keyed[key]
    if key.is_Symbol:  # substitute: sympy then knows the sign
        p = sp.Dummy(f"{key.name}_pos", positive=True)
        for val in (p, -p, sp.Integer(0)):
            sub = {key: val}
            _split(expr.xreplace(sub), [(g.xreplace(sub), s) for g, s in conditions],
                   {k: v.xreplace(sub) for k, v in back.items()}, st)
        return None
    merge = _zero_merge(group)
    regions = (1, -1) if merge is not None else (1, -1, 0)
    for region in regions:
        sub = {a: _branch(a, s, region) for a, s in group}
        if region == 0:
            cond = [(key, False), (-key, False)]
        elif region == merge:
            cond = [(region * key, False)]
        else:
            cond = [(region * key, True)]
        _split(expr.xreplace(sub), conditions + cond, back, st)
    return None


def _leaf(expr: sp.Expr, conditions: list[tuple[sp.Expr, bool]], back: dict,
          st: _State) -> None:
    st.cases += 1
    if st.cases > MAX_CASES:
        st.undecided.append(f"more than {MAX_CASES} cases")
        return
    if is_zero_polynomial(expr):
        return
    # an Abs or sign of a composite argument: split on its sign too
    composite = [a for a in expr.atoms(sp.Abs, sp.sign) if not a.args[0].is_Symbol]
    if composite:
        a = min(composite, key=sp.default_sort_key)
        key, s = canonical(a.args[0])
        if isinstance(a, sp.Abs):  # |x| = x sign(x); 0 at x = 0 on either side
            cases = [(r, a.args[0] * (s * r), [(r * key, False)]) for r in (1, -1)]
        else:
            cases = [(r, sp.Integer(s * r), [(r * key, True)]) for r in (1, -1)]
            cases.append((0, sp.Integer(0), [(key, False), (-key, False)]))
        for _, value, cond in cases:
            _split(expr.xreplace({a: value}), conditions + cond, back, st)
        return
    if infeasible(conditions):
        st.infeasible += 1
        return
    found = find_witness(expr, conditions, back, st.rng, WITNESS_TRIES)
    if found is not None:
        raise _Disproved(found)
    st.undecided.append(f"a region with {len(conditions)} conditions: neither 0 nor refuted")


#: Random points of the quick first test (a wrong identity is mostly refuted by the first).
QUICK_TRIES = 8


def _decide_group(exprs: sp.Tuple, seed: int) -> Decision:
    st = _State(rng=random.Random(seed))
    back = {x: x for x in sorted(exprs.free_symbols, key=lambda v: v.name)}
    # a quick first test: a random point where an entry (branches evaluated as they fall)
    # is visibly nonzero is a disproof at once
    found = find_witness(exprs, [], back, st.rng, QUICK_TRIES)
    if found is not None:
        return Decision("disproved", witness=found)
    try:
        _split(exprs, [], back, st)
    except _Disproved as d:
        return Decision("disproved", st.cases, st.infeasible, d.witness)
    if st.undecided:
        return Decision("undecided", st.cases, st.infeasible,
                        why="; ".join(sorted(set(st.undecided)))[:300])
    return Decision("proved", st.cases, st.infeasible)


def groups(exprs: list[sp.Expr]) -> list[list[int]]:
    """Indices of ``exprs`` grouped so that entries sharing a branch atom are together
    (each group is split on its own keys; unrelated entries would multiply the cases)."""
    atoms = [frozenset(e.atoms(sp.Max, sp.Min, sp.Piecewise)) for e in exprs]
    parent = list(range(len(exprs)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i in range(len(exprs)):
        for j in range(i):
            if atoms[i] & atoms[j]:
                parent[find(i)] = find(j)
    out: dict[int, list[int]] = {}
    for i in range(len(exprs)):
        out.setdefault(find(i), []).append(i)
    return list(out.values())


def decide_zero(exprs: object, *, seed: int = 0) -> Decision:
    """Whether every entry of ``exprs`` (sympy, real symbols with their assumptions) is
    identically 0.

    Parameters
    ----------
    exprs : sympy expression or list of them
    seed : int
        Seed of the random points (the quick first test, a disproof's witness).

    Returns
    -------
    Decision
        "disproved" as soon as one entry is; "undecided" if any is, else "proved".
    """
    items = [sp.sympify(e) for e in (exprs if isinstance(exprs, (list, tuple)) else [exprs])]
    cases = infeasible_cases = 0
    why = []
    for group in groups(items):
        d = _decide_group(sp.Tuple(*[items[i] for i in group]), seed)
        cases, infeasible_cases = cases + d.cases, infeasible_cases + d.infeasible
        if d.verdict == "disproved":
            return Decision("disproved", cases, infeasible_cases, d.witness)
        if d.verdict == "undecided":
            why.append(d.why)
    if why:
        return Decision("undecided", cases, infeasible_cases, why="; ".join(why)[:300])
    return Decision("proved", cases, infeasible_cases)


def opaque_branches(exprs: list[sp.Expr]) -> list[sp.Expr]:
    """Each distinct outermost Max/Min/Piecewise of ``exprs`` replaced by one symbol.

    Sound for an identity: equal atoms get the same symbol, so a difference that is 0 with
    the atoms free is 0 whatever values they take.
    """
    atoms: set[sp.Expr] = set()
    for e in exprs:
        atoms |= sp.sympify(e).atoms(sp.Max, sp.Min, sp.Piecewise)
    outer = [a for a in atoms if not any(a != b and b.has(a) for b in atoms)]
    subs = {a: sp.Symbol(f"branch_{i}", real=True)
            for i, a in enumerate(sorted(outer, key=sp.default_sort_key))}
    return [sp.sympify(e).xreplace(subs) for e in exprs]


__all__ = ["MAX_CASES", "QUICK_TRIES", "Decision", "canonical", "decide_zero", "groups",
           "infeasible", "is_zero_polynomial", "leaf_atoms", "opaque_branches"]
