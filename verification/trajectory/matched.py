"""The matched case of the trajectory checks: a plant whose uncertainty is a known network.

With ``Omega = Omega_hat(x | A*)`` the optimal weights of eq. (21) are known, so
``A_tilde = A* - A_hat``, the remainder ``alpha`` of eq. (22) and V3 (eq. 27) are computable
at every instant of a run. For the SRWNN on the REMUS yaw plant the teacher is
:func:`srwnn.symbolic.plants.matched.teacher_plant` (a static SRWNN); any other design gets
:class:`MatchedPlant`: its own nominal model plus its own network with weights A*.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.numeric.initial import initial_weights
from srwnn.symbolic.controller import controller_layout
from srwnn.symbolic.design import Design as DesignObject
from srwnn.symbolic.design import as_design, is_recurrent
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.matched import teacher_plant
from srwnn.symbolic.plants.model import PlantModel, remus_yaw_plant
from srwnn.symbolic.scenarios.catalog import Scenario, paper_scenario
from srwnn.symbolic.scenarios.reference import reference_triple

#: Seed of the default teacher weights A* (the estimator's A_hat(0) uses ``seed``).
TEACHER_SEED = 12345


def require_truncated(params: DesignObject | ControllerParams) -> None:
    """The trajectory checks hold the memory sensitivity nowhere: truncated gradient only."""
    if is_recurrent(as_design(params)):
        raise ValueError(
            "gradient must be 'truncated' for the V3 trajectory checks, got "
            f"{as_design(params).params.gradient!r}"
        )


def on_paper_plant(design: DesignObject) -> bool:
    """The SRWNN on the REMUS yaw plant: the matched case is :func:`teacher_plant`'s."""
    return design.is_srwnn and design.plant is remus_yaw_plant(design.params.plant_split)


@dataclass(frozen=True)
class MatchedPlant:
    """The matched case of any design: its nominal model plus its own network as teacher.

    ``psi_dot = r``, ``r_dot = F_bar + B_bar delta + y(inputs(x, ref(t)), 0, A*)``: the
    network with the teacher weights ``A*`` and zero memory is the uncertainty Omega, so
    ``A_tilde``, ``alpha`` (eq. 22) and V3 are known along a run. Duck-types
    :class:`srwnn.symbolic.plants.matched.TeacherPlant` (``uncertainty``, ``plant_model``).
    """

    design: DesignObject
    A_star: tuple[float, ...]
    scenario: Scenario

    def omega(self, x: object, t: object) -> object:
        """The teacher's output at the heading ``x = [psi, r]`` and time ``t``."""
        net = self.design.network
        ref = reference_triple(t, self.scenario.heading)
        y, _, _ = net.function(net.inputs(x, ref), ca.DM.zeros(net.n_mem), ca.DM(self.A_star))
        return y

    def uncertainty(self, x: object, delta: object, d_r: object = 0, t: object = 0) -> object:
        """``Omega = y(x | A*) + d_r``."""
        return self.omega(x, t) + d_r

    def plant_model(self) -> PlantModel:
        """This plant as a :class:`PlantModel` (what rollouts take)."""
        plant = self.design.plant
        x, delta, t = ca.SX.sym("x", 2), ca.SX.sym("delta"), ca.SX.sym("t")
        r_dot = plant.nominal_F(x) + plant.nominal_B(x) * delta + self.omega(x, t)
        rhs = ca.Function("matched_rhs", [x, delta, t], [ca.vertcat(x[1], r_dot)],
                          ["x", "delta", "t"], ["x_dot"])
        heading = ca.Function("heading", [x], [x], ["x"], ["heading"])
        return PlantModel(rhs=rhs, heading=heading, nominal_F=plant.nominal_F,
                          nominal_B=plant.nominal_B, x0=(0.0, 0.0), name="matched teacher",
                          disturbance_input=(0.0, 1.0), heading_index=(0, 1),
                          wrap_heading=plant.wrap_heading)


def matched_case(params: DesignObject | ControllerParams, scenario: Scenario | None,
             A_star: object | None
             ) -> tuple[Scenario, object, np.ndarray, DesignObject]:
    """The matched case: scenario, teacher plant, ``A*`` and the design that runs on it.

    The SRWNN on the REMUS yaw plant gets :func:`teacher_plant` (a static SRWNN); any other
    design its own network as the teacher (:class:`MatchedPlant`), with ``A*`` drawn by the
    network's ``init`` from :data:`TEACHER_SEED` by default.
    """
    design = as_design(params)
    require_truncated(design)
    sc = paper_scenario(False) if scenario is None else scenario
    if on_paper_plant(design):
        lay = controller_layout(design.params)
        A_star = initial_weights(lay, TEACHER_SEED) if A_star is None else np.asarray(A_star)
        A_star = np.asarray(A_star, dtype=float).reshape(-1)
        return sc, teacher_plant(design.params, A_star), A_star, design
    if A_star is None:
        if design.network.init is None:
            raise ValueError(f"A_star must be given: approximator {design.network.name!r} "
                             "has no initial weight draw (init)")
        A_star = design.network.init(np.random.default_rng(TEACHER_SEED))
    A_star = np.asarray(A_star, dtype=float).reshape(-1)
    plant = MatchedPlant(design, tuple(A_star), sc)
    return sc, plant, A_star, design.replace(plant=plant.plant_model())
