"""What feeds the network: named input maps ``(heading [psi, r], ref) -> network input``.

The paper's SRWNN reads the absolute state ``(psi, r)`` (Section III). Once the heading wraps
(a real compass), absolute heading is a questionable input: the same vehicle state reads as
``psi`` and ``psi + 2 pi``. The maps here are design options (``Approximator.inputs``):

* ``psi-r``: the paper's ``(psi, r)``, ``psi`` as the plant's ``heading`` reports it.
* ``wpsi-r``: ``(wrap(psi), r)``: absolute heading as a compass reads it, in (-pi, pi]
  (jumps by 2 pi when the vehicle turns through south).
* ``e1-e2``: the error pair ``(E1, E2)`` of eqs. (12)-(14): ``E1 = psi - psi_d`` (wrapped to
  (-pi, pi] when the plant wraps), ``E2 = r - s``, ``s = -K1 E1 + psi_d_dot``; K1 comes from
  the design's params (the map is a small callable object built from them).
* ``e1-r``: ``(E1, r)``: wrap-invariant like the error pair, but keeps the yaw rate on which
  the unknown damping Omega of the yaw plant depends.
* ``r-delta_prev``: ``(r, delta_prev)``: the yaw rate and the previous rudder command, the
  signals Omega's unknown rudder gain and actuator lag act on; the controller keeps
  ``delta_prev`` as a state of its own (``aux``), carried in ``z`` and the C interface.
* ``v-r``: ``(v, r)``: the sway velocity and the yaw rate, the state of the sway-yaw
  coupling in Omega; ``v`` is measured (a named entry of the plant state,
  ``PlantModel.state_names``: a DVL's or a navigation filter's estimate), so the
  controller's ``x`` becomes ``[psi, r, v]`` (``SRWNN_N_X = 3`` in the C).

A map that needs a signal beyond ``[psi, r]`` says so by its ``measures`` attribute (the
signals after ``psi, r`` in the vector it is called with,
:mod:`srwnn.symbolic.laws.signals`).

Every map also states the box its inputs live in (:meth:`InputMap.box`), which the Gaussian
RBF baseline spreads its centres over.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.design import Design
from srwnn.symbolic.networks.approximator import (
    Approximator,
    heading_inputs,
    srwnn_approximator,
)
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.model import PlantModel

#: Input maps considered but not provided, and why (none since issue 17).
SKIPPED: dict[str, str] = {}


def wrap_angle(e: ca.SX) -> ca.SX:
    """``e`` wrapped to (-pi, pi] by ``atan2(sin e, cos e)`` (the control law's wrap)."""
    return ca.atan2(ca.sin(e), ca.cos(e))


class PaperInputs:
    """``(psi, r)``: the paper's network inputs (Section III)."""

    __name__ = "psi-r"

    def __call__(self, heading: ca.SX, ref: ca.SX) -> ca.SX:
        return heading

    def __repr__(self) -> str:
        return "PaperInputs(psi, r)"


class CompassInputs:
    """``(wrap(psi), r)``: the compass heading in (-pi, pi] and the yaw rate."""

    __name__ = "wpsi-r"

    def __call__(self, heading: ca.SX, ref: ca.SX) -> ca.SX:
        return ca.vertcat(wrap_angle(heading[0]), heading[1])

    def __repr__(self) -> str:
        return "CompassInputs(wrap(psi), r)"


@dataclass(frozen=True)
class ErrorInputs:
    """``(E1, E2)`` of eqs. (12)-(14) with the design's K1; E1 wrapped if ``wrap``.

    Parameters
    ----------
    k1 : float
        Backstepping gain K1 of the stabilising function ``s = -K1 E1 + psi_d_dot``.
    wrap : bool
        Wrap E1 to (-pi, pi] (the plant's ``wrap_heading``).
    """

    k1: float
    wrap: bool = False
    __name__ = "e1-e2"

    def __call__(self, heading: ca.SX, ref: ca.SX) -> ca.SX:
        E1 = heading[0] - ref[0]  # eq. (12)
        if self.wrap:
            E1 = wrap_angle(E1)
        s = -self.k1 * E1 + ref[1]  # eq. (14)
        return ca.vertcat(E1, heading[1] - s)


@dataclass(frozen=True)
class ErrorRateInputs:
    """``(E1, r)``: the heading error (wrapped if ``wrap``) and the measured yaw rate."""

    wrap: bool = False
    __name__ = "e1-r"

    def __call__(self, heading: ca.SX, ref: ca.SX) -> ca.SX:
        E1 = heading[0] - ref[0]
        if self.wrap:
            E1 = wrap_angle(E1)
        return ca.vertcat(E1, heading[1])


@dataclass(frozen=True)
class RudderRateInputs:
    """``(r, delta_prev)``: the yaw rate and the previous rudder command (kept by the
    controller)."""

    measures = ("delta_prev",)
    __name__ = "r-delta_prev"

    def __call__(self, heading: ca.SX, ref: ca.SX) -> ca.SX:
        return ca.vertcat(heading[1], heading[2])


@dataclass(frozen=True)
class SwayInputs:
    """``(v, r)``: the measured sway velocity and the yaw rate."""

    measures = ("v",)
    __name__ = "v-r"

    def __call__(self, heading: ca.SX, ref: ca.SX) -> ca.SX:
        return ca.vertcat(heading[2], heading[1])


#: Sway velocities the design is meant to see (the v extent of the RBF box), m/s.
V_EXTENT = 0.5


def rudder_extent(params: ControllerParams) -> float:
    """The rudder's range for the RBF box: its limit, or 45 deg without one."""
    return params.delta_max if math.isfinite(params.delta_max) else math.pi / 4


#: The box (lower, upper) of each input, from the reference envelope
#: ``(psi_lo, psi_hi, rate_max)`` and the design.
Box = tuple[tuple[float, float], tuple[float, float]]

#: Heading errors the design is meant to keep (the E1 extent of the RBF box), rad: 45 deg.
E1_EXTENT = math.pi / 4


@dataclass(frozen=True)
class InputMap:
    """A named network-input option.

    Parameters
    ----------
    name : str
        Registry name (``psi-r``, ``wpsi-r``, ``e1-e2``, ``e1-r``).
    labels : tuple of str
        Name of each input, for reports.
    make : callable
        ``(params, plant) -> inputs`` callable for :class:`Approximator`.
    extent : callable
        ``(params, plant, psi_lo, psi_hi, rate_max) -> Box``.
    """

    name: str
    labels: tuple[str, str]
    make: Callable[[ControllerParams, PlantModel], Callable[[ca.SX, ca.SX], ca.SX]]
    extent: Callable[..., Box]

    def inputs(self, params: ControllerParams, plant: PlantModel
               ) -> Callable[[ca.SX, ca.SX], ca.SX]:
        """The input callable of this map for a design's params and plant."""
        return self.make(params, plant)

    def box(self, params: ControllerParams, plant: PlantModel, psi_lo: float, psi_hi: float,
            rate_max: float) -> Box:
        """The box of the inputs for a reference envelope ``[psi_lo, psi_hi]``, ``|r| <=
        rate_max``."""
        return self.extent(params, plant, psi_lo, psi_hi, rate_max)


INPUT_MAPS: dict[str, InputMap] = {
    "psi-r": InputMap(
        "psi-r", ("psi", "r"), lambda p, pl: PaperInputs(),
        lambda p, pl, lo, hi, rm: ((lo, hi), (-rm, rm))),
    "wpsi-r": InputMap(
        "wpsi-r", ("wrap(psi)", "r"), lambda p, pl: CompassInputs(),
        lambda p, pl, lo, hi, rm: ((-math.pi, math.pi), (-rm, rm))),
    "e1-e2": InputMap(
        "e1-e2", ("E1", "E2"), lambda p, pl: ErrorInputs(p.k1, pl.wrap_heading),
        lambda p, pl, lo, hi, rm: ((-E1_EXTENT, E1_EXTENT),
                                   (-(rm + p.k1 * E1_EXTENT), rm + p.k1 * E1_EXTENT))),
    "e1-r": InputMap(
        "e1-r", ("E1", "r"), lambda p, pl: ErrorRateInputs(pl.wrap_heading),
        lambda p, pl, lo, hi, rm: ((-E1_EXTENT, E1_EXTENT), (-rm, rm))),
    "r-delta_prev": InputMap(
        "r-delta_prev", ("r", "delta_prev"), lambda p, pl: RudderRateInputs(),
        lambda p, pl, lo, hi, rm: ((-rm, rm), (-rudder_extent(p), rudder_extent(p)))),
    "v-r": InputMap(
        "v-r", ("v", "r"), lambda p, pl: SwayInputs(),
        lambda p, pl, lo, hi, rm: ((-V_EXTENT, V_EXTENT), (-rm, rm))),
}


def get_input_map(name: str) -> InputMap:
    """The input map ``name`` (see :data:`INPUT_MAPS`).

    Raises
    ------
    ValueError
        Unknown name, or one of :data:`SKIPPED` (the message gives the reason).
    """
    if name in SKIPPED:
        raise ValueError(f"input map {name!r} is not available: {SKIPPED[name]}")
    if name not in INPUT_MAPS:
        raise ValueError(f"input map must be one of {tuple(INPUT_MAPS)}, got {name!r}")
    return INPUT_MAPS[name]


def srwnn_on(input_map: str, params: ControllerParams, plant: PlantModel,
             n_wavelets: int | None = None, start: str = "paper") -> Approximator:
    """The SRWNN of eqs. (6)-(9) fed by ``input_map`` (the paper's initial-weight draw).

    Parameters
    ----------
    input_map : str
        A name of :data:`INPUT_MAPS`.
    params : ControllerParams
        Gives K1 (for ``e1-e2``).
    n_wavelets : int, optional
        N_w of the SRWNN (1 by default).
    plant : PlantModel
        Gives ``wrap_heading``.
    """
    imap = get_input_map(input_map)
    base = srwnn_approximator(1 if n_wavelets is None else n_wavelets, start=start)
    return base.replace(inputs=imap.inputs(params, plant),
                        name=f"{base.name}, inputs ({', '.join(imap.labels)})")


def with_input_map(design: Design, input_map: str) -> Design:
    """``design`` with its SRWNN (of the same N_w and gradient) fed by ``input_map``.

    ``psi-r`` on the paper's SRWNN returns the design itself (the paper's, bit for bit). Set
    the gains first: ``e1-e2`` freezes the design's K1.
    """
    if not isinstance(design, Design):
        raise ValueError(f"design must be a Design, got {design!r}")
    get_input_map(input_map)
    net = design.approximator
    if input_map == "psi-r" and net.family == "srwnn" and net.inputs is heading_inputs:
        return design
    n_wavelets = int(net.options.get("n_wavelets", 1)) if net.family == "srwnn" else 1
    start = str(net.options.get("start", "paper")) if net.family == "srwnn" else "paper"
    new = srwnn_on(input_map, design.params, design.plant, n_wavelets, start)
    return design.replace(approximator=new.replace(gradient=net.gradient if net.family ==
                                                   "srwnn" else new.gradient),
                          name=f"{design.name} [{input_map}]")
