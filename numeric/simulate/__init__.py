"""Simulation: the sampled closed loop as CasADi graphs, runs, Monte Carlo, results,
the continuous mode and the python-control adapters.

This room's package is also a contract path (issue 8): ``from srwnn.numeric.simulate import
simulate`` works.
The names load their module on first use, so importing one module of the room does not
import the others (and no import cycle runs through this file).
"""

from importlib import import_module

#: Public name -> the module of this room that holds it.
_PUBLIC = {
    "simulate": "srwnn.numeric.simulate.run",
    "monte_carlo": "srwnn.numeric.simulate.run",
    "SimulationResult": "srwnn.numeric.simulate.results",
    "MonteCarloResult": "srwnn.numeric.simulate.results",
}


def __getattr__(name: str) -> object:
    if name in _PUBLIC:
        return getattr(import_module(_PUBLIC[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(_PUBLIC)


__all__ = sorted(_PUBLIC)
