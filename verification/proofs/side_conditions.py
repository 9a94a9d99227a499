"""The side conditions of an ultimate bound, proved equal to what its identity needs (issue 20).

Step 7 of the sigma argument (:func:`srwnn.verification.proofs.bound_algebra.final_terms`)
writes ``-c V3 + b - bound`` as a combination of squares; the bound follows where every
coefficient is nonnegative. Those coefficients are read off the identity here, by sympy:
each one that falls with ``c`` bounds ``c`` above, each one that rises with ``sigma2`` (and
not with ``c``) bounds ``sigma2`` below, every other must be nonnegative by the symbols'
signs. The conditions the bound is evaluated with
(:func:`srwnn.verification.proofs.bound_forms.sigma_conditions`, typed as the readable
statement ``c = min(K1, K2, lambda1 sigma1, lambda2 sigma2)``, ``sigma2 >= 4 beta^2
max(1/K1, K1 + 1/(2 K2))``) must equal ``Min`` and ``Max`` of those bounds for every value
of the symbols, a piecewise identity decided by case splits
(:func:`srwnn.verification.proofs.piecewise.decide_zero`). A condition typed weaker (a
dropped ``1/(2 K2)``) or stronger is refuted with a point where the two differ.
"""

from __future__ import annotations

import sympy as sp

from srwnn.verification.proofs.bound_algebra import final_terms
from srwnn.verification.proofs.bound_forms import sigma_conditions
from srwnn.verification.proofs.piecewise import decide_zero


def affine(expr: sp.Expr, x: sp.Symbol) -> bool:
    """Whether ``expr`` is affine in ``x`` (and depends on it)."""
    slope = sp.diff(expr, x)
    return slope != 0 and not slope.has(x)


def root(expr: sp.Expr, x: sp.Symbol) -> sp.Expr:
    """The root in ``x`` of an expression affine in ``x``."""
    return sp.simplify(-expr.subs(x, 0) / sp.diff(expr, x))


def identity_conditions(mod: str = "sigma") -> dict[str, object]:
    """The conditions step 7's identity needs, read off its coefficients.

    Returns
    -------
    dict
        ``c_max`` (``Min`` of the upper bounds on c), ``sigma2_min`` (``Max`` of the lower
        bounds on sigma2; 0 if none), ``unsigned`` (coefficients of neither kind whose sign
        the assumptions do not give), ``symbols`` (of :func:`final_terms`, with beta > 0).
    """
    terms = final_terms(mod)
    y = dict(terms["symbols"])
    beta = sp.Symbol("beta_positive", positive=True)  # beta = 0 needs no condition
    claim = sp.expand(terms["claim"].subs(y["beta"], beta))
    y["beta"] = beta
    c, s2 = y["c"], y.get("sigma2")
    poly = sp.Poly(claim, *terms["squares"].values())
    c_bounds, s2_bounds, unsigned = [], [], []
    for coef in poly.coeffs():
        if coef.is_nonnegative:
            continue
        if coef.has(c) and affine(coef, c) and sp.diff(coef, c).is_negative:
            c_bounds.append(root(coef, c))
        elif s2 is not None and affine(coef, s2) and sp.diff(coef, s2).is_positive:
            s2_bounds.append(root(coef, s2))
        else:
            unsigned.append(coef)
    return {"c_max": sp.Min(*c_bounds), "sigma2_min": sp.Max(*s2_bounds) if s2_bounds else 0,
            "unsigned": unsigned, "symbols": y}


def side_conditions_hold(mod: str = "sigma") -> tuple[bool, str]:
    """Whether the typed side conditions equal those of the identity, for every value.

    Returns
    -------
    ok : bool
    detail : str
        What was decided, or the point where the typed condition and the identity's differ.
    """
    need = identity_conditions(mod)
    y = need["symbols"]
    c_typed, s2_typed = sigma_conditions(y["K1"], y["K2"], y["lambda1"], y["lambda2"],
                                         y["sigma1"], y["sigma2"], y["beta"],
                                         max_=sp.Max, min_=sp.Min)
    d = decide_zero([c_typed - need["c_max"], s2_typed - need["sigma2_min"]])
    if need["unsigned"]:
        return False, (f"{len(need['unsigned'])} coefficients of step 7 have no sign: "
                       + ", ".join(sp.sstr(u) for u in need["unsigned"][:3]))
    if d.verdict == "proved":
        return True, (f"c = {sp.sstr(need['c_max'])} and sigma2 >= "
                      f"{sp.sstr(need['sigma2_min'])}, exactly the typed conditions "
                      f"({d.cases} cases)")
    if d.verdict == "disproved":
        return False, ("the typed conditions differ from the identity's (c <= "
                       f"{sp.sstr(need['c_max'])}, sigma2 >= {sp.sstr(need['sigma2_min'])}) "
                       f"at {d.witness}")
    return False, f"undecided: {d.why}"


__all__ = ["affine", "identity_conditions", "root", "side_conditions_hold"]
