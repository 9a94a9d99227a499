"""The algebraic steps 3-7 of the ultimate-bound proof (issue 9), each checked by sympy.

Split from :mod:`srwnn.verification.proofs.ultimate_bound`, which states the chain and its
assumptions; here every step is an identity that sympy reduces to 0, or an inequality shown
as a sum of squares or a product of nonnegative symbols, with symbolic gains and sizes.
"""

from __future__ import annotations

import sympy as sp

from srwnn.verification.proofs.sympy_loop import vanishes


def _pos(name: str) -> sp.Symbol:
    return sp.Symbol(name, positive=True)


def _nn(name: str) -> sp.Symbol:
    return sp.Symbol(name, nonnegative=True)


def expands_to_zero(expr: sp.Expr) -> bool:
    """Whether ``expr`` expands to exactly 0 (a polynomial identity)."""
    return sp.expand(expr) == 0


# ---- steps 3-6: the algebra, with symbolic sizes and gains -----------------------------------

def sigma_identities(n_A: int) -> bool:
    """Step 3: the two completing-the-square identities of the sigma terms."""
    a_hat = sp.symbols(f"ah0:{n_A}", real=True)
    a_star = sp.symbols(f"as0:{n_A}", real=True)
    t_hat = sp.symbols("th0:3", real=True)
    t_star = sp.symbols("ts0:3", real=True)
    sg = _pos("sigma")

    def sq(v):
        return sum(vi**2 for vi in v)

    at = [s - h for s, h in zip(a_star, a_hat, strict=True)]
    tt = [h - s for h, s in zip(t_hat, t_star, strict=True)]
    one = expands_to_zero(sg * sum(a * h for a, h in zip(at, a_hat, strict=True))
                - sg / 2 * (sq(a_star) - sq(at) - sq(a_hat)))
    two = expands_to_zero(-sg * sum(a * h for a, h in zip(tt, t_hat, strict=True))
                + sg / 2 * (sq(tt) + sq(t_hat) - sq(t_star)))
    return one and two


def robust_term_steps() -> bool:
    """Step 4: the robust-term identity and ``delta_hat beta u <= beta sum |theta_i| L_i``."""
    E2 = sp.Symbol("E2", real=True)
    beta = _pos("beta")
    th = sp.symbols("t0:3", real=True)
    lam = sp.symbols("L0:3", nonnegative=True)
    star = sp.symbols("s0:3", real=True)
    dhat = sum(t * li for t, li in zip(th, lam, strict=True))
    du = sum(t * li for t, li in zip(star, lam, strict=True))
    lhs = (sp.Abs(E2) * du - dhat * E2**2 / (sp.Abs(E2) + beta)
           + (dhat - du) * sp.Abs(E2))
    ident = vanishes(lhs - dhat * beta * sp.Abs(E2) / (sp.Abs(E2) + beta), E2)
    # each term: beta |t| L - t L beta e/(e+beta) >= 0; split the sign of t, e = |E2| >= 0
    e, p = _nn("e"), _nn("p")
    ok = ident
    for tv in (p, -p):
        term = beta * sp.Abs(tv) * lam[0] - tv * lam[0] * beta * e / (e + beta)
        ok = ok and sp.factor(sp.together(term)).is_nonnegative is True
    return bool(ok)


def triangle_lemma() -> bool:
    """Step 5: ``(|a| + |b|)^2 - (a + b)^2 = 2 (|a||b| - ab) >= 0`` in every sign case."""
    p, q = _nn("p"), _nn("q")
    ok = True
    for a in (p, -p):
        for b in (q, -q):
            ok = ok and sp.expand((sp.Abs(a) + sp.Abs(b))**2 - (a + b)**2).is_nonnegative
    return bool(ok)


def young_sigma() -> tuple[bool, sp.Expr]:
    """Step 6 (sigma): ``Y - beta sum |theta_i| Lambda_bar_i`` is the stated sum of squares.

    Returns the identity's verdict and ``Y``.
    """
    k1, k2, beta, s2 = _pos("K1"), _pos("K2"), _nn("beta"), _pos("sigma2")
    a1, a2, p0, p1 = _nn("a1"), _nn("a2"), _nn("P0"), _nn("P1")
    t = sp.symbols("t1:4", nonnegative=True)
    L = beta * (t[0] + t[1] * (a1 + p0) + t[2] * (a2 + k1 * a1 + p1))
    Y = (k1 / 2 * a1**2 + k2 / 2 * a2**2 + beta**2 * (t[1]**2 / k1 + t[2]**2 * (k1 + 1 / (2 * k2)))
         + s2 / 4 * sum(ti**2 for ti in t) + beta**2 * (1 + p0**2 + p1**2) / s2)
    squares = ((sp.sqrt(k1) / 2 * a1 - beta * t[1] / sp.sqrt(k1))**2
               + (sp.sqrt(k1) / 2 * a1 - beta * sp.sqrt(k1) * t[2])**2
               + (sp.sqrt(k2 / 2) * a2 - beta * t[2] / sp.sqrt(2 * k2))**2
               + sum((sp.sqrt(s2) / 2 * ti - beta * ci / sp.sqrt(s2))**2
                     for ti, ci in zip(t, (1, p0, p1), strict=True)))
    return expands_to_zero(Y - L - squares), Y


def young_projection() -> bool:
    """Step 6 (projection): with ``|theta_i| <= theta_max`` the robust term's Young step."""
    k1, k2, beta, tm = _pos("K1"), _pos("K2"), _nn("beta"), _pos("theta_max")
    a1, a2, p0, p1 = _nn("a1"), _nn("a2"), _nn("P0"), _nn("P1")
    t = sp.symbols("t1:4", nonnegative=True)
    lam = (1, a1 + p0, a2 + k1 * a1 + p1)
    # |theta_i| <= theta_max: theta_max sum L_i - sum t_i L_i = sum (theta_max - t_i) L_i >= 0
    slack = sp.symbols("u1:4", nonnegative=True)
    mono = sp.expand(sum((tm - ti) * li for ti, li in zip(t, lam, strict=True)).subs(
        {ti: tm - ui for ti, ui in zip(t, slack, strict=True)})).is_nonnegative
    L = beta * tm * sum(lam)
    Y = (k1 / 2 * a1**2 + k2 / 2 * a2**2 + beta * tm * (1 + p0 + p1)
         + beta**2 * tm**2 * (1 + k1)**2 / (2 * k1) + beta**2 * tm**2 / (2 * k2))
    squares = ((sp.sqrt(k1 / 2) * a1 - beta * tm * (1 + k1) / sp.sqrt(2 * k1))**2
               + (sp.sqrt(k2 / 2) * a2 - beta * tm / sp.sqrt(2 * k2))**2)
    return bool(mono) and expands_to_zero(Y - L - squares)


def projection_lemma() -> bool:
    """``(theta - theta*)^T (Proj(theta, y) - y) <= 0`` and the outer set's invariance.

    In the active case (f > 0, y^T grad f > 0) ``Proj - y = -grad f (grad f^T y) f /
    ||grad f||^2`` and ``grad f = 2 (1 + eps) u / (eps h^2)`` (u = theta - c), so the product
    is ``-(2 (1 + eps)/(eps h^2)) u^T (u - u*) (grad f^T y) f / ||grad f||^2``; with
    ``u^T (u* - u) = (||u*||^2 - ||u||^2 - ||u* - u||^2) / 2`` (an identity on vectors),
    ``||u||^2 = h^2/(1+eps) + s`` (f > 0, s > 0) and ``||u*||^2 = h^2/(1+eps) - r`` (theta* in
    the inner set, r >= 0) the bracket is ``-(s + r + D)/2 < 0``. Invariance:
    ``grad f^T Proj = grad f^T y (1 - f) <= 0`` once ``f >= 1``.
    """
    n = 3
    u = sp.symbols("u0:3", real=True)
    us = sp.symbols("v0:3", real=True)
    dot = sum(a * (b - a) for a, b in zip(u, us, strict=True))
    sq = sum(a**2 for a in u)
    sqs = sum(b**2 for b in us)
    sqd = sum((b - a)**2 for a, b in zip(u, us, strict=True))
    ident = expands_to_zero(dot - (sqs - sq - sqd) / 2)
    h, eps, s, r, D = _pos("h"), _pos("eps"), _pos("s"), _nn("r"), _nn("D")
    bracket = ((h**2 / (1 + eps) - r) - (h**2 / (1 + eps) + s) - D) / 2
    neg = sp.simplify(bracket).is_negative
    yg, f, gg = _pos("yg"), _pos("f"), _pos("gg")
    product = (2 * (1 + eps) / (eps * h**2)) * bracket * yg * f / gg  # (theta-theta*)^T(...)
    signed = sp.simplify(product).is_nonpositive
    # invariance identity on a generic gradient and y
    grad = sp.symbols("g0:3", real=True)
    yv = sp.symbols("y0:3", real=True)
    fs = sp.Symbol("f", real=True)
    gy = sum(a * b for a, b in zip(grad, yv, strict=True))
    g2 = sum(a**2 for a in grad)
    proj = [yi - gi * gy * fs / g2 for yi, gi in zip(yv, grad, strict=True)]
    inv = sp.simplify(sum(gi * pi for gi, pi in zip(grad, proj, strict=True))
                      - gy * (1 - fs)) == 0
    del n
    return bool(ident and neg and signed and inv)


#: The squared quantities of step 7's identity, whose coefficients must be nonnegative.
FINAL_SQUARES = ("a1", "a2", "nAt", "nAh", "nTt", "t1", "t2", "t3")


def final_terms(mod: str) -> dict[str, object]:
    """Step 7's identity: ``-c V3 + b - bound = claim``, its parts as sympy expressions.

    Returns
    -------
    dict
        ``lhs`` (``-c V3 + b - bound``), ``claim`` (a combination of squares whose
        coefficients must be nonnegative), ``squares`` (``{name: symbol}``, the claim's
        squared quantities of :data:`FINAL_SQUARES`: ``a1, a2, t_i`` enter squared, the
        squared norms ``nAt, nAh, nTt`` as they are) and ``symbols`` (gains and settings
        by name: ``c, K1, K2, lambda1, lambda2, beta`` and, for sigma, ``sigma1, sigma2``).
    """
    c, k1, k2, l1, l2 = (_pos(n) for n in ("c", "K1", "K2", "lambda1", "lambda2"))
    beta, a1, a2 = _nn("beta"), _nn("a1"), _nn("a2")
    nAt, nAh, nTt = _nn("nAt"), _nn("nAh"), _nn("nTt")  # squared norms
    t = sp.symbols("t1:4", nonnegative=True)
    V3 = a1**2 / 2 + a2**2 / 2 + nAt / (2 * l1) + nTt / (2 * l2)
    if mod == "sigma":
        s1, s2, M, Th, B = _pos("sigma1"), _pos("sigma2"), _nn("M"), _nn("Theta"), _nn("B")
        b = s1 * M**2 / 2 + s2 * Th**2 / 2 + B
        bound = (-k1 * a1**2 / 2 - k2 * a2**2 / 2 - s1 / 2 * nAt - s1 / 2 * nAh
                 - s2 / 2 * nTt + beta**2 * (t[1]**2 / k1 + t[2]**2 * (k1 + 1 / (2 * k2)))
                 - s2 / 4 * sum(ti**2 for ti in t) + b)
        claim = ((k1 - c) * a1**2 / 2 + (k2 - c) * a2**2 / 2 + (s1 - c / l1) * nAt / 2
                 + s1 * nAh / 2 + (s2 - c / l2) * nTt / 2 + s2 / 4 * t[0]**2
                 + (s2 / 4 - beta**2 / k1) * t[1]**2
                 + (s2 / 4 - beta**2 * (k1 + 1 / (2 * k2))) * t[2]**2)
    else:
        b0, WA, WT = _nn("b0"), _nn("W_A"), _nn("W_th")
        b = b0 + c * WA**2 / (2 * l1) + c * WT**2 / (2 * l2)
        bound = -k1 * a1**2 / 2 - k2 * a2**2 / 2 + b0
        claim = ((k1 - c) * a1**2 / 2 + (k2 - c) * a2**2 / 2 + c * (WA**2 - nAt) / (2 * l1)
                 + c * (WT**2 - nTt) / (2 * l2))
    names = {"c": c, "K1": k1, "K2": k2, "lambda1": l1, "lambda2": l2, "beta": beta}
    if mod == "sigma":
        names.update(sigma1=s1, sigma2=s2)
    squares = {"a1": a1, "a2": a2, "nAt": nAt, "nAh": nAh, "nTt": nTt, "t1": t[0],
               "t2": t[1], "t3": t[2]}
    return {"lhs": -c * V3 + b - bound, "claim": claim, "squares": squares,
            "symbols": names}


def final_identity(mod: str) -> bool:
    """Step 7: ``-c V3 + b - bound`` = the stated nonnegative combination (symbolic)."""
    terms = final_terms(mod)
    return expands_to_zero(terms["lhs"] - terms["claim"])
