"""The plant library: every named plant srwnn ships, as a :class:`PlantModel` factory.

``srwnn simulate --plant NAME`` and ``srwnn compare --plant NAME`` look plants up here.
"""

from __future__ import annotations

from collections.abc import Callable

from srwnn.symbolic.design import PlantModel, remus_yaw_plant

#: Factories by CLI name; each returns a PlantModel (keyword options allowed).
PLANTS: dict[str, Callable[..., PlantModel]] = {
    "remus-yaw": remus_yaw_plant,
}


def get_plant(name: str, **options: object) -> PlantModel:
    """The plant named ``name`` (see :data:`PLANTS`).

    Raises
    ------
    ValueError
        If ``name`` is not one of :data:`PLANTS`.
    """
    if name not in PLANTS:
        raise ValueError(f"plant must be one of {tuple(PLANTS)}, got {name!r}")
    return PLANTS[name](**options)
