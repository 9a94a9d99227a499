"""The design as one object: params, plant, approximator, disturbance, Lyapunov candidate.

Every consumer (controller graph, closed loop, derivation, checks, simulation, codegen, the
report) takes a :class:`Design`. ``paper_design()`` is the paper's: the REMUS 100 yaw plant
split as ``plant_split`` says, the SRWNN observing Omega from ``(psi, r)``, the disturbance
``d_r = r sin(5 t)`` and V3 of eq. (27). A bare :class:`ControllerParams` still works
wherever a design is taken; :func:`as_design` reads it as ``paper_design`` with those params.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca

from srwnn.symbolic.laws.lyapunov import v3
from srwnn.symbolic.networks.approximator import Approximator, heading_inputs, srwnn_approximator
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.disturbance import (
    PAPER_DISTURBANCE,
    PaperDisturbance,
    disturbance_stages,
    evaluate_disturbance,
)
from srwnn.symbolic.plants.model import (
    N_HEADING,
    N_THETA_U,
    PlantModel,
    as_plant_model,
    remus_yaw_plant,
    yaw_plant_model,
)


@dataclass(frozen=True, eq=False)
class Design:
    """Everything a consumer needs to derive, check, simulate and export one controller.

    Parameters
    ----------
    params : ControllerParams
        Gains, T, beta, rudder limit, N_w, gradient mode.
    plant : PlantModel
        The actual plant and the nominal ``F_bar``, ``B_bar`` of the control law.
    approximator : Approximator, optional
        The network observing Omega; ``None``: the SRWNN of ``params.n_wavelets`` on
        ``(psi, r)``.
    disturbance : callable or None
        ``(t, x) -> d``, a yaw acceleration (rad/s^2) added to the plant along
        ``plant.disturbance_gain()``; ``None`` for none.
    lyapunov : callable
        ``(E1, E2, A_tilde, theta_u_tilde, lambda1=, lambda2=) -> V``; V3 of eq. (27).
    name : str
        Label for reports.
    """

    params: ControllerParams = field(default_factory=ControllerParams)
    plant: PlantModel = field(default_factory=remus_yaw_plant)
    approximator: Approximator | None = None
    disturbance: Callable[..., object] | None = PAPER_DISTURBANCE
    lyapunov: Callable[..., ca.SX] = v3
    name: str = "design"

    def __post_init__(self) -> None:
        if not isinstance(self.params, ControllerParams):
            raise ValueError(f"params must be a ControllerParams, got {self.params!r}")
        if not isinstance(self.plant, PlantModel):
            raise ValueError(f"plant must be a PlantModel, got {type(self.plant).__name__}")
        if self.approximator is not None and not isinstance(self.approximator, Approximator):
            raise ValueError(
                f"approximator must be an Approximator or None, got {self.approximator!r}")
        if self.disturbance is not None:
            if not callable(self.disturbance):
                raise ValueError(f"disturbance must be callable or None, got "
                                 f"{self.disturbance!r}")
            self.plant.disturbance_gain()  # refuses a plant it cannot act on
        if not callable(self.lyapunov):
            raise ValueError(f"lyapunov must be callable, got {self.lyapunov!r}")

    @property
    def network(self) -> Approximator:
        """The approximator in use (the SRWNN of ``params`` when none was given)."""
        if self.approximator is not None:
            return self.approximator
        return srwnn_approximator(self.params.n_wavelets)

    @property
    def is_srwnn(self) -> bool:
        """Whether the network is the paper's SRWNN (no user approximator)."""
        return self.approximator is None

    def replace(self, **changes: object) -> Design:
        """Return a copy with ``changes`` applied (and validated).

        ``params`` fields may be given directly (``design.replace(k1=2.0)``).
        """
        own = {f.name for f in dataclasses.fields(self)}
        param_changes = {k: changes.pop(k) for k in list(changes) if k not in own}
        if param_changes:
            changes["params"] = changes.get("params", self.params).replace(**param_changes)
        return dataclasses.replace(self, **changes)

    def key(self) -> tuple:
        """A hashable identity of the design's content (for caches)."""
        return (self.params, id(self.plant), id(self.approximator), id(self.disturbance),
                id(self.lyapunov))

    def describe(self) -> dict[str, object]:
        """JSON-friendly description (``srwnn design --show``)."""
        return {
            "name": self.name,
            "params": self.params.to_dict(),
            "plant": {"name": self.plant.name, "n_states": self.plant.n_states,
                      "x0": list(self.plant.x0), "wrap_heading": self.plant.wrap_heading},
            "approximator": {"name": self.network.name, "n_inputs": self.network.n_inputs,
                             "n_mem": self.network.n_mem, "n_A": self.network.n_A,
                             "inputs": getattr(self.network.inputs, "__name__",
                                               repr(self.network.inputs))},
            "disturbance": None if self.disturbance is None else repr(self.disturbance),
            "lyapunov": getattr(self.lyapunov, "__name__", repr(self.lyapunov)),
        }


def is_recurrent(design: Design) -> bool:
    """Whether the design carries the memory sensitivity ``dmem_dA`` (RTRL gradient)."""
    return design.params.gradient == "recurrent" and design.network.n_mem > 0


def paper_design(plant_split: str | None = None, params: ControllerParams | None = None,
                 **param_changes: object) -> Design:
    """The paper's design: REMUS 100 yaw plant, SRWNN on (psi, r), ``r sin(5 t)``, V3.

    Parameters
    ----------
    plant_split : {"linear", "exact", "zero"}, optional
        What the controller knows of the plant; ``params.plant_split`` by default.
    params : ControllerParams, optional
        Section IV / Table 1 by default; ``param_changes`` are applied on top.
    """
    params = ControllerParams() if params is None else params
    if not isinstance(params, ControllerParams):
        raise ValueError(f"params must be a ControllerParams, got {params!r}")
    if plant_split is not None:
        param_changes["plant_split"] = plant_split
    if param_changes:
        params = params.replace(**param_changes)
    return Design(params=params, plant=remus_yaw_plant(params.plant_split), name="paper")


def as_design(design: object = None) -> Design:
    """A :class:`Design` from a Design, a bare ControllerParams (the paper's) or None.

    Raises
    ------
    ValueError
        For anything else, naming the type.
    """
    if design is None:
        return paper_design()
    if isinstance(design, Design):
        return design
    if isinstance(design, ControllerParams):
        return paper_design(params=design)
    raise ValueError(f"design must be a Design or ControllerParams, got {design!r}")


__all__ = [
    "N_HEADING", "N_THETA_U", "PAPER_DISTURBANCE", "Approximator", "Design", "PaperDisturbance",
    "PlantModel", "as_design", "as_plant_model", "disturbance_stages", "evaluate_disturbance",
    "heading_inputs", "is_recurrent", "paper_design", "remus_yaw_plant", "srwnn_approximator",
    "yaw_plant_model",
]
