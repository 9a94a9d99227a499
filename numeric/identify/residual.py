"""What the network is left to observe: Omega along a run, with one nominal model or another."""

from __future__ import annotations

import math

import numpy as np

from srwnn.numeric.simulate.run import simulate
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.scenarios.catalog import get_scenario


def omega_rms(design: Design, scenario: str = "zigzag", seed: int = 0) -> float:
    """RMS of Omega (eq. 5: the yaw acceleration the nominal model does not explain) along
    ``design``'s run of ``scenario`` (rad/s^2); ``inf`` if the run diverges."""
    design = require_design(design)
    try:
        res = simulate(design, get_scenario(scenario), seed=seed)
    except DivergenceError:
        return math.inf
    return float(np.sqrt(np.mean(res.Omega**2)))


__all__ = ["omega_rms"]
