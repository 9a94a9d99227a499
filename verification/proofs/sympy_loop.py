"""The design's closed loop in sympy, in error coordinates, and the identity test of the proofs.

V3_dot is derived by CasADi (:func:`srwnn.symbolic.laws.closed_loop.closed_loop`) with the
gains kept as free symbols, translated into sympy instruction by instruction
(:mod:`srwnn.verification.proofs.sympy_bridge`) and rewritten in the error coordinates
``x1 = E1 + psi_d``, ``x2 = E2 - K1 E1 + psi_d_dot``. :func:`vanishes` decides whether an
expression is identically 0, splitting E2 > 0, E2 < 0, E2 = 0 where ``|E2|`` and
``sign(E2)`` need it. Every proof of :mod:`srwnn.verification.proofs` is built on these.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

import casadi as ca
import sympy as sp

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.closed_loop import closed_loop
from srwnn.symbolic.laws.error_dynamics import AdaptationHook, ClosedLoop, symbolic_gains
from srwnn.symbolic.laws.signals import measured_names
from srwnn.verification.proofs.piecewise import is_zero_polynomial
from srwnn.verification.proofs.sympy_bridge import function_to_sympy

#: The law's gains the proofs keep symbolic by default.
GAINS = ("k1", "k2", "lambda1", "lambda2", "beta")


@dataclass(frozen=True)
class SympyClosedLoop:
    """The closed loop of :func:`srwnn.symbolic.laws.closed_loop.closed_loop` in sympy.

    ``sym`` maps names to sympy symbols (``E1``, ``E2``, ``psi_d``, ``psi_d_dot``,
    ``psi_d_ddot``, ``alpha``, gains, and lists ``A_hat``, ``A_star``, ``theta_u_hat``,
    ``theta_u_star``, ``mem``, ``dmem_dA``, ``aux``, and ``extras``: the measured extras,
    named as the plant names them, ``v``); ``expr`` maps output names to sympy
    expressions in those symbols: ``coef_A_tilde`` (CasADi's coefficient of A_tilde in
    V3_dot) and ``vdot3_any`` (V3_dot) for any A*, and ``vdot3``, ``E2``,
    ``delta_u_hat``, ``delta_u``, ``Lambda_u``, ``A_hat_dot``, ``theta_u_hat_dot``,
    ``domega_dA`` on the slice A* = A_hat.
    """

    sym: dict[str, object]
    expr: dict[str, object]
    closed: ClosedLoop


def real_symbol(name: str) -> sp.Symbol:
    """A real sympy symbol."""
    return sp.Symbol(name, real=True)


def normalise(expr: sp.Expr) -> sp.Expr:
    """Expand the arguments of Abs and sign so that equal arguments become identical."""
    return expr.replace(
        lambda e: isinstance(e, (sp.Abs, sp.sign)), lambda e: e.func(sp.expand(e.args[0]))
    )


def nonzero_somewhere(expr: sp.Expr, seed: int = 0) -> bool:
    """Whether ``expr`` is visibly nonzero at random rational points (a disproof).

    Values have magnitudes in [1/2, 1] so that no wavelet exponential underflows and hides a
    nonzero term; symbols are visited in name order so the points do not depend on hashing.
    """
    rng = random.Random(seed)
    symbols = sorted(expr.free_symbols, key=lambda s: s.name)
    for _ in range(2):
        point = {}
        for s in symbols:
            v = sp.Rational(rng.randint(500, 1000), 1000)
            point[s] = v if (s.is_positive or s.is_nonnegative or rng.random() < 0.5) else -v
        value = sp.N(expr.subs(point), 40)
        if value.is_number and value.is_finite is not False and abs(value) > 1e-25:
            return True
    return False


def vanishes(expr: sp.Expr, E2: sp.Symbol) -> bool:
    """Whether ``expr`` is identically 0, splitting E2 > 0, E2 < 0, E2 = 0 if needed.

    First the fast way: the numerator as a polynomial in its atoms (``|E2|`` an atom of its
    own: what is 0 so is 0 for every E2; sympy's sparse polynomials expand far faster than
    ``expand``). A value visibly nonzero at a random rational point (40 digits) disproves
    the identity at once. Otherwise the expansion decides; the sign split is exhaustive for
    a real E2, so ``True`` is a proof, and ``False`` means a nonzero remainder was left in
    some case.
    """
    if expr == 0 or is_zero_polynomial(normalise(expr)):
        return True
    if nonzero_somewhere(expr):
        return False
    expr = sp.expand(normalise(expr))
    if expr == 0:
        return True
    e = sp.Symbol("e", positive=True)
    for val in (e, -e, sp.Integer(0)):
        case = sp.expand(normalise(expr.subs(E2, val)))
        if case != 0 and sp.cancel(sp.together(case)) != 0:
            return False
    return True


def proof_chart(design: Design) -> Design:
    """The design the symbolic proofs run on: a wrapped heading error unwrapped.

    A plant that wraps the heading error to (-pi, pi] (``PlantModel.wrap_heading``) makes
    eq. (12)'s E1 the ``atan2`` of its sine and cosine. On the chart |E1| < pi that is E1
    itself, so the proofs, which are statements about the error dynamics near the
    reference, are made there with the unwrapped E1; the results say so.
    """
    design = require_design(design)
    if not design.plant.wrap_heading:
        return design
    return design.replace(plant=design.plant.replace(wrap_heading=False))


def sympy_closed_loop(
    design: Design,
    *,
    symbolic: tuple[str, ...] = GAINS,
    adaptation: AdaptationHook | None = None,
    closed: ClosedLoop | None = None,
    extra: dict[str, ca.SX] | None = None,
    extra_inputs: dict[str, ca.SX] | None = None,
    full_outputs: tuple[str, ...] = (),
    only_extra: bool = False,
) -> SympyClosedLoop:
    """Derive the closed loop in CasADi and translate it to sympy in error coordinates.

    Parameters
    ----------
    design : Design
        Its values are used for the gains not listed in ``symbolic``; a wrapped heading is
        read on its chart (:func:`proof_chart`).
    symbolic : tuple of str
        Gains kept as free symbols. Leave ``beta`` out with ``beta = 0`` to get the
        ``sign(E2)`` controller.
    adaptation : callable, optional
        An adaptation hook of :func:`srwnn.symbolic.laws.closed_loop.closed_loop` (a wrong
        law is how the proofs are made to fail).
    closed : ClosedLoop, optional
        A closed loop built already (its SX gains are the symbolic ones; ``symbolic`` and
        ``adaptation`` are then ignored).
    extra : dict, optional
        More SX expressions of the closed-loop symbols to translate (on the slice
        A* = A_hat unless they are named ``coef_*``).
    extra_inputs : dict, optional
        More free SX vectors the outputs use (e.g. unknown rates); each becomes a list of
        real sympy symbols ``name_k`` in ``sym[name]``.
    full_outputs : tuple of str
        Names of ``extra`` outputs to translate for any A* rather than on the slice.
    only_extra : bool
        Translate ``extra`` alone, every output for any A* (a proof that needs nothing
        else, such as the stated-term check, is spared the rest).
    """
    design = proof_chart(design)
    if closed is None:
        gains_sx = symbolic_gains(symbolic)
        cl = closed_loop(design, gains=gains_sx, adaptation=adaptation)
    else:
        cl = closed
        gains_sx = {n: v for n, v in cl.gains.items() if isinstance(v, ca.SX)}
    syms, names = cl.symbols.inputs()
    extra_names = measured_names(cl.design)
    gain_names = list(gains_sx)
    outs = dict(extra or {}) if only_extra else {
        "vdot3": cl.vdot3,
        "E2": cl.E2,
        "delta_u_hat": cl.law.delta_u_hat,
        "delta_u": cl.delta_u,
        "Lambda_u": cl.law.Lambda_u,
        "A_hat_dot": cl.A_hat_dot,
        "theta_u_hat_dot": cl.theta_u_hat_dot,
        "domega_dA": cl.domega_dA,
        # coefficient of A_tilde in V3_dot (V3_dot is affine in A* for fixed A_hat)
        "coef_A_tilde": ca.jacobian(cl.vdot3, cl.symbols.A_star).T,
        "vdot3_any": cl.vdot3,  # for any A*, differentiated by sympy in the proof
        **(extra or {}),
    }
    more = dict(extra_inputs or {})
    f = ca.Function(
        "closed_loop_sympy", syms + [gains_sx[n] for n in gain_names] + list(more.values()),
        list(outs.values()), names + gain_names + list(more), list(outs),
    )
    sym: dict[str, object] = {n: real_symbol(n) for n in gain_names}
    for n in GAINS:
        if n not in sym:
            sym[n] = sp.Rational(float(cl.gains[n]))
    for n in ("E1", "E2", "psi_d", "psi_d_dot", "psi_d_ddot", "alpha"):
        sym[n] = real_symbol(n)

    def values(slice_: bool) -> list[list[sp.Expr]]:
        vals: list[list[sp.Expr]] = []
        for i, name in enumerate(names):
            if name == "x":  # error coordinates: E1 = x1 - psi_d, E2 = x2 + K1 E1 - psi_d_dot
                v = [sym["E1"] + sym["psi_d"],
                     sym["E2"] - sym["k1"] * sym["E1"] + sym["psi_d_dot"]]
                # measured extras (the (v, r) map's sway velocity) stay free, by name
                v += sym.setdefault("extras", [real_symbol(m) for m in extra_names])
            elif name == "ref":
                v = [sym["psi_d"], sym["psi_d_dot"], sym["psi_d_ddot"]]
            elif name == "alpha":
                v = [sym["alpha"]]
            elif name == "A_star" and slice_:
                v = sym["A_hat"]
            else:
                v = sym.setdefault(name, [real_symbol(f"{name}_{k}")
                                          for k in range(f.nnz_in(i))])
            vals.append(v)
        vals += [[sym[n]] for n in gain_names]
        for n, v in more.items():
            vals.append(sym.setdefault(n, [real_symbol(f"{n}_{k}") for k in range(v.nnz())]))
        return vals

    # The A_tilde coefficients come from the full graph; everything else from the slice
    # A* = A_hat, which is exact once the coefficients are proved to vanish and to be free
    # of A* (V3_dot affine in A*), and is far smaller for sympy to expand.
    full = function_to_sympy(f, values(False))
    sliced = full if only_extra else function_to_sympy(f, values(True))
    expr: dict[str, object] = {}
    for n, m_full, m_slice in zip(outs, full, sliced, strict=True):
        m = (m_full if only_extra or n.startswith("coef_") or n in (*full_outputs, "vdot3_any")
             else m_slice)
        expr[n] = m[0, 0] if m.shape == (1, 1) else list(m)
    return SympyClosedLoop(sym=sym, expr=expr, closed=cl)


__all__ = ["GAINS", "SympyClosedLoop", "nonzero_somewhere", "normalise", "proof_chart",
           "real_symbol", "sympy_closed_loop", "vanishes"]
