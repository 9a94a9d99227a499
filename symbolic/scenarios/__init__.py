"""References, manoeuvres and named scenarios: what the plant meets.

This room's package is also a contract path (issue 8): ``from srwnn.symbolic.scenarios import
Scenario`` works.
The names load their module on first use, so importing one module of the room does not
import the others (and no import cycle runs through this file).
"""

from srwnn.symbolic.lazy import lazy_exports

#: Public name -> the module of this room that holds it.
_PUBLIC = {
    "Scenario": "srwnn.symbolic.scenarios.catalog",
    "get_scenario": "srwnn.symbolic.scenarios.catalog",
    "paper_scenario": "srwnn.symbolic.scenarios.catalog",
    "as_scenario": "srwnn.symbolic.scenarios.catalog",
    "SCENARIOS": "srwnn.symbolic.scenarios.catalog",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, _PUBLIC)
