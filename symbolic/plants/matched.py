"""The matched case: a plant whose uncertainty is itself an SRWNN (a "teacher").

With ``Omega(x) = Omega_hat(x | A*)``, ``theta* = 0`` (a static wavelet network, so Omega is a
function of ``x`` alone as eq. (21) assumes) and an exact nominal model (``F_bar = F``,
``B_bar = B``: the plant is the controller's nominal model plus the teacher), the optimal
weights ``A*`` of eq. (21) are known, so ``A~ = A* - A_hat``, the remainder ``alpha`` of
eq. (22) and ``V3`` of eq. (27) can be computed along any trajectory.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.controller import controller_layout
from srwnn.symbolic.design import as_design
from srwnn.symbolic.networks.wavelet import ParameterLayout, srwnn_expressions
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.remus_yaw import YawModel, split_plant


@dataclass(frozen=True)
class TeacherPlant:
    """Yaw plant ``r_dot = F_bar(r) + B_bar delta + Omega_hat(x | A*) + d_r``.

    Duck-types :class:`srwnn.symbolic.plants.remus_yaw.Plant` (``actual``, ``nominal``, ``rhs``,
    ``uncertainty``) so the rollout machinery integrates it unchanged.

    Parameters
    ----------
    nominal : YawModel
        The controller's model, which here is also the plant's known part.
    A_star : tuple of float
        Teacher weights in the order of eq. (9); their ``theta`` block must be 0.
    layout : ParameterLayout
        Layout of ``A_star``.

    Raises
    ------
    ValueError
        If ``A_star`` has the wrong length, is not finite, has a non-zero ``theta_jk`` or a
        zero dilation ``d_jk``.
    """

    nominal: YawModel
    A_star: tuple[float, ...]
    layout: ParameterLayout

    def __post_init__(self) -> None:
        A = np.asarray(self.A_star, dtype=float).reshape(-1)
        if A.size != self.layout.size or not np.all(np.isfinite(A)):
            raise ValueError(
                f"A_star must be {self.layout.size} finite numbers, got {list(self.A_star)!r}"
            )
        groups = self.layout.unpack(A)
        if np.any(groups["theta"] != 0):
            raise ValueError(
                f"A_star theta must be 0 (a static teacher), got {groups['theta'].tolist()!r}"
            )
        if np.any(groups["d"] == 0):
            raise ValueError(f"A_star d must be non-zero, got {groups['d'].tolist()!r}")
        object.__setattr__(self, "A_star", tuple(float(v) for v in A))

    @property
    def actual(self) -> YawModel:
        """The known part of the plant (equal to the nominal model: F_bar = F, B_bar = B)."""
        return self.nominal

    def omega(self, x: object) -> object:
        """The teacher's output ``Omega_hat(x | A*)`` (eqs. 6-8 with zero memory)."""
        x = ca.vertcat(x[0], x[1]) if not isinstance(x, (ca.SX, ca.MX)) else x
        mem = ca.DM.zeros(self.layout.n_pairs)
        y, _ = srwnn_expressions(x, mem, ca.DM(self.A_star), self.layout)
        return y

    def rhs(self, x: object, delta: object, d_r: object = 0) -> object:
        """State derivative ``[r, F_bar + B_bar delta + Omega(x) + d_r]``."""
        r = x[1]
        return ca.vertcat(r, self.nominal.F(r) + self.nominal.b * delta + self.omega(x) + d_r)

    def uncertainty(self, x: object, delta: object, d_r: object = 0) -> object:
        """``Omega = Omega_hat(x | A*) + d_r`` (eq. 5 with dF = dB = 0 beyond the teacher)."""
        return self.omega(x) + d_r

    def plant_model(self) -> PlantModel:
        """This plant as a :class:`srwnn.symbolic.design.PlantModel` (what rollouts take)."""
        x = ca.SX.sym("x", 2)
        delta = ca.SX.sym("delta")
        t = ca.SX.sym("t")
        rhs = ca.Function("teacher_rhs", [x, delta, t], [self.rhs(x, delta)],
                          ["x", "delta", "t"], ["x_dot"])
        heading = ca.Function("heading", [x], [x], ["x"], ["heading"])
        nominal_F = ca.Function("nominal_F", [x], [self.nominal.F(x[1])], ["heading"],
                                ["F_bar"])
        nominal_B = ca.Function("nominal_B", [x], [ca.SX(self.nominal.b)], ["heading"],
                                ["B_bar"])
        return PlantModel(rhs=rhs, heading=heading, nominal_F=nominal_F, nominal_B=nominal_B,
                          x0=(0.0, 0.0), name="teacher", disturbance_input=(0.0, 1.0),
                          heading_index=(0, 1))


def teacher_plant(params: ControllerParams, A_star: object) -> TeacherPlant:
    """The matched-case plant for the controller of ``params``.

    Parameters
    ----------
    params : ControllerParams
        Its ``plant_split`` fixes the nominal model the controller (and so the plant) uses;
        its ``n_wavelets`` the teacher's size.
    A_star : array_like
        Teacher weights (eq. 9 order), ``theta`` block zero.

    Returns
    -------
    TeacherPlant
    """
    design = as_design(params)
    if not design.is_srwnn or design.plant.n_states != 2:
        raise ValueError("teacher_plant needs a design with the SRWNN on the yaw plant")
    nominal = split_plant(design.params.plant_split).nominal
    layout = controller_layout(design.params)
    return TeacherPlant(nominal, tuple(np.asarray(A_star, dtype=float).reshape(-1)), layout)


def taylor_remainder(
    omega: ca.SX, omega_hat: ca.SX, domega_dA: ca.SX, A_hat: ca.SX, A_star: ca.SX
) -> ca.SX:
    """``alpha = Omega - Omega_hat(x | A_hat) - A~^T dOmega_hat/dA_hat``, eq. (22).

    In the matched case ``Omega`` is the teacher and ``eps_1 = 0``, so ``alpha`` is the
    high-order term ``H(A*, A_hat)`` of the Taylor expansion (plus the memory's effect).
    """
    return omega - omega_hat - ca.dot(A_star - A_hat, domega_dA)
