"""The matched case the trajectory checks run on: any design, one code path.

The plant is the design's own matched plant
(:func:`srwnn.symbolic.plants.matched.matched_plant`): its nominal model plus its own network
with teacher weights ``A*`` as the uncertainty Omega, so ``A_tilde = A* - A_hat``, the
remainder ``alpha`` of eq. (22) and V3 (eq. 27) are known at every instant of a run. ``A*`` is
the network's own initial-weight draw from :data:`TEACHER_SEED` unless given (for the paper's
SRWNN a static network: the draw's self-feedback weights are 0); the estimator's ``A_hat(0)``
is the draw from the run's ``seed``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.plants.matched import matched_plant, teacher_weights
from srwnn.symbolic.scenarios.catalog import Scenario, paper_scenario

#: Seed of the default teacher weights A* (the estimator's A_hat(0) uses the run's seed).
TEACHER_SEED = 12345


def require_truncated(design: Design) -> None:
    """The trajectory checks carry no memory sensitivity: the truncated gradient only.

    Raises
    ------
    ValueError
        Naming the gradient, for a design whose law carries ``dmem_dA``.
    """
    if require_design(design).approximator.recurrent:
        raise ValueError("gradient must be 'truncated' for the V3 trajectory checks, got "
                         f"{design.approximator.gradient!r}")


@dataclass(frozen=True)
class MatchedCase:
    """A design on its matched plant.

    Attributes
    ----------
    design : Design
        The design with its plant replaced by the matched plant (the controller, laws and
        nominal model are the design's own).
    scenario : Scenario
        Its reference drives the teacher's input map; its horizon the runs.
    A_star : numpy.ndarray
        The teacher weights.
    """

    design: Design
    scenario: Scenario
    A_star: np.ndarray


def matched_case(design: Design, scenario: Scenario | None = None,
                 A_star: object | None = None, horizon: float | None = None) -> MatchedCase:
    """The matched case of ``design``: the paper scenario without disturbance by default.

    Raises
    ------
    ValueError
        For a recurrent gradient, or a network without an initial draw and no ``A_star``.
    """
    design = require_design(design)
    require_truncated(design)
    sc = paper_scenario(False) if scenario is None else scenario
    if horizon is not None:
        sc = dataclasses.replace(sc, horizon=horizon)
    A = (teacher_weights(design, TEACHER_SEED) if A_star is None
         else np.asarray(A_star, dtype=float).reshape(-1))
    plant = matched_plant(design, A, sc.heading)
    return MatchedCase(design.replace(plant=plant), sc, np.asarray(plant.options["A_star"]))


__all__ = ["TEACHER_SEED", "MatchedCase", "matched_case", "require_truncated"]
