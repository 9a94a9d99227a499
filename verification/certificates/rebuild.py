"""The design and scenario a package's manifest names, rebuilt for ``srwnn check-package``.

One function, :func:`design_from_manifest`, is where ``check-package`` gets its design. Once
the Design API has ``Design.deserialize`` (docs/c-controller.md) and the manifest carries
``design_serialized``, it is that; until then it rebuilds the designs that are names, not
code: ``ControllerParams`` (the manifest's ``params``), a plant of the library
(:data:`srwnn.symbolic.plants.library.PLANTS`, matched by its recorded name), the SRWNN, the
paper's disturbance or none, and V3. A user's own plant or network is code the manifest
cannot hold; for it the caller passes the design (``check_package(..., design=...)``,
``srwnn check-package --design FILE``). Either way ``check-package`` then proves the design's
graphs equal to the manifest's, so a wrong rebuild cannot pass.
"""

from __future__ import annotations

import math

from srwnn.numeric.codegen.sources import design_summary, scenario_dict
from srwnn.numeric.codegen.spec import graph_text
from srwnn.symbolic.design import PAPER_DISTURBANCE, Design
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import SCENARIOS, Scenario, get_scenario


class DesignUnavailableError(ValueError):
    """The manifest names a design (or scenario) that cannot be rebuilt from it."""


def params_from_manifest(man: dict) -> ControllerParams:
    """The manifest's ``params``.

    Raises
    ------
    ValueError
        Naming the field, if they are not valid ControllerParams.
    """
    raw = dict(man["params"])
    if raw.get("delta_max") == "inf":
        raw["delta_max"] = math.inf
    try:
        return ControllerParams(**raw)
    except TypeError as exc:
        raise ValueError(f"manifest field 'params': {exc}") from None
    except ValueError as exc:
        raise ValueError(f"manifest field 'params': {exc}") from None


def scenario_from_manifest(man: dict) -> Scenario:
    """The catalog scenario the manifest names (its recorded form must match exactly).

    Raises
    ------
    DesignUnavailableError
        A scenario built in Python (its reference is code).
    """
    sc = man["scenario"]
    name = sc.get("name")
    if name in SCENARIOS and isinstance(sc.get("disturbance"), bool):
        scenario = get_scenario(name, sc["disturbance"])
        if scenario_dict(scenario) == sc:
            return scenario
    raise DesignUnavailableError(
        f"the scenario {name!r} is not one of the catalog's {SCENARIOS} as recorded (a "
        "scenario built in Python: pass it, check_package(..., scenario=...))")


def _library_plant(summary: dict, params: ControllerParams) -> object:
    from srwnn.symbolic.plants.library import PLANTS
    from srwnn.symbolic.plants.model import remus_yaw_plant

    for factory in PLANTS.values():
        plant = remus_yaw_plant(params.plant_split) if factory is remus_yaw_plant else factory()
        if plant.name == summary.get("plant"):
            return plant
    raise DesignUnavailableError(f"the plant {summary.get('plant')!r} is not one of the "
                                 "library's")


def _rebuilt(man: dict) -> Design:
    params = params_from_manifest(man)
    summary = man["design"]
    plant = _library_plant(summary, params)
    disturbances = {repr(PAPER_DISTURBANCE): PAPER_DISTURBANCE, None: None}
    if summary.get("disturbance") not in disturbances:
        raise DesignUnavailableError(f"the disturbance {summary.get('disturbance')!r} is "
                                     "code, not a name")
    design = Design(params=params, plant=plant,
                    disturbance=disturbances[summary.get("disturbance")],
                    name=str(summary.get("name")))
    if design_summary(design) != summary:
        raise DesignUnavailableError(
            f"the network {summary.get('approximator')!r} (or the Lyapunov candidate "
            f"{summary.get('lyapunov')!r}) is the user's code, not the SRWNN and V3")
    return design


def design_from_manifest(man: dict) -> tuple[Design, Scenario]:
    """The design and scenario of a (validated) manifest.

    Raises
    ------
    DesignUnavailableError
        The design or the scenario is the user's code (see the module docstring).
    ValueError
        The manifest's params are not valid.
    """
    deserialize = getattr(Design, "deserialize", None)
    if "design_serialized" in man and callable(deserialize):
        design = deserialize(graph_text(man["design_serialized"], "design_serialized"))
    else:
        design = _rebuilt(man)
    return design, scenario_from_manifest(man)
