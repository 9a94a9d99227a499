"""The ultimate-bound arguments of the robust modifications and their closed forms c, b.

A modification names the argument that bounds its loop (``Modification.bound``,
:mod:`srwnn.symbolic.laws.modifications`); :data:`ARGUMENTS` holds each known argument: a
proof of ``V3_dot <= -c V3 + b`` (sigma, projection) or a disproof that any bound of that
form holds (e: its leakage vanishes with E2, so at ``E2 = 0`` V3_dot does not depend on
A_tilde while ``-c V3`` goes to minus infinity with it). A modification that names no known
argument has no proved bound, and the checks say so (:func:`missing_argument`) rather than
fail. The proof steps are :mod:`srwnn.verification.proofs.ultimate_bound`; the closed forms
here are what the steps prove, evaluated at the design's values and the stated
:class:`BoundAssumptions`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

from srwnn.symbolic.design import Design
from srwnn.symbolic.laws.modifications.projection import PROJECTION_D_MIN, PROJECTION_EPS
from srwnn.symbolic.params import MAX_GAIN
from srwnn.symbolic.validate import require_nonnegative


@dataclass(frozen=True)
class BoundAssumptions:
    """The stated bounds the ultimate bound is evaluated at.

    Attributes
    ----------
    psi_d_max, psi_d_dot_max : float
        ``|psi_d| <= P0`` and ``|psi_d_dot| <= P1`` (the paper's reference: 3 and 1.3).
    A_star_max : float
        ``||A*|| <= M`` (ideal network weights).
    theta_star_max : float
        ``||theta_u*|| <= Theta`` (ideal error-bound weights of Assumption 4).
    """

    psi_d_max: float = 3.0
    psi_d_dot_max: float = 1.3
    A_star_max: float = 2.0
    theta_star_max: float = 1.0

    def __post_init__(self) -> None:
        # capped like the gains: past MAX_GAIN the closed forms overflow (M = 1e308 was a
        # traceback), and a bound of a reference or weight that large is a typo
        for f in dataclasses.fields(self):
            value = require_nonnegative(f.name, getattr(self, f.name))
            if value > MAX_GAIN:
                raise ValueError(f"{f.name} must be at most {MAX_GAIN:g}, got {value!r}")
            object.__setattr__(self, f.name, value)


@dataclass(frozen=True)
class BoundArgument:
    """One ultimate-bound argument (the value of ``Modification.bound`` that names it).

    Attributes
    ----------
    name : str
    proves : bool
        A proof of ``V3_dot <= -c V3 + b`` (True) or a counterexample to every such bound.
    leakage : str
        The stated A_tilde / theta_tilde term the structure step checks: ``"constant"``
        (``c_A = sigma1 A_hat``, ``c_th = -sigma2 theta_hat``), ``"|E2|"`` (the same times
        ``|E2|``) or ``""`` (the modification's own rate change, not restated).
    symbolic : tuple of str
        The modification's settings kept symbolic in the structure step.
    operator : bool
        Whether a step checks the graph's rates against the typed operator
        (:mod:`srwnn.verification.oracles.modification_rates`).
    why : str
        For a disproof: why no bound of the form holds.
    """

    name: str
    proves: bool
    leakage: str = ""
    symbolic: tuple[str, ...] = ()
    operator: bool = False
    why: str = ""


#: The known arguments, by the name a modification declares in ``Modification.bound``.
ARGUMENTS: dict[str, BoundArgument] = {
    "sigma": BoundArgument("sigma", True, "constant", ("sigma1", "sigma2")),
    "projection": BoundArgument("projection", True, operator=True),
    "e": BoundArgument("e", False, "|E2|", ("sigma1", "sigma2"),
                       why="the e-modification's leakage vanishes with E2"),
}


def argument_of(design: Design) -> BoundArgument | None:
    """The argument the design's modification names, or None if it names no known one."""
    return ARGUMENTS.get(design.modification.bound)


def missing_argument(design: Design) -> str:
    """``""`` if the design's modification names a known argument, else the reason why no
    bound is checked: "no proved bound for modification X"."""
    if argument_of(design) is not None:
        return ""
    mod = design.modification
    named = (f"it names the argument {mod.bound!r}, which is not known" if mod.bound
             else "it names no ultimate-bound argument")
    return f"no proved bound for modification {mod.name!r} ({named})"


def sigma_conditions(k1: object, k2: object, l1: object, l2: object, s1: object,
                     s2: object, beta: object, *, max_: Callable[..., object] = max,
                     min_: Callable[..., object] = min) -> tuple[object, object]:
    """The sigma argument's side conditions: its rate ``c`` and the threshold of sigma2.

    ``c = min(K1, K2, lambda1 sigma1, lambda2 sigma2)`` and ``sigma2 >= 4 beta^2 q`` with
    ``q = max(1/K1, K1 + 1/(2 K2))``: the conditions under which every coefficient of step
    7's identity is nonnegative. Numbers by default; with sympy's ``Max``/``Min`` the same
    statement symbolically, which :mod:`srwnn.verification.proofs.side_conditions` proves
    equal to the conditions read off that identity.

    Returns
    -------
    c, threshold : number or sympy expression
    """
    c = min_(k1, k2, l1 * s1, l2 * s2)
    q = max_(1 / k1, k1 + 1 / (2 * k2))
    return c, 4 * beta**2 * q


def closed_forms(design: Design, bounds: BoundAssumptions) -> dict[str, object]:
    """c, b, the conditions and the text/LaTeX of the bound the design's argument proves.

    Raises
    ------
    ValueError
        If the design's modification names no argument that proves a bound.
    """
    arg = argument_of(design)
    if arg is None or not arg.proves:
        raise ValueError(missing_argument(design) or
                         f"no proved bound for modification {design.modification.name!r} "
                         f"({arg.why})")
    p, mod = design.params, design.modification
    k1, k2, l1, l2, beta = p.k1, p.k2, p.lambda1, p.lambda2, p.beta
    P0, P1, M, Th = (bounds.psi_d_max, bounds.psi_d_dot_max, bounds.A_star_max,
                     bounds.theta_star_max)
    if arg.name == "sigma":
        s1, s2 = mod.sigma1, mod.sigma2
        c, threshold = sigma_conditions(k1, k2, l1, l2, s1, s2, beta)
        # products, not powers: a float ** overflows with OverflowError, a product to inf
        b = (s1 * M * M / 2 + s2 * Th * Th / 2 + beta * beta * (1 + P0 * P0 + P1 * P1) / s2
             if s2 > 0 else math.inf)
        conds = {"c > 0 (sigma1, sigma2, lambda1, lambda2 > 0)": c > 0,
                 f"sigma2 >= 4 beta^2 max(1/K1, K1 + 1/(2 K2)) = {threshold:.4g}":
                 s2 >= threshold}
        text = ("c = min(K1, K2, lambda1 sigma1, lambda2 sigma2), b = sigma1 M^2/2 + "
                "sigma2 Theta^2/2 + beta^2 (1 + P0^2 + P1^2)/sigma2")
        latex = (r"c = \min(K_1, K_2, \lambda_1\sigma_1, \lambda_2\sigma_2),\quad "
                 r"b = \frac{\sigma_1 M^2}{2} + \frac{\sigma_2\Theta^2}{2} + "
                 r"\frac{\beta^2(1 + P_0^2 + P_1^2)}{\sigma_2}")
        return {"c": c, "b": b, "conditions": conds, "text": text, "latex": latex,
                "b0": None}
    # projection: the sets bound |theta_hat_i| <= theta_u_max and ||A_tilde||
    tm, MA = mod.theta_u_max, mod.weight_bound
    nd = len(design.approximator.positive)  # entries kept in [d_min, M_A] (1-D balls)
    c = min(k1, k2)
    bt2 = (beta * tm) * (beta * tm)
    b0 = beta * tm * (1 + P0 + P1) + bt2 * (1 + k1) * (1 + k1) / (2 * k1) + bt2 / (2 * k2)
    WA = M + math.sqrt(1 + nd) * MA
    WT = Th + math.sqrt(3) * tm
    b = b0 + c * WA * WA / (2 * l1) + c * WT * WT / (2 * l2) if l1 > 0 and l2 > 0 else math.inf
    inner = 1 / math.sqrt(1 + PROJECTION_EPS)
    conds = {"lambda1, lambda2 > 0": l1 > 0 and l2 > 0,
             f"||A*|| <= M_A / sqrt(1 + eps) = {MA * inner:.4g}": M <= MA * inner,
             f"|theta*_i| <= theta_u_max / sqrt(1 + eps) = {tm * inner:.4g}":
             Th <= tm * inner,
             f"d*_jk in the inner interval of [{PROJECTION_D_MIN}, M_A] (assumed)": True,
             "A_hat(0), theta_hat(0) in the projection sets (assumed)": True}
    text = ("c = min(K1, K2), b = b0 + c W_A^2/(2 lambda1) + c W_th^2/(2 lambda2), b0 = "
            "beta th_max (1 + P0 + P1) + beta^2 th_max^2 ((1+K1)^2/(2 K1) + 1/(2 K2)), "
            "W_A = M + sqrt(1 + n_d) M_A, W_th = Theta + sqrt(3) th_max")
    latex = (r"c = \min(K_1, K_2),\quad b = b_0 + \frac{c W_A^2}{2\lambda_1} + "
             r"\frac{c W_\theta^2}{2\lambda_2},\quad b_0 = \beta\bar\theta(1 + P_0 + P_1)"
             r" + \beta^2\bar\theta^2\Big(\frac{(1+K_1)^2}{2K_1} + \frac{1}{2K_2}\Big)")
    return {"c": c, "b": b, "conditions": conds, "text": text, "latex": latex, "b0": b0}


__all__ = ["ARGUMENTS", "BoundArgument", "BoundAssumptions", "argument_of", "closed_forms",
           "sigma_conditions",
           "missing_argument"]
