"""The design and scenario a package's manifest names, rebuilt for ``srwnn check-package``.

:func:`design_from_manifest` is where ``check-package`` gets its design: ``Design.deserialize``
of the manifest's ``design_serialized`` (``Design.serialize()``, written by ``srwnn codegen``).
That rebuilds any design, a user's own plant and network included, from its CasADi graphs and
description, and refuses a text whose rebuilt fingerprint differs from the recorded one. The
SRWNN's initial-weight draw is rebuilt from its options by ``Design.deserialize`` itself; a user
network's draw is Python code the manifest does not carry (``approximator.init`` is None), so
the checks that need it are skipped with that reason (:mod:`.c_certificate`).

The scenario is a name: one of the catalog's, matched by its recorded form; a scenario built
in Python (its reference is code) is passed by the caller (``check_package(...,
scenario=...)``).
"""

from __future__ import annotations

from srwnn.numeric.codegen.sources import scenario_dict
from srwnn.numeric.codegen.spec import graph_text
from srwnn.symbolic.design import Design
from srwnn.symbolic.scenarios.catalog import SCENARIOS, Scenario, get_scenario


class DesignUnavailableError(ValueError):
    """The manifest names a design (or scenario) that cannot be rebuilt from it."""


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


def design_from_manifest(man: dict) -> Design:
    """The design of a (validated) manifest: ``Design.deserialize`` of ``design_serialized``.

    Raises
    ------
    ValueError
        Naming ``design_serialized``, if it is not the encoding srwnn codegen writes.
    DesignUnavailableError
        A text ``Design.deserialize`` refuses: malformed, or a rebuilt design whose
        fingerprint differs from the one recorded in it (an edited text).
    """
    text = graph_text(man["design_serialized"], "design_serialized")
    try:
        return Design.deserialize(text)
    except ValueError as exc:
        raise DesignUnavailableError(f"manifest field 'design_serialized': {exc}") from None
