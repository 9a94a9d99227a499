"""An interval certificate that the unforced REMUS plants dissipate energy at every speed.

With ``M`` symmetric, ``d/dt (1/2 nu^T M nu) = nu^T M nu_dot = nu^T F(nu)``: the power of
Prestero's force sums. With the hydrostatic terms removed (their power is the rate of the
potential, which only exchanges energy with the kinetic part; the sampled AD check in
:mod:`srwnn.verification.plants.checks` covers the full rate), every term of
``P(nu) = nu^T F(nu)`` is a product of three velocities or ``x|x|`` times a velocity. For
``u >= 0`` (forward motion, where Prestero's lift terms hold) ``P`` is positively homogeneous
of degree 3: ``P(lambda nu) = lambda^3 P(nu)``, ``lambda > 0``. So ``P < 0`` on the faces
``{u >= 0, ||nu||_inf = 1}`` proves ``P <= 0`` (zero only at rest) for every forward state, at
every speed. The faces are certified by branch and bound on python-flint ``arb`` balls
(outward rounding; the CasADi graph is translated exactly through sympy).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass

import casadi as ca
import numpy as np
import sympy as sp

from srwnn.symbolic.plants.remus6dof import forces
from srwnn.symbolic.plants.remus_coefficients import remus_coefficients
from srwnn.symbolic.plants.sway_yaw import sway_yaw_forces
from srwnn.verification.certificates.arb import Arb, arb_compile, interval
from srwnn.verification.proofs.sympy_bridge import function_to_sympy

CERTIFIED_PLANTS = ("sway-yaw", "6dof")


def power_function(plant: str = "6dof", coefficients: Mapping[str, float] | None = None
                   ) -> ca.Function:
    """``nu -> nu^T F(nu)`` of the unforced plant without hydrostatics.

    ``sway-yaw``: the free-surge horizontal model ``nu = [u, v, r]`` (Prestero's X equation
    with his sway and yaw equations); ``6dof``: ``nu = [u, v, w, p, q, r]``.
    """
    if plant not in CERTIFIED_PLANTS:
        raise ValueError(f"plant must be one of {CERTIFIED_PLANTS}, got {plant!r}")
    c = remus_coefficients(coefficients)
    m = c["m"]
    if plant == "6dof":
        c0 = dict(c, W=0.0, B=0.0)  # hydrostatics off; the mass m stays
        nu = ca.SX.sym("nu", 6)
        F = forces(c0, nu, ca.SX.zeros(6), 0.0, 0.0, thrust=False)
    else:
        nu = ca.SX.sym("nu", 3)
        u, v, r = nu[0], nu[1], nu[2]
        X = (c["X_uu"] * u * ca.fabs(u) + (c["X_vr"] + m) * v * r
             + (c["X_rr"] + m * c["x_g"]) * r**2)
        Y, N = sway_yaw_forces(c, u, v, r, 0.0)
        F = ca.vertcat(X, Y, N)
    return ca.Function("power", [nu], [ca.dot(nu, F)])


@dataclass(frozen=True)
class DissipationCertificate:
    """Result of :func:`certify_dissipation`.

    ``status``: ``"certified"`` (every face box of every part has ``P < 0``: ``passed``);
    ``"counterexample"`` (``counterexample`` is a state where the float power ``P >= 0``);
    ``"part-refuted"`` (a part is ``>= 0`` at ``counterexample`` but the whole power is not:
    the split proof fails, dissipation is not refuted); ``"exhausted"`` (budget or box size
    ran out).
    """

    plant: str
    n_boxes: int
    certified_boxes: int
    max_upper: float
    passed: bool
    status: str
    counterexample: tuple[float, ...] | None

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def _faces(syms: list[sp.Symbol]) -> list[list[tuple[float, float]]]:
    """Faces ``||x||_inf = 1`` of the box, ``u`` (when present, first) restricted to [0, 1]."""
    box = [(0.0, 1.0) if s.is_nonnegative else (-1.0, 1.0) for s in syms]
    faces = []
    for i, s in enumerate(syms):
        for sgn in ((1.0,) if s.is_nonnegative else (-1.0, 1.0)):
            f = list(box)
            f[i] = (sgn, sgn)
            faces.append(f)
    return faces


def split_power(expr: sp.Expr, u: sp.Symbol) -> list[sp.Expr]:
    """Split ``P`` into parts with disjoint velocities (``u`` shared), each homogeneous.

    Terms are grouped by the connected components of the other velocities that occur
    together; terms in ``u`` alone (the surge drag ``X_uu u^3``) are shared equally by the
    parts that contain ``u`` (so a part without ``u`` is a pure test of its own terms). Each part
    ``<= 0`` (zero only at rest) proves the sum is.
    """
    terms = sp.Add.make_args(sp.expand(expr))
    parent: dict[sp.Symbol, sp.Symbol] = {}

    def find(a: sp.Symbol) -> sp.Symbol:
        while parent.setdefault(a, a) != a:
            a = parent[a]
        return a

    for t in terms:
        others = sorted(t.free_symbols - {u}, key=str)
        for a in others:
            find(a)
        for a, b in zip(others, others[1:], strict=False):
            parent[find(a)] = find(b)
    roots = sorted({find(a) for a in parent}, key=str)
    parts = {r: sp.Integer(0) for r in roots}
    shared = sp.Integer(0)
    for t in terms:
        others = t.free_symbols - {u}
        if others:
            parts[find(next(iter(others)))] += t
        else:
            shared += t
    if not roots:
        return [shared]
    with_u = [r for r in roots if u in parts[r].free_symbols] or roots
    return [p + (shared / len(with_u) if r in with_u else 0) for r, p in parts.items()]


def _certify_part(expr: sp.Expr, syms: list[sp.Symbol], max_boxes: int, min_width: float
                  ) -> tuple[int, int, float, str, object]:
    """Branch and bound on the faces of one part; ``(evaluated, certified, max_upper,
    status, counterexample)`` with status ``"certified"``, ``"refuted"`` or ``"exhausted"``."""
    P = arb_compile(expr, syms)
    Pf = sp.lambdify(syms, expr, "math")
    stack = _faces(syms)
    evaluated = certified = 0
    max_upper = -np.inf
    while stack:
        if evaluated >= max_boxes:
            return evaluated, certified, max_upper, "exhausted", None
        box = stack.pop()
        evaluated += 1
        val = P([interval(lo, hi) if lo != hi else Arb(lo) for lo, hi in box])
        if val < 0:
            certified += 1
            max_upper = max(max_upper, float(val.upper()))
            continue
        widths = [hi - lo for lo, hi in box]
        k = int(np.argmax(widths))
        centre = [(lo + hi) / 2 for lo, hi in box]
        if Pf(*centre) >= 0:  # a real counterexample, not interval overestimation
            return evaluated, certified, max_upper, "refuted", dict(
                zip(map(str, syms), centre, strict=True))
        if widths[k] <= min_width:
            return evaluated, certified, max_upper, "exhausted", None
        lo, hi = box[k]
        mid = (lo + hi) / 2
        stack.append(box[:k] + [(lo, mid)] + box[k + 1:])
        stack.append(box[:k] + [(mid, hi)] + box[k + 1:])
    return evaluated, certified, max_upper, "certified", None


def certify_dissipation(plant: str = "6dof", coefficients: Mapping[str, float] | None = None,
                        *, max_boxes: int = 100_000, min_width: float = 1e-3
                        ) -> DissipationCertificate:
    """Prove ``nu^T F(nu) < 0`` on ``{u >= 0, ||nu||_inf = 1}`` (module docstring).

    The power is split into parts of disjoint velocities (:func:`split_power`; on Prestero's
    6-DOF model: roll ``p``; sway-yaw ``u, v, r``; heave-pitch ``u, w, q``, since the
    added-mass and rigid-body couplings cancel exactly), and each part's faces are certified
    by branch and bound.

    Parameters
    ----------
    max_boxes : int
        Budget of interval evaluations per part.
    min_width : float
        A box this small that is not certified ends the search (``exhausted``).
    """
    f = power_function(plant, coefficients)
    names = ["u", "v", "r"] if plant == "sway-yaw" else ["u", "v", "w", "p", "q", "r"]
    u = sp.Symbol("u", nonnegative=True)
    syms = [u] + [sp.Symbol(s, real=True) for s in names[1:]]
    expr = sp.expand(function_to_sympy(f, [syms])[0][0])
    total = certified = 0
    max_upper = -np.inf
    for part in split_power(expr, u):
        part_syms = [s for s in syms if s in part.free_symbols]
        ev, ce, mu, status, cex = _certify_part(part, part_syms, max_boxes, min_width)
        total, certified, max_upper = total + ev, certified + ce, max(max_upper, mu)
        if status != "certified":
            point = None if cex is None else tuple(float(cex.get(s, 0.0)) for s in names)
            if point is not None:
                status = "counterexample" if float(f(point)) >= 0 else "part-refuted"
            return DissipationCertificate(plant, total, certified, float(max_upper), False,
                                          status, point)
    return DissipationCertificate(plant, total, certified, float(max_upper), True,
                                  "certified", None)
