"""Simulation: the sampled closed loop as CasADi graphs, runs, Monte Carlo, results,
the continuous mode and the python-control adapters.

This room's package is also a contract path (issue 8): ``from srwnn.numeric.simulate import
simulate`` works.
The names load their module on first use, so importing one module of the room does not
import the others (and no import cycle runs through this file).
"""

from srwnn.symbolic.lazy import lazy_exports

#: Public name -> the module of this room that holds it.
_PUBLIC = {
    "simulate": "srwnn.numeric.simulate.run",
    "monte_carlo": "srwnn.numeric.simulate.run",
    "SimulationResult": "srwnn.numeric.simulate.results",
    "MonteCarloResult": "srwnn.numeric.simulate.results",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, _PUBLIC)
