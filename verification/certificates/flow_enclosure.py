"""A rigorous enclosure of the yaw plant's flow over one sample with the rudder held.

The plant is ``psi_dot = r``, ``r_dot = F_r(r, delta) + d(t)`` with ``|d| <= D0 + D1 |r|``
(the paper's ``d_r = r sin(5 t)``: ``D0 = 0``, ``D1 = 1``; any disturbance of that size, in
any time course, is covered). ``F_r`` is the yaw-rate row of the design's own plant graph
(``plant.rhs``), evaluated in affine arithmetic; its derivative ``dF_r/dr`` comes from CasADi's
AD. Over each of ``m`` substeps of length ``h`` (first-order Taylor model with a Lagrange
remainder, Moore's a-priori enclosure for the remainder's range):

1. a priori: an interval ``R`` with ``r_k + [0, h] G(R) subset R``, ``G(R) = F_r(R, delta) +
   [-1, 1] (D0 + D1 |R|)``; then ``r(tau)`` stays in ``R`` on the substep (Picard);
2. ``r_{k+1} = r_k + h F_r(r_k, delta) + [-1,1] h (D0 + D1 max|R|)
   + [-1,1] h^2/2 max|F_r'(R)| max|G(R)|``
   (``F_r(r(tau)) = F_r(r_k) + F_r'(xi) (r(tau) - r_k)``, ``|r(tau) - r_k| <= tau max|G|``);
3. ``int r = h r_k + h^2/2 F_r(r_k, delta) + [-1,1] h^2/2 (D0 + D1 max|R|)
   + [-1,1] h^3/6 max|F_r'(R)| max|G(R)|``.

``r_k`` and ``delta`` are affine forms, so the map keeps its correlation with the cell and
the reference; only the remainders are private. The enclosure is of the exact ODE (not of
the RK4 the simulation uses).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.errors import SrwnnError
from srwnn.symbolic.plants.model import PlantModel
from srwnn.verification.certificates import affine as aa


class FlowEnclosureError(SrwnnError):
    """The a-priori enclosure did not close (the substep is too long for the rates)."""


@dataclass(frozen=True)
class YawFlow:
    """The yaw-rate row of a yaw plant and its derivative, as SX Functions.

    Attributes
    ----------
    rate : casadi.Function
        ``(r, delta) -> F_r``.
    slope : casadi.Function
        ``(r, delta) -> dF_r/dr`` (AD).
    """

    rate: ca.Function
    slope: ca.Function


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
    slope = ca.Function("yaw_slope", [r, d], [ca.jacobian(fr, r)], ["r", "delta"], ["dF_r"])
    return YawFlow(rate, slope)


def _box(lo: np.ndarray, hi: np.ndarray, k: int) -> aa.Affine:
    return aa.from_box(lo, hi, k, None)


def _range(f: ca.Function, r_lo: np.ndarray, r_hi: np.ndarray, d: aa.Affine, k: int
           ) -> tuple[np.ndarray, np.ndarray]:
    (out,), = aa.evaluate(f, [[_box(r_lo, r_hi, k)], [_box(d.lo, d.hi, k)]])
    return out.lo, out.hi


def enclose(flow: YawFlow, r0: aa.Affine, delta: aa.Affine, T: float, substeps: int,
            disturbance: tuple[float, float]) -> tuple[aa.Affine, aa.Affine, np.ndarray]:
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

    Raises
    ------
    FlowEnclosureError
        If an a-priori enclosure does not close in 30 widenings.
    """
    D0, D1 = disturbance
    h = T / substeps
    k = r0.g.shape[1]
    r, integral = r0, aa.constant(0.0, r0.c.size, k)
    r_abs = np.abs(r0.c) + r0.rad
    for _ in range(substeps):
        lo, hi = r.lo, r.hi
        g_lo, g_hi = _range(flow.rate, lo, hi, delta, k)
        grow = np.maximum(np.abs(g_lo), np.abs(g_hi)) + D0 + D1 * np.maximum(
            np.abs(lo), np.abs(hi))
        R_lo, R_hi = lo - 2 * h * grow, hi + 2 * h * grow
        for _attempt in range(30):
            g_lo, g_hi = _range(flow.rate, R_lo, R_hi, delta, k)
            dist = D0 + D1 * np.maximum(np.abs(R_lo), np.abs(R_hi))
            n_lo = lo + h * np.minimum(g_lo - dist, 0)
            n_hi = hi + h * np.maximum(g_hi + dist, 0)
            if np.all((n_lo >= R_lo) & (n_hi <= R_hi)):
                break
            R_lo = np.minimum(R_lo, n_lo) - (R_hi - R_lo) * 0.5
            R_hi = np.maximum(R_hi, n_hi) + (R_hi - R_lo) * 0.5
        else:
            raise FlowEnclosureError(
                f"the a-priori enclosure of r over a substep of {h:g} s did not close")
        s_lo, s_hi = _range(flow.slope, R_lo, R_hi, delta, k)
        slope = np.maximum(np.abs(s_lo), np.abs(s_hi))
        gmax = np.maximum(np.abs(g_lo), np.abs(g_hi)) + dist
        (f0,), = aa.evaluate(flow.rate, [[r], [delta]])
        r_next = aa.widen(aa.add(r, aa.scale(f0, h)), h * dist + h * h / 2 * slope * gmax)
        integral = aa.widen(
            aa.add(integral, aa.add(aa.scale(r, h), aa.scale(f0, h * h / 2))),
            h * h / 2 * dist + h ** 3 / 6 * slope * gmax)
        r_abs = np.maximum(r_abs, np.maximum(np.abs(R_lo), np.abs(R_hi)))
        r = r_next
    return r, integral, r_abs
