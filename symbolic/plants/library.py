"""The plant library: every named plant srwnn ships, as a :class:`PlantModel` factory.

``srwnn simulate --plant NAME`` and ``srwnn compare --plant NAME`` look plants up here.

- ``remus-yaw``: the paper's yaw-only model ``[psi, r]`` (:func:`remus_yaw_plant`).
- ``sway-yaw``: REMUS 100's coupled sway-yaw model ``[v, r, psi]``, open-loop unstable
  (:func:`srwnn.symbolic.plants.sway_yaw.sway_yaw_plant`).
- ``6dof``: the six-degree-of-freedom REMUS 100 with rudder actuator, propeller and a depth
  loop (:func:`srwnn.symbolic.plants.remus6dof.remus_6dof_plant`).

The models and their sources: docs/plants.md.
"""

from __future__ import annotations

from collections.abc import Callable

from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.remus6dof import remus_6dof_plant
from srwnn.symbolic.plants.remus_yaw import remus_yaw_plant
from srwnn.symbolic.plants.sway_yaw import sway_yaw_plant

#: Factories by CLI name; each returns a PlantModel (keyword options allowed).
PLANTS: dict[str, Callable[..., PlantModel]] = {
    "remus-yaw": remus_yaw_plant,
    "sway-yaw": sway_yaw_plant,
    "6dof": remus_6dof_plant,
}


def get_plant(name: str, **options: object) -> PlantModel:
    """The plant named ``name`` (see :data:`PLANTS`), built with ``options``.

    Raises
    ------
    ValueError
        If ``name`` is not one of :data:`PLANTS`.
    """
    if name not in PLANTS:
        raise ValueError(f"plant must be one of {tuple(PLANTS)}, got {name!r}")
    return PLANTS[name](**options)
