"""The AUV yaw plant of eqs. (2)-(5) and its split into nominal and uncertain parts.

    psi_dot = r,   r_dot = F(r) + B delta + d_r = F_bar + B_bar delta + Omega

with ``Omega = dF + dB delta + d_r`` (eq. 5). The REMUS 100 numbers come from Prestero's
coefficients (``../shared/reference/remus-prestero.md``): with sway neglected, at surge speed
``u0``,

    (I_zz - N_rdot) r_dot = N_ur u0 r + N_rr r|r| + N_uudr u0^2 dr.

Rudder sign: Prestero's ``dr > 0`` turns the nose to port; the paper assumes ``B > 0``, so the
command used throughout srwnn is ``delta = -dr`` (a positive command raises the yaw rate).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.plants.model import PlantModel, yaw_plant_model
from srwnn.symbolic.validate import require_positive

#: What the controller may know of the REMUS yaw plant (:func:`split_plant`); the REMUS
#: plant owns its split (``remus_yaw_plant(split)``), no other part of a design does.
PLANT_SPLITS = ("linear", "exact", "zero")

#: Prestero (2001) REMUS 100 yaw coefficients, SI units (see the reference file).
REMUS_COEFFICIENTS: dict[str, float] = {
    "I_zz": 3.45,
    "N_rdot": -4.88,
    "N_ur": -2.00,
    "N_rr": -94.0,
    "N_uudr": -6.15,
}

#: Nominal forward speed of REMUS 100, m/s.
REMUS_U0 = 1.54


@dataclass(frozen=True)
class YawModel:
    """Yaw-rate dynamics ``r_dot = f_linear r + f_quadratic r|r| + b delta``.

    Parameters
    ----------
    f_linear : float
        Linear yaw damping, 1/s.
    f_quadratic : float
        Cross-flow drag coefficient of ``r|r|``, 1/rad.
    b : float
        Rudder effectiveness B, rad/s^2 per rad of ``delta``; the paper's Assumption 3 needs
        ``b > 0``.
    """

    f_linear: float
    f_quadratic: float
    b: float

    def __post_init__(self) -> None:
        for name in ("f_linear", "f_quadratic"):
            val = getattr(self, name)
            if not isinstance(val, (int, float)) or not math.isfinite(val):
                raise ValueError(f"{name} must be a finite number, got {val!r}")
        require_positive("b", self.b)

    def F(self, r: object) -> object:
        """Drift term ``F(r)`` of eq. (3)."""
        return self.f_linear * r + self.f_quadratic * r * ca.fabs(r)


def remus_yaw_model(u0: float = REMUS_U0) -> YawModel:
    """Return the REMUS 100 yaw-only model at surge speed ``u0`` (m/s).

    At ``u0 = 1.54`` this is ``r_dot = -0.370 r - 11.28 r|r| + 1.751 delta``.
    """
    u0 = require_positive("u0", u0)
    c = REMUS_COEFFICIENTS
    inertia = c["I_zz"] - c["N_rdot"]
    return YawModel(
        f_linear=c["N_ur"] * u0 / inertia,
        f_quadratic=c["N_rr"] / inertia,
        b=-c["N_uudr"] * u0**2 / inertia,  # minus: delta = -dr
    )


@dataclass(frozen=True)
class Plant:
    """The actual yaw plant and the nominal model the controller knows.

    Parameters
    ----------
    actual : YawModel
        F, B of eq. (3), used to simulate.
    nominal : YawModel
        F_bar, B_bar of eq. (5), used by the control law (eq. 24).
    """

    actual: YawModel
    nominal: YawModel


def split_plant(name: str = "linear", actual: YawModel | None = None) -> Plant:
    """Split the actual model into the nominal part the controller knows and the rest.

    Parameters
    ----------
    name : {"linear", "exact", "zero"}
        ``"linear"`` (default): the controller knows the linear yaw model (damping and B);
        the cross-flow drag ``r|r|`` is the uncertainty. ``"exact"``: it knows F and B, so
        Omega is the disturbance alone. ``"zero"``: it knows only B (``F_bar = 0``).
    actual : YawModel, optional
        The plant; REMUS 100 at 1.54 m/s by default.

    Returns
    -------
    Plant
    """
    actual = remus_yaw_model() if actual is None else actual
    if name == "linear":
        nominal = YawModel(actual.f_linear, 0.0, actual.b)
    elif name == "exact":
        nominal = actual
    elif name == "zero":
        nominal = YawModel(0.0, 0.0, actual.b)
    else:
        raise ValueError(f"plant_split must be one of {PLANT_SPLITS}, got {name!r}")
    return Plant(actual=actual, nominal=nominal)


@functools.cache
def remus_yaw_plant(plant_split: str = "linear", u0: float | None = None) -> PlantModel:
    """The REMUS 100 yaw-only plant (eq. 3 from Prestero's coefficients) as a PlantModel.

    Parameters
    ----------
    plant_split : {"linear", "exact", "zero"}
        What the controller knows as F_bar, B_bar (:func:`split_plant`).
    u0 : float, optional
        Surge speed (m/s); REMUS 100's cruise speed 1.54 by default.

    Returns
    -------
    PlantModel
        ``kind = "remus-yaw"``, ``options = {"split": plant_split, "u0": u0}``.
    """
    if plant_split not in PLANT_SPLITS:
        raise ValueError(f"plant_split must be one of {PLANT_SPLITS}, got {plant_split!r}")
    split = split_plant(plant_split, None if u0 is None else remus_yaw_model(u0))
    return yaw_plant_model(split.actual, split.nominal, name=f"remus-yaw ({plant_split})",
                           x0=(2.0, 0.0), kind="remus-yaw",
                           options={"split": plant_split,
                                    "u0": REMUS_U0 if u0 is None else float(u0)})


def remus_split(plant: PlantModel) -> Plant:
    """The actual and nominal yaw models of a REMUS yaw plant (``kind == "remus-yaw"``).

    Raises
    ------
    ValueError
        For any other plant.
    """
    if plant.kind != "remus-yaw":
        raise ValueError(f"plant must be the REMUS yaw plant (kind 'remus-yaw'), got "
                         f"{plant.kind!r} ({plant.name})")
    return split_plant(str(plant.options["split"]), remus_yaw_model(float(plant.options["u0"])))


#: Angular frequency of the paper's disturbance ``d_r = r sin(5 t)``, rad/s.
PAPER_DISTURBANCE_OMEGA = 5.0


def paper_disturbance(t: object, r: object) -> object:
    """The paper's yaw disturbance ``d_r = r sin(5 t)`` (Section IV)."""
    return r * ca.sin(PAPER_DISTURBANCE_OMEGA * t)
