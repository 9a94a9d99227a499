"""A rigorous enclosure of the yaw plant's flow over one sample with the rudder held.

The plant is ``psi_dot = r``, ``r_dot = F(r, delta) + d(t)`` with ``|d| <= D0 + D1 |r|``
(the paper's ``d_r = r sin(5 t)``: ``D0 = 0``, ``D1 = 1``; any disturbance of that size, in
any time course, is covered). ``F`` is the yaw-rate row of the design's own plant graph
(``plant.rhs``), evaluated in affine arithmetic; ``F'`` and ``F''`` come from CasADi's AD
(``F'`` is Lipschitz for the REMUS drag ``r|r|``, so ``F''`` bounded almost everywhere is what
the remainder needs). Over each of ``m`` substeps of length ``h`` (a second-order Taylor model
in time with Lagrange remainders; Moore's a-priori enclosure for the remainders' ranges):

1. a priori: an interval ``R`` with ``r_k + [0, h] G(R) subset R``, ``G(R) = F(R, delta) +
   [-1, 1] D(R)``, ``D(R) = D0 + D1 max|R|``; ``r(tau)`` stays in ``R`` on the substep;
2. with ``F_k = F(r_k)``, ``S_k = F'(r_k)`` (affine forms), ``s = max|F'(R)|``,
   ``q = max|F''(R)|``, ``G = max|G(R)|``, ``D = D(R)``:
   ``r_{k+1} = r_k + h F_k + h^2/2 S_k F_k + [-1, 1] (h D + |S_k| (h^2/2 D + h^3/6 s G)
   + q G^2 h^3/6)``;
3. ``int r = h r_k + h^2/2 F_k + h^3/6 S_k F_k + [-1, 1] (h^2/2 D + |S_k| (h^3/6 D
   + h^4/24 s G) + q G^2 h^4/24)``

(expand ``F(r(tau)) = F_k + S_k (r(tau) - r_k) + F''(xi) (r(tau) - r_k)^2 / 2`` with
``r(tau) - r_k = tau F_k + rho(tau)``, ``|rho(tau)| <= s G tau^2 / 2 + D tau``). ``r_k`` and
``delta`` are affine forms, so the map keeps its correlation with the cell and the reference;
only the remainders are private. The enclosure is of the exact ODE (not of the RK4 the
simulation uses).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.plants.model import PlantModel
from srwnn.verification.certificates import affine as aa


@dataclass(frozen=True)
class YawFlow:
    """The yaw-rate row of a yaw plant and its derivative, as SX Functions.

    Attributes
    ----------
    rate : casadi.Function
        ``(r, delta) -> F``.
    slope : casadi.Function
        ``(r, delta) -> dF/dr`` (AD).
    curvature : casadi.Function
        ``(r, delta) -> d^2F/dr^2`` (AD).
    """

    rate: ca.Function
    slope: ca.Function
    curvature: ca.Function


def yaw_flow(plant: PlantModel) -> YawFlow:
    """The yaw row of ``plant`` if it is ``x = [psi, r]`` with ``psi_dot = r``.

    Raises
    ------
    ValueError
        A plant of another shape (more states, ``psi_dot != r``, a rate that depends on the
        heading or on time): the sampled certificate covers the yaw plant only.
    """
    if plant.n_states != 2:
        raise ValueError(f"plant must have the yaw state [psi, r] (2 states), got "
                         f"{plant.n_states} states ({plant.name})")
    x, d, t = ca.SX.sym("x", 2), ca.SX.sym("delta"), ca.SX.sym("t")
    xdot = plant.rhs(x, d, t)
    h = plant.heading(x)
    if not ca.is_equal(ca.simplify(h[0] - x[0]), ca.SX(0)) or not ca.is_equal(
            ca.simplify(h[1] - x[1]), ca.SX(0)):
        raise ValueError(f"plant {plant.name!r}: heading must be the state itself [psi, r]")
    if not ca.is_equal(ca.simplify(xdot[0] - x[1]), ca.SX(0)):
        raise ValueError(f"plant {plant.name!r}: psi_dot must equal r")
    if ca.depends_on(xdot[1], ca.vertcat(x[0], t)):
        raise ValueError(f"plant {plant.name!r}: the yaw rate's derivative depends on the "
                         "heading or on time; the sampled certificate needs r_dot(r, delta)")
    r = ca.SX.sym("r")
    fr = ca.substitute(xdot[1], ca.vertcat(x, t), ca.vertcat(0, r, 0))
    rate = ca.Function("yaw_rate", [r, d], [fr], ["r", "delta"], ["F_r"])
    dfr = ca.jacobian(fr, r)
    slope = ca.Function("yaw_slope", [r, d], [dfr], ["r", "delta"], ["dF"])
    curv = ca.Function("yaw_curvature", [r, d], [ca.jacobian(dfr, r)], ["r", "delta"],
                       ["d2F"])
    return YawFlow(rate, slope, curv)


def _range(f: ca.Function, r_lo: np.ndarray, r_hi: np.ndarray, d: aa.Affine, k: int
           ) -> tuple[np.ndarray, np.ndarray]:
    # an interval evaluation: its own two symbols, not the map's k
    (out,), = aa.evaluate(f, [[aa.from_box(r_lo, r_hi, 2, 0)], [aa.from_box(d.lo, d.hi, 2, 1)]])
    return out.lo, out.hi


def enclose(flow: YawFlow, r0: aa.Affine, delta: aa.Affine, T: float, substeps: int,
            disturbance: tuple[float, float], symbols: int | None = None
            ) -> tuple[aa.Affine, aa.Affine, np.ndarray]:
    """``r(T)``, ``int_0^T r`` and ``max |r|`` over the period (module docstring).

    Parameters
    ----------
    flow : YawFlow
    r0, delta : Affine
        Yaw rate at the sample and the held command (``N`` forms each).
    T : float
        Sample period.
    substeps : int
        Taylor substeps per period.
    disturbance : (D0, D1)
        ``|d| <= D0 + D1 |r|``.
    symbols : int, optional
        First of ``substeps`` unused noise symbols: substep ``j``'s remainder of ``r`` is put
        on symbol ``symbols + j``, so the plant's own contraction (``F' < 0``) shrinks it
        in the later substeps; without them the remainders are private (and can only grow).

    Cells whose a-priori enclosure does not close in 12 widenings get an infinite
    enclosure (the certificate then treats them as leaving the grid).
    """
    D0, D1 = disturbance
    h = T / substeps
    k = r0.g.shape[1]
    r, integral = r0, aa.constant(0.0, r0.c.size, k)
    r_abs = np.abs(r0.c) + r0.rad
    bad = np.zeros(r0.c.size, bool)
    for j in range(substeps):
        lo, hi = r.lo, r.hi
        g_lo, g_hi = _range(flow.rate, lo, hi, delta, k)
        grow = np.maximum(np.abs(g_lo), np.abs(g_hi)) + D0 + D1 * np.maximum(
            np.abs(lo), np.abs(hi))
        R_lo, R_hi = lo - 2 * h * grow, hi + 2 * h * grow
        closed = np.zeros(lo.size, bool)
        for _attempt in range(12):
            g_lo, g_hi = _range(flow.rate, R_lo, R_hi, delta, k)
            dist = D0 + D1 * np.maximum(np.abs(R_lo), np.abs(R_hi))
            n_lo = lo + h * np.minimum(g_lo - dist, 0)
            n_hi = hi + h * np.maximum(g_hi + dist, 0)
            closed = (n_lo >= R_lo) & (n_hi <= R_hi)
            if closed.all():
                break
            w = (R_hi - R_lo) * 0.1
            R_lo = np.where(closed, R_lo, np.minimum(R_lo, n_lo) - w)
            R_hi = np.where(closed, R_hi, np.maximum(R_hi, n_hi) + w)
        bad |= ~closed
        s_lo, s_hi = _range(flow.slope, R_lo, R_hi, delta, k)
        q_lo, q_hi = _range(flow.curvature, R_lo, R_hi, delta, k)
        sm = np.maximum(np.abs(s_lo), np.abs(s_hi))
        qm = np.maximum(np.abs(q_lo), np.abs(q_hi))
        gm = np.maximum(np.abs(g_lo), np.abs(g_hi)) + dist
        (f0,), = aa.evaluate(flow.rate, [[r], [delta]])
        (s0,), = aa.evaluate(flow.slope, [[r], [delta]])
        sk = np.maximum(np.abs(s0.lo), np.abs(s0.hi))
        sf = aa.mul(s0, f0)
        rem = (h * dist + sk * (h * h / 2 * dist + h ** 3 / 6 * sm * gm)
               + qm * gm * gm * h ** 3 / 6)
        r_next = aa.add(aa.add(r, aa.scale(f0, h)), aa.scale(sf, h * h / 2))
        r_next = (aa.widen(r_next, rem) if symbols is None
                  else aa.on_symbol(r_next, symbols + j, rem))
        step_int = aa.add(aa.add(aa.scale(r, h), aa.scale(f0, h * h / 2)),
                          aa.scale(sf, h ** 3 / 6))
        integral = aa.widen(aa.add(integral, step_int),
                            h * h / 2 * dist + sk * (h ** 3 / 6 * dist + h ** 4 / 24 * sm * gm)
                            + qm * gm * gm * h ** 4 / 24)
        r_abs = np.maximum(r_abs, np.maximum(np.abs(R_lo), np.abs(R_hi)))
        r = r_next
    # where the a-priori enclosure did not close, nothing is claimed: infinite radius
    r, integral = (aa.Affine(f.c, f.g, np.where(bad, np.inf, f.e)) for f in (r, integral))
    return r, integral, np.where(bad, np.inf, r_abs)
