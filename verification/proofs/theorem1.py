"""Exact sympy proofs about V3_dot (item 3 of issue 3): what Theorem 1 really gives.

V3_dot is derived by CasADi (:mod:`srwnn.symbolic.laws.error_dynamics`) with the gains K1, K2,
lambda1, lambda2 and beta kept as free symbols, translated into sympy by
:mod:`srwnn.verification.proofs.sympy_bridge`, and rewritten in the error coordinates
``x1 = E1 + psi_d``, ``x2 = E2 - K1 E1 + psi_d_dot``. The proofs then show, exactly and for
every value of the symbols:

1. every A_tilde term cancels (the coefficient of each A_tilde component is identically 0);
2. ``V3_dot = -K1 E1^2 - K2 E2^2 + E2 alpha - delta_u_hat E2^2/(|E2|+beta)
   + theta_u_tilde^T Lambda_u |E2|``;
3. ``V3_dot = bound + (E2 alpha - |E2| delta_u)`` with
   ``bound = -K1 E1^2 - K2 E2^2 + delta_u_hat beta |E2|/(|E2|+beta)``, and
   ``E2 alpha - |E2| delta_u <= 0`` whenever ``|alpha| <= delta_u`` (Assumption 4);
4. ``beta = 0`` (the ``sign(E2)`` controller): ``V3_dot <= -K1 E1^2 - K2 E2^2``, Theorem 1's
   claim, holds exactly;
5. ``beta > 0``: the bound is attained (alpha = delta_u sign(E2)) and exceeds
   ``-K1 E1^2 - K2 E2^2`` by ``delta_u_hat beta |E2|/(|E2|+beta) > 0``, so Theorem 1's
   inequality fails; what is proved instead is ``V3_dot <= -K1 E1^2 - K2 E2^2 +
   delta_u_hat beta``, which gives uniform ultimate boundedness of (E1, E2) only while
   delta_u_hat stays bounded (eq. 26 never lets it decrease; that is not proved here).

The closed forms in 2-5 are the claims being proved, never used to compute anything.
Absolute values and signs of E2 are handled by splitting E2 > 0, E2 < 0, E2 = 0.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import sympy as sp

from srwnn.symbolic.design import Design, as_design
from srwnn.symbolic.laws.error_dynamics import (
    AdaptationHook,
    ClosedLoop,
    closed_loop,
    symbolic_gains,
    vdot3_bound_function,
)
from srwnn.symbolic.params import ControllerParams
from srwnn.verification.proofs.sympy_bridge import function_to_sympy

#: Wavelet counts and gradient modes the default proof covers.
PROOF_WAVELETS = (1, 2)
PROOF_GRADIENTS = ("truncated", "recurrent")


@dataclass(frozen=True)
class ProofResult:
    """Outcome of one exact proof.

    Attributes
    ----------
    name : str
        What was proved (short).
    passed : bool
        Whether sympy established the claim.
    figure : str
        The headline number (e.g. how many A_tilde coefficients are not identically 0).
    detail : str
        One sentence: the claim, the design, and what was left if it failed.
    residual : sympy.Expr or None
        What remained of the claimed identity (0 when it holds).
    value : float or None
        The headline number of ``figure`` (e.g. the count of A_tilde terms left).
    """

    name: str
    passed: bool
    figure: str
    detail: str
    residual: sp.Expr | None = field(default=None, compare=False, repr=False)
    value: float | None = None


@dataclass(frozen=True)
class SympyClosedLoop:
    """The closed loop of :func:`srwnn.symbolic.laws.error_dynamics.closed_loop` in sympy.

    ``sym`` maps names to sympy symbols (``E1``, ``E2``, ``psi_d``, ``psi_d_dot``,
    ``psi_d_ddot``, ``alpha``, gains, and lists ``A_hat``, ``A_star``, ``theta_u_hat``,
    ``theta_u_star``, ``mem``, ``dmem_dA``); ``expr`` maps output names to sympy
    expressions in those symbols: ``coef_A_tilde`` (CasADi's coefficient of A_tilde in
    V3_dot) and ``vdot3_any`` (V3_dot) for any A*, and ``vdot3``, ``E2``,
    ``delta_u_hat``, ``delta_u``, ``Lambda_u``, ``A_hat_dot``, ``theta_u_hat_dot``,
    ``domega_dA`` on the slice A* = A_hat.
    """

    sym: dict[str, object]
    expr: dict[str, object]
    closed: ClosedLoop


def _real(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


def _normalise(expr: sp.Expr) -> sp.Expr:
    """Expand the arguments of Abs and sign so that equal arguments become identical."""
    return expr.replace(
        lambda e: isinstance(e, (sp.Abs, sp.sign)), lambda e: e.func(sp.expand(e.args[0]))
    )


def _nonzero_somewhere(expr: sp.Expr, seed: int = 0) -> bool:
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

    A value visibly nonzero at a random rational point (40 digits) disproves the identity
    at once. Otherwise the expansion decides; the sign split is exhaustive for a real E2, so
    ``True`` is a proof, and ``False`` means a nonzero remainder was left in some case.
    """
    if _nonzero_somewhere(expr):
        return False
    if expr == 0:
        return True
    expr = sp.expand(_normalise(expr))
    if expr == 0:
        return True
    e = sp.Symbol("e", positive=True)
    for val in (e, -e, sp.Integer(0)):
        case = sp.expand(_normalise(expr.subs(E2, val)))
        if case != 0 and sp.cancel(sp.together(case)) != 0:
            return False
    return True


def sympy_closed_loop(
    params: Design | ControllerParams | None = None,
    *,
    symbolic: tuple[str, ...] = ("k1", "k2", "lambda1", "lambda2", "beta"),
    adaptation: AdaptationHook | None = None,
    approximator: ca.Function | None = None,
    closed: ClosedLoop | None = None,
    extra: dict[str, ca.SX] | None = None,
    extra_inputs: dict[str, ca.SX] | None = None,
    full_outputs: tuple[str, ...] = (),
) -> SympyClosedLoop:
    """Derive the closed loop in CasADi and translate it to sympy in error coordinates.

    Parameters
    ----------
    params : Design or ControllerParams, optional
        Design (:func:`srwnn.symbolic.design.as_design`); its values are used for the gains
        not listed in ``symbolic``.
    symbolic : tuple of str
        Gains kept as free symbols. Leave ``beta`` out with ``params.beta = 0`` to get the
        ``sign(E2)`` controller.
    adaptation, approximator
        Passed to :func:`srwnn.symbolic.laws.error_dynamics.closed_loop`.
    closed : ClosedLoop, optional
        A closed loop built already (its SX gains are the symbolic ones; ``symbolic``,
        ``adaptation`` and ``approximator`` are then ignored).
    extra : dict, optional
        More SX expressions of the closed-loop symbols to translate (on the slice
        A* = A_hat unless they are named ``coef_*``).
    extra_inputs : dict, optional
        More free SX vectors the outputs use (e.g. unknown rates); each becomes a list of
        real sympy symbols ``name_k`` in ``sym[name]``.
    full_outputs : tuple of str
        Names of ``extra`` outputs to translate for any A* rather than on the slice.
    """
    params = proof_chart(as_design(params))
    if closed is None:
        gains_sx = symbolic_gains(symbolic)
        cl = closed_loop(params, gains=gains_sx, adaptation=adaptation,
                         approximator=approximator)
    else:
        cl = closed
        gains_sx = {n: v for n, v in cl.gains.items() if isinstance(v, ca.SX)}
    syms, names = cl.symbols.inputs()
    gain_names = list(gains_sx)
    outs = {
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
    sym: dict[str, object] = {n: _real(n) for n in gain_names}
    for n in ("k1", "k2", "lambda1", "lambda2", "beta"):
        if n not in sym:
            sym[n] = sp.Rational(float(cl.gains[n]))
    for n in ("E1", "E2", "psi_d", "psi_d_dot", "psi_d_ddot", "alpha"):
        sym[n] = _real(n)
    def values(slice_: bool) -> list[list[sp.Expr]]:
        vals: list[list[sp.Expr]] = []
        for i, name in enumerate(names):
            if name == "x":  # error coordinates: E1 = x1 - psi_d, E2 = x2 + K1 E1 - psi_d_dot
                v = [sym["E1"] + sym["psi_d"],
                     sym["E2"] - sym["k1"] * sym["E1"] + sym["psi_d_dot"]]
            elif name == "ref":
                v = [sym["psi_d"], sym["psi_d_dot"], sym["psi_d_ddot"]]
            elif name == "alpha":
                v = [sym["alpha"]]
            elif name == "A_star" and slice_:
                v = sym["A_hat"]
            else:
                v = sym.setdefault(name, [_real(f"{name}_{k}") for k in range(f.nnz_in(i))])
            vals.append(v)
        vals += [[sym[n]] for n in gain_names]
        for n, v in more.items():
            vals.append(sym.setdefault(n, [_real(f"{n}_{k}") for k in range(v.nnz())]))
        return vals

    # The A_tilde coefficients come from the full graph; everything else from the slice
    # A* = A_hat, which is exact once the coefficients are proved to vanish and to be free
    # of A* (V3_dot affine in A*), and is far smaller for sympy to expand.
    full = function_to_sympy(f, values(False))
    sliced = function_to_sympy(f, values(True))
    expr: dict[str, object] = {}
    for n, m_full, m_slice in zip(outs, full, sliced, strict=True):
        m = m_full if n.startswith("coef_") or n in (*full_outputs, "vdot3_any") else m_slice
        expr[n] = m[0, 0] if m.shape == (1, 1) else list(m)
    return SympyClosedLoop(sym=sym, expr=expr, closed=cl)


def claimed_vdot3(s: SympyClosedLoop) -> sp.Expr:
    """The claimed closed form of V3_dot (issue 3, item 3), in the symbols of ``s``.

    ``-K1 E1^2 - K2 E2^2 + E2 alpha - delta_u_hat E2 r(E2) + theta_u_tilde^T Lambda_u |E2|``
    where ``r(E2) = E2/(|E2|+beta)``, or ``sign(E2)`` for the number ``beta = 0``. This is
    the statement under proof, written from the issue, not from the derivation.
    """
    y = s.sym
    E1, E2, beta = y["E1"], y["E2"], y["beta"]
    x1 = E1 + y["psi_d"]
    x2 = E2 - y["k1"] * E1 + y["psi_d_dot"]
    lam = [sp.Integer(1), sp.Abs(x1), sp.Abs(x2)]
    th_hat, th_star = y["theta_u_hat"], y["theta_u_star"]
    dhat = sum(t * lk for t, lk in zip(th_hat, lam, strict=True))
    tilde = sum((a - b) * lk for a, b, lk in zip(th_hat, th_star, lam, strict=True))
    robust = sp.sign(E2) if beta == 0 else E2 / (sp.Abs(E2) + beta)
    return (
        -y["k1"] * E1**2 - y["k2"] * E2**2 + E2 * y["alpha"] - dhat * E2 * robust
        + tilde * sp.Abs(E2)
    )


def _design(design: Design | ControllerParams) -> str:
    """How a design is named in the proofs' results (the paper's wording for the SRWNN)."""
    design = as_design(design)
    p = design.params
    if design.is_srwnn and design.plant.name.startswith("remus-yaw"):
        return f"N_w = {p.n_wavelets}, {p.gradient} gradient, {p.plant_split} split"
    chart = (" (on |E1| < pi, where the wrapped heading error is E1)"
             if design.plant.wrap_heading else "")
    return f"{design.network.name} on {design.plant.name}{chart}"


def proof_chart(design: Design) -> Design:
    """The design the symbolic proofs run on: a wrapped heading error unwrapped.

    A plant that wraps the heading error to (-pi, pi] (``PlantModel.wrap_heading``) makes
    eq. (12)'s E1 the ``atan2`` of its sine and cosine. On the chart |E1| < pi that is E1
    itself, so the proofs, which are statements about the error dynamics near the
    reference, are made there with the unwrapped E1; the results say so.
    """
    if not design.plant.wrap_heading:
        return design
    return design.replace(plant=design.plant.replace(wrap_heading=False))


def weight_names(design: Design | ControllerParams) -> list[str]:
    """Names of the entries of A: eq. (9)'s for the SRWNN, ``A[i]`` for a user network."""
    design = as_design(design)
    if design.is_srwnn:
        from srwnn.symbolic.networks.wavelet import ParameterLayout

        return ParameterLayout(2, design.params.n_wavelets).names()
    return [f"A[{i}]" for i in range(design.network.n_A)]


def _a_tilde_left(s: SympyClosedLoop) -> tuple[list[int], list[int]]:
    """Indices of the A_tilde coefficients of V3_dot that are not identically 0.

    Returns sympy's own (differentiating the translated V3_dot; A_tilde = A* - A_hat, so
    d/dA_tilde = d/dA* at fixed A_hat; a coefficient that still contains A* counts as left)
    and CasADi's (its Jacobian of the same graph), which must agree. Only when none is left
    is V3_dot free of A*, and so the slice A* = A_hat of ``s.expr`` exact.
    """
    E2 = s.sym["E2"]
    a_star = set(s.sym["A_star"])
    coefs = [sp.diff(s.expr["vdot3_any"], a) for a in s.sym["A_star"]]
    left = [i for i, c in enumerate(coefs) if c.free_symbols & a_star or not vanishes(c, E2)]
    left_ad = [i for i, c in enumerate(s.expr["coef_A_tilde"]) if not vanishes(c, E2)]
    return left, left_ad


def cancellation_check(
    params: Design | ControllerParams | None = None,
    *,
    adaptation: AdaptationHook | None = None,
    approximator: ca.Function | None = None,
    symbolic: tuple[str, ...] | None = None,
) -> ProofResult:
    """Prove that every A_tilde term of V3_dot cancels and the closed form holds.

    Parameters
    ----------
    params : Design or ControllerParams, optional
        Design. With ``beta == 0`` beta stays the number 0 (the sign controller).
    adaptation, approximator
        Hooks of :func:`srwnn.symbolic.laws.error_dynamics.closed_loop`; a wrong adaptation law
        must make this check fail.
    symbolic : tuple of str, optional
        Gains kept symbolic; all of them by default (``beta`` only if ``params.beta > 0``).

    Returns
    -------
    ProofResult
        ``figure`` (and ``value``) count the A_tilde coefficients that are not identically
        zero; ``detail`` names them.
    """
    params = as_design(params)
    beta = params.params.beta
    if symbolic is None:
        symbolic = ("k1", "k2", "lambda1", "lambda2") + (("beta",) if beta > 0 else ())
    s = sympy_closed_loop(params, symbolic=symbolic, adaptation=adaptation,
                          approximator=approximator)
    E2 = s.sym["E2"]
    left, left_ad = _a_tilde_left(s)
    agree = left == left_ad
    residual = s.expr["vdot3"] - claimed_vdot3(s)
    identity = vanishes(residual, E2)
    n_a = len(s.expr["coef_A_tilde"])
    passed = not left and identity and agree
    beta_txt = "beta symbolic" if "beta" in symbolic else f"beta = {beta:g}"
    names = weight_names(params)
    which = ", ".join(names[i] if i < len(names) else str(i) for i in left[:12])
    which += ", ..." if len(left) > 12 else ""
    detail = (
        f"{_design(params)}, gains {', '.join(symbolic) or 'numeric'} symbolic, {beta_txt}: "
        + ("every A_tilde term cancels and V3_dot equals the closed form exactly"
           if passed else
           f"{len(left)} of {n_a} A_tilde coefficients are not identically 0"
           + (f" (those of {which})" if left else "")
           + f"; closed form {'holds' if identity else 'does not hold'}")
        + ("" if agree else f"; CasADi's Jacobian leaves {len(left_ad)} (DISAGREES)")
    )
    return ProofResult(
        name=f"A_tilde cancellation ({_design(params)}, {beta_txt})",
        passed=passed,
        figure=f"{len(left)}/{n_a} A_tilde terms left",
        detail=detail,
        residual=sp.Integer(0) if identity else sp.expand(_normalise(residual)),
        value=float(len(left)),
    )


def alpha_lemma() -> ProofResult:
    """Prove ``E2 alpha - |E2| delta_u <= 0`` for every ``|alpha| <= delta_u`` (Assumption 4).

    Every admissible alpha is ``s delta_u`` with ``s`` in [-1, 1]; write ``s = 1 - q`` or
    ``s = q - 1`` with ``q`` in [0, 2] and split the sign of E2. In each case sympy decides
    the sign of the product of nonnegative symbols.
    """
    du = sp.Symbol("delta_u", nonnegative=True)
    e = sp.Symbol("e", positive=True)
    q = sp.Symbol("q", nonnegative=True)
    s = sp.Symbol("s", real=True)
    # E2 > 0 needs only s <= 1 (s = 1 - q), E2 < 0 only s >= -1 (s = q - 1); E2 = 0 is 0.
    cases = [
        sp.factor(sp.expand((E2 * s * du - sp.Abs(E2) * du).subs(s, sval)))
        for E2, sval in ((e, 1 - q), (-e, q - 1), (sp.Integer(0), s))
    ]
    ok = all(c.is_nonpositive for c in cases)
    return ProofResult(
        name="Assumption 4 lemma",
        passed=bool(ok),
        figure=f"{sum(bool(c.is_nonpositive) for c in cases)}/{len(cases)} cases <= 0",
        detail="E2 alpha - |E2| delta_u <= 0 whenever |alpha| <= delta_u (sign of E2 split)",
    )


def _bound_sympy(s: SympyClosedLoop, beta: object, dhat: sp.Expr | None = None) -> sp.Expr:
    """Translate :func:`vdot3_bound_function` with symbolic K1, K2 (and beta) into sympy.

    ``dhat`` replaces delta_u_hat (the closed loop's ``theta_u_hat^T Lambda_u`` by default).
    """
    gains = {"k1": ca.SX.sym("k1"), "k2": ca.SX.sym("k2")}
    dhat = s.expr["delta_u_hat"] if dhat is None else dhat
    inputs = [[s.sym["E1"]], [s.sym["E2"]], [dhat], [s.sym["k1"]], [s.sym["k2"]]]
    if beta != 0:
        gains["beta"] = ca.SX.sym("beta")
        inputs.append([s.sym["beta"]])
    f = vdot3_bound_function(ControllerParams(beta=0.0 if beta == 0 else 1.0), gains=gains)
    return function_to_sympy(f, inputs)[0][0, 0]


def bound_proofs(
    params: Design | ControllerParams | None = None, *,
    adaptation: AdaptationHook | None = None
) -> list[ProofResult]:
    """Prove the V3_dot bound, Theorem 1 for beta = 0, and what beta > 0 leaves (UUB).

    The identities are decided on the slice A* = A_hat, which is exact only because each
    proof first establishes that V3_dot does not depend on A* (no A_tilde term left).

    Parameters
    ----------
    params : Design or ControllerParams, optional
        Design (the paper's by default).
    adaptation : callable, optional
        Adaptation hook of :func:`srwnn.symbolic.laws.error_dynamics.closed_loop`; a wrong law
        must make these proofs fail.

    Returns
    -------
    list of ProofResult
        ``bound identity`` (beta symbolic), ``beta = 0`` (sign controller), ``beta > 0``
        (bound attained and above Theorem 1's, UUB).
    """
    params = as_design(params)
    out = []
    lemma = alpha_lemma()
    # beta > 0, symbolic: V3_dot = bound + (E2 alpha - |E2| delta_u)
    s = sympy_closed_loop(params.replace(beta=max(params.params.beta, 1.0)),
                          adaptation=adaptation)
    free = not _a_tilde_left(s)[0]
    y = s.sym
    E1, E2, beta = y["E1"], y["E2"], y["beta"]
    bound = _bound_sympy(s, beta)
    slack = E2 * y["alpha"] - sp.Abs(E2) * s.expr["delta_u"]
    ident = free and vanishes(s.expr["vdot3"] - bound - slack, E2)
    out.append(ProofResult(
        name=f"V3_dot bound ({_design(params)})",
        passed=ident and lemma.passed,
        figure="residual 0" if ident else (
            "residual nonzero" if free else "A_tilde terms left: no bound"),
        detail="V3_dot = -K1 E1^2 - K2 E2^2 + delta_u_hat beta |E2|/(|E2|+beta) "
        "+ (E2 alpha - |E2| delta_u), and the bracket is <= 0 under Assumption 4"
        + ("" if ident else ": the identity FAILED"),
    ))
    # beta = 0: the sign controller, Theorem 1's inequality
    s0 = sympy_closed_loop(params.replace(beta=0.0), symbolic=("k1", "k2", "lambda1", "lambda2"),
                           adaptation=adaptation)
    free0 = not _a_tilde_left(s0)[0]
    y0 = s0.sym
    theorem = -y0["k1"] * y0["E1"] ** 2 - y0["k2"] * y0["E2"] ** 2
    slack0 = y0["E2"] * y0["alpha"] - sp.Abs(y0["E2"]) * s0.expr["delta_u"]
    bound0 = _bound_sympy(s0, 0)
    ok0 = free0 and vanishes(s0.expr["vdot3"] - theorem - slack0, y0["E2"]) and vanishes(
        bound0 - theorem, y0["E2"])
    out.append(ProofResult(
        name=f"Theorem 1, beta = 0 ({_design(params)})",
        passed=ok0 and lemma.passed,
        figure="V3_dot <= -K1 E1^2 - K2 E2^2" if ok0 else "identity failed",
        detail="with the sign(E2) robust term, V3_dot = -K1 E1^2 - K2 E2^2 + (E2 alpha - "
        "|E2| delta_u) <= -K1 E1^2 - K2 E2^2 exactly",
    ))
    # beta > 0: the extra term is attained, positive, and bounded by delta_u_hat beta
    tight = free and vanishes(
        (s.expr["vdot3"] - bound).subs(y["alpha"], sp.sign(E2) * s.expr["delta_u"]), E2)
    # the same bound with delta_u_hat as a plain symbol, to decide signs with assumptions
    pb, pe, pd = (sp.Symbol(n, positive=True) for n in ("b", "e", "d"))
    nd = sp.Symbol("d", nonnegative=True)
    theorem = -y["k1"] * E1**2 - y["k2"] * E2**2
    extra = (_bound_sympy(s, beta, dhat=pd) - theorem).subs(beta, pb)
    positive = extra.has(pd) and all(
        sp.factor(extra.subs(E2, v)).is_positive for v in (pe, -pe)
    )
    uub_gap = (_bound_sympy(s, beta, dhat=nd) - (theorem + nd * beta)).subs(beta, pb)
    uub = all(
        sp.factor(sp.together(uub_gap.subs(E2, v))).is_nonpositive
        for v in (pe, -pe, sp.Integer(0))
    )
    okp = tight and positive and uub
    out.append(ProofResult(
        name=f"Theorem 1, beta > 0 ({_design(params)})",
        passed=okp,
        figure="bound attained, exceeds Theorem 1 by delta_u_hat beta |E2|/(|E2|+beta) > 0",
        detail="for beta > 0 the worst admissible alpha = delta_u sign(E2) attains the bound, "
        "which exceeds -K1 E1^2 - K2 E2^2 whenever delta_u_hat > 0 and E2 != 0: Theorem 1's "
        "inequality fails; V3_dot <= -K1 E1^2 - K2 E2^2 + delta_u_hat beta, which gives "
        "uniform ultimate boundedness of (E1, E2) at most, while delta_u_hat stays bounded"
        + ("" if okp else f" (tight={tight}, positive={positive}, uub={uub})"),
    ))
    return out


def theorem1_proofs(
    params: Design | ControllerParams | None = None,
    *,
    wavelets: tuple[int, ...] = PROOF_WAVELETS,
    gradients: tuple[str, ...] = PROOF_GRADIENTS,
) -> list[ProofResult]:
    """Run every exact proof: cancellation (beta symbolic and beta = 0) and the bounds.

    Each (N_w, gradient) pair of ``wavelets`` x ``gradients`` gets the cancellation proofs
    (a user's network: the design itself); the bound proofs run on ``params`` (the paper's
    design by default).
    """
    params = as_design(params)
    beta = max(params.params.beta, 1.0)
    variants = ([params.replace(n_wavelets=nw, gradient=grad) for nw in wavelets
                 for grad in gradients] if params.is_srwnn else [params])
    results = []
    for design in variants:
        results.append(cancellation_check(design.replace(beta=beta)))
        results.append(cancellation_check(design.replace(beta=0.0)))
    results.append(alpha_lemma())
    results.extend(bound_proofs(params))
    return results


THEOREM1_BOUND = (
    r"\dot V_3 \le -K_1 E_1^2 - K_2 E_2^2 + \hat\delta_u \frac{\beta |E_2|}{|E_2| + \beta}"
)


#: Verdicts per design content (:meth:`Design.key`); the design is kept beside its verdict so
#: that the ids in the key stay its own.
_VERDICTS: dict[tuple, tuple[tuple[bool, str], Design]] = {}


def _verdict(design: Design) -> tuple[bool, str]:
    key = design.key()
    if key not in _VERDICTS:
        p = design.params
        results = theorem1_proofs(design, wavelets=(p.n_wavelets,), gradients=(p.gradient,))
        failed = [r.name for r in results if not r.passed]
        if len(_VERDICTS) >= 8:
            _VERDICTS.pop(next(iter(_VERDICTS)))
        _VERDICTS[key] = ((not failed, "; ".join(failed)), design)
    return _VERDICTS[key][0]


def theorem1_verdict(params: Design | ControllerParams | None = None) -> dict[str, object]:
    """What Theorem 1 gives, as proved by sympy for the design ``params``.

    Returns
    -------
    dict
        ``beta_zero``, ``beta_positive`` (plain-language statements), ``bound`` (LaTeX),
        ``proved`` (whether every proof behind the statements passed), ``applies`` (which
        case the design's beta falls in).
    """
    params = as_design(params)
    proved, failed = _verdict(params)
    beta = params.params.beta
    applies = (
        "beta = 0: Theorem 1's inequality holds" if beta == 0 else
        f"beta = {beta:g} > 0: at most uniform ultimate boundedness; V3_dot < 0 is "
        "certain only outside K1 E1^2 + K2 E2^2 <= delta_u_hat beta |E2|/(|E2|+beta)"
    )
    return {
        "beta_zero": "With beta = 0 (robust term delta_u_hat sign(E2)) and |alpha| <= "
        "delta_u, V3_dot <= -K1 E1^2 - K2 E2^2 holds exactly: Theorem 1's inequality (31) "
        "is proved.",
        "beta_positive": "With beta > 0 the worst admissible alpha gives V3_dot = -K1 E1^2 - "
        "K2 E2^2 + delta_u_hat beta |E2|/(|E2|+beta), which is > -K1 E1^2 - K2 E2^2 whenever "
        "delta_u_hat > 0 and E2 != 0, so inequality (31) and the asymptotic stability "
        "claim do not follow; V3_dot <= -K1 E1^2 - K2 E2^2 + delta_u_hat beta gives at most "
        "uniform ultimate boundedness of (E1, E2), to a set that grows with delta_u_hat beta, "
        "and only while delta_u_hat stays bounded, which eq. (26) does not ensure (it never "
        "decreases).",
        "bound": THEOREM1_BOUND,
        "proved": proved,
        "applies": applies + ("" if proved else f" (FAILED: {failed})"),
    }


def paper_adaptation_laws(
    domega_dA: ca.SX, E2: ca.SX, Lambda_u: ca.SX, *, lambda1: object, lambda2: object
) -> tuple[ca.SX, ca.SX]:
    """Eqs. (25)-(26) as the paper prints them, typed: the oracle the derived laws must meet.

    ``A_hat_dot = lambda1 dOmega_hat/dA_hat E2`` and ``theta_u_hat_dot = lambda2 |E2|
    Lambda_u`` (the paper writes the second as a law for delta_u_hat). The product never runs
    these: its laws are solved from V3 (:func:`srwnn.symbolic.laws.adaptation.design_adaptation`).
    """
    return lambda1 * domega_dA * E2, lambda2 * ca.fabs(E2) * Lambda_u


def adaptation_hooks() -> dict[str, Callable[..., tuple[ca.SX, ca.SX]]]:
    """Deliberately wrong adaptation laws that the cancellation check must reject.

    ``flipped_sign``: ``-lambda1 dOmega_hat/dA_hat E2``; ``double_lambda1``: lambda1
    doubled in the law but not in V3; ``dropped_component``: the first gradient component
    set to 0.
    """

    def flipped(grad, E2, lam, *, lambda1, lambda2):
        return -lambda1 * grad * E2, lambda2 * ca.fabs(E2) * lam

    def doubled(grad, E2, lam, *, lambda1, lambda2):
        return 2 * lambda1 * grad * E2, lambda2 * ca.fabs(E2) * lam

    def dropped(grad, E2, lam, *, lambda1, lambda2):
        g = ca.vertcat(0, grad[1:])
        return lambda1 * g * E2, lambda2 * ca.fabs(E2) * lam

    return {"flipped_sign": flipped, "double_lambda1": doubled, "dropped_component": dropped}
