"""A nominal yaw model from data: Nomoto's model as the design's ``F_bar``, ``B_bar`` (eq. 5).

Nomoto's first-order ship model with a nonlinear yaw-rate term and a constant bias,
``T r_dot + r + n2 r|r| + n3 r^3 = K delta + c`` (Norrbin's cubic term, Fossen 2021, 7.2; the
quadratic cross-flow drag of Prestero's REMUS model, ``N_rr r|r|``, as the alternative),
reads, in the form the control law uses (``r_dot = F_bar + B_bar delta + Omega``),

    F_bar(psi, r) = (c - r - n2 r|r| - n3 r^3) / T,     B_bar = K / T.

``srwnn identify`` fits K, T, n3 and c from a manoeuvre (:mod:`srwnn.numeric.identify`) and
writes them as a design file's ``[nominal]`` table; :func:`with_nominal` puts them into the
design's plant, so the network observes only what the fitted model leaves (Omega shrinks).
The plant's dynamics do not change: only what the controller is told.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.plants.model import N_HEADING, PlantModel
from srwnn.symbolic.validate import require_finite

#: The one model form a ``[nominal]`` table states.
NOMINAL_FORMS = ("nomoto",)


@dataclass(frozen=True)
class NomotoModel:
    """``T r_dot + r + n3 r^3 = K delta + c`` (module docstring).

    Parameters
    ----------
    K : float
        Nomoto gain, 1/s.
    T : float
        Nomoto time constant, s (negative for a directionally unstable vehicle).
    n3 : float
        Norrbin's cubic yaw-rate coefficient, s^2/rad^2.
    n2 : float
        The quadratic (cross-flow drag) coefficient of ``r|r|``, s/rad.
    bias : float
        Constant ``c`` (rad/s): a steady yaw moment at zero rudder (the propeller torque's).

    Raises
    ------
    ValueError
        Naming the field: a non-finite value, ``T = 0``, or ``B_bar = K / T <= 0`` (the law
        needs ``B_bar > 0``, Assumption 3).
    """

    K: float
    T: float
    n3: float = 0.0
    bias: float = 0.0
    n2: float = 0.0

    def __post_init__(self) -> None:
        for name in ("K", "T", "n3", "bias", "n2"):
            object.__setattr__(self, name, require_finite(name, getattr(self, name)))
        if self.T == 0:
            raise ValueError("T must be non-zero, got 0.0")
        if not self.K / self.T > 0:
            raise ValueError(f"K / T (the rudder gain B_bar) must be positive, got K = "
                             f"{self.K!r}, T = {self.T!r}")

    @property
    def B_bar(self) -> float:
        """The rudder gain ``K / T`` (rad/s^2 per rad)."""
        return self.K / self.T

    def functions(self) -> tuple[ca.Function, ca.Function]:
        """``nominal_F``, ``nominal_B`` as the plant's ``[psi, r] -> scalar`` Functions."""
        y = ca.SX.sym("y", N_HEADING)
        r = y[1]
        drift = self.bias - r - self.n3 * r**3
        if self.n2:  # left out when zero: a cubic model keeps its graph
            drift = drift - self.n2 * r * ca.fabs(r)
        F = ca.Function("nominal_F", [y], [drift / self.T], ["heading"], ["F_bar"])
        B = ca.Function("nominal_B", [y], [ca.SX(self.B_bar)], ["heading"], ["B_bar"])
        return F, B

    def describe(self) -> dict[str, object]:
        """The ``[nominal]`` table (JSON-friendly)."""
        return {"model": "nomoto", "K": self.K, "T": self.T, "n2": self.n2, "n3": self.n3,
                "bias": self.bias}


def nomoto_from_table(table: dict[str, object]) -> NomotoModel:
    """A :class:`NomotoModel` from a ``[nominal]`` table.

    Raises
    ------
    ValueError
        Naming the key: an unknown model or key, a missing K or T.
    """
    table = dict(table)
    model = table.pop("model", "nomoto")
    if model not in NOMINAL_FORMS:
        raise ValueError(f"nominal.model must be one of {NOMINAL_FORMS}, got {model!r}")
    table.pop("source", None)
    unknown = sorted(set(table) - {"K", "T", "n2", "n3", "bias"})
    if unknown:
        raise ValueError(f"nominal: unknown key {unknown[0]!r} (known: model, K, T, n2, n3, "
                         "bias, source)")
    for key in ("K", "T"):
        if key not in table:
            raise ValueError(f"nominal: {key} is required")
    return NomotoModel(**{k: float(v) if isinstance(v, (int, float)) and not isinstance(
        v, bool) else v for k, v in table.items()})


def with_nominal(plant: PlantModel, model: NomotoModel) -> PlantModel:
    """``plant`` telling the controller ``model`` (its dynamics unchanged)."""
    if not isinstance(model, NomotoModel):
        raise ValueError(f"model must be a NomotoModel, got {model!r}")
    F, B = model.functions()
    base = plant.name.split(" [nominal")[0]
    return plant.replace(nominal_F=F, nominal_B=B,
                         name=f"{base} [nominal Nomoto K = {model.K:.4g}, T = {model.T:.4g}]",
                         options={**plant.options, "nominal": model.describe()})


def identified_nominal(plant: PlantModel) -> NomotoModel | None:
    """The Nomoto model ``plant`` was given by :func:`with_nominal`, or ``None``."""
    table = plant.options.get("nominal")
    return nomoto_from_table(table) if isinstance(table, dict) else None


def nomoto_figures(a: float, b: float) -> dict[str, float]:
    """``T = -1/a``, ``K = b T`` of ``r_dot = a r + b delta`` (``inf`` for ``a = 0``)."""
    T = math.inf if a == 0 else -1.0 / a
    return {"T": T, "K": math.inf if a == 0 else b * T}


__all__ = ["NOMINAL_FORMS", "NomotoModel", "identified_nominal", "nomoto_figures",
           "nomoto_from_table", "with_nominal"]
