"""``backstepping_design``: an order-n strict-feedback plant and gains to a Design.

The design's law is :class:`srwnn.symbolic.laws.strict_feedback.law.StrictFeedbackBackstepping`,
its ``approximator`` the steps' stack, its Lyapunov candidate V_n, no disturbance (give one
with ``design.replace(disturbance=...)``: it enters along the plant's
``disturbance_input``), no robust modification.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.laws.lyapunov import vn
from srwnn.symbolic.laws.strict_feedback.law import DSC_TAU, StrictFeedbackBackstepping
from srwnn.symbolic.laws.strict_feedback.steps import steps_of
from srwnn.symbolic.params import MAX_DELTA_MAX, ControllerParams
from srwnn.symbolic.plants.disturbance import PAPER_DISTURBANCE
from srwnn.symbolic.plants.remus_yaw import remus_split
from srwnn.symbolic.plants.strict_feedback import StrictFeedbackPlant


def default_params(plant: StrictFeedbackPlant) -> ControllerParams:
    """Table 1's T, learning rates and beta, with the plant's ``u_max`` as the limit.

    A ``u_max`` above pi/2 is not a rudder limit ControllerParams takes; the controller is
    then unsaturated and the plant still saturates at ``u_max``.
    """
    limit = plant.u_max if plant.u_max <= MAX_DELTA_MAX else math.inf
    return ControllerParams(delta_max=limit)


def backstepping_design(plant: StrictFeedbackPlant, gains: Sequence[float],
                        approximators: Mapping[int, object] | None = None,
                        params: ControllerParams | None = None, *,
                        derivatives: str = "exact", filter_tau: float = DSC_TAU,
                        name: str = "strict-feedback") -> Design:
    """The order-n adaptive backstepping design of ``plant`` (docs/strict-feedback.md).

    Parameters
    ----------
    plant : StrictFeedbackPlant
    gains : sequence of float
        K_1..K_n (> 0).
    approximators : dict, optional
        ``{step i (1-based): Approximator or casadi.Function}``: the network that learns
        step i's uncertainty, fed ``(x_1, ..., x_i)`` by default. None: every f is known.
    params : ControllerParams, optional
        T, lambda1 (weights), lambda2 (robust term), beta and the command limit
        ``delta_max`` (as u_max); :func:`default_params` of the plant by default. Its
        ``k1``, ``k2`` are the heading law's and are not read: the gains are ``gains``.
    derivatives : {"exact", "dsc"}
        The virtual controls' derivatives by AD, or dynamic surface control.
    filter_tau : float
        DSC's filter time constant (s).
    name : str

    Raises
    ------
    ValueError
        Naming the argument (a plant that is not a StrictFeedbackPlant, gains not one per
        step, a step key outside 1..n, a network that does not fit its step, ...).
    """
    if not isinstance(plant, StrictFeedbackPlant):
        raise ValueError(f"plant must be a StrictFeedbackPlant, got {type(plant).__name__}")
    if isinstance(gains, (str, bytes)) or not isinstance(gains, Sequence):
        raise ValueError(f"gains must be a list K_1..K_n, got {gains!r}")
    if len(gains) != plant.order:
        raise ValueError(f"gains must have {plant.order} entries (K_1..K_n, one per step), "
                         f"got {len(gains)}")
    if params is None:
        params = default_params(plant)
    elif not isinstance(params, ControllerParams):
        raise ValueError(f"params must be a ControllerParams, got {params!r}")
    law = StrictFeedbackBackstepping(tuple(gains), steps_of(approximators, plant.order),
                                     derivatives, filter_tau)
    return Design(params=params, plant=plant, approximator=law.stack, disturbance=None,
                  lyapunov=vn, name=name, law=law)


def paper_as_strict_feedback(plant_split: str = "linear", psi0: float = 2.0) -> Design:
    """The paper's design as the n = 2 case of the strict-feedback law.

    ``x = [psi, r]``: ``f_1 = 0``, ``g_1 = 1``, ``f_2 = F(r)``, ``g_2 = B``, the law knowing
    ``F_bar`` of the REMUS split; the SRWNN at step 2, Table 1's gains, the paper's
    disturbance, ``x0 = [psi0, 0]`` (the paper scenario's start). Its controller is eq.
    (24) with the laws of eqs. (25)-(26) (``srwnn.simulate`` gives :func:`paper_design`'s
    MSE; the tests compare the two).
    """
    paper = paper_design(plant_split)
    split = remus_split(paper.plant)
    act, nom = split.actual, split.nominal
    plant = StrictFeedbackPlant(
        [lambda x: 0.0, lambda x: act.F(x[1])], [lambda x: 1.0, lambda x: act.b],
        nominal_f=[lambda x: 0.0, lambda x: nom.F(x[1])], x0=[psi0, 0.0],
        name=f"remus-yaw as strict feedback ({plant_split})")
    design = backstepping_design(plant, [paper.params.k1, paper.params.k2],
                                 {2: paper.approximator}, params=paper.params,
                                 name="paper (n = 2 strict feedback)")
    return design.replace(disturbance=PAPER_DISTURBANCE)


__all__ = ["backstepping_design", "default_params", "paper_as_strict_feedback"]
