"""Runs on a plant family: the family's plant for a design, its members' start states.

A family (:mod:`srwnn.symbolic.plants.families`) is one parametric plant; member ``i`` is a
start state. :func:`on_family` puts a design on it (the controller unchanged: the plant
keeps the design's nominal model), :func:`design_starts` builds ``z0`` of every (member,
seed) run with the member's noise seed, the same for every controller
(:func:`member_noise`). Shared by ``srwnn compare``, ``simulate`` and ``tune``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from srwnn.numeric.simulate.measurement import Measurement, noise_seed
from srwnn.numeric.simulate.run import initial_state
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.plants.families import PlantFamily
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.scenarios.catalog import Scenario

#: Family plants with a design's nominal model, per (family plant, nominal): one object per
#: pair, so that the compiled kernels and rollout graphs are cached by it.
_PLANTS: dict[tuple[int, int, int], tuple[PlantModel, object]] = {}


def family_plant(family: PlantFamily, nominal: PlantModel) -> PlantModel:
    """The family's parametric plant telling the controller ``nominal``'s model.

    Raises
    ------
    ValueError
        If ``nominal`` is not the kind of plant the family is drawn around.
    """
    if nominal.kind != family.nominal.kind:
        raise ValueError(f"plant family {family.name!r} is drawn around the "
                         f"{family.nominal.name!r} plant (kind {family.nominal.kind!r}); the "
                         f"design's plant is {nominal.name!r} (kind {nominal.kind!r})")
    key = (id(family.plant), id(nominal.nominal_F), id(nominal.nominal_B))
    if key not in _PLANTS:
        plant = family.plant.replace(nominal_F=nominal.nominal_F, nominal_B=nominal.nominal_B)
        _PLANTS[key] = (plant, (family.plant, nominal))  # keep the ids in the key alive
    return _PLANTS[key][0]


def on_family(design: Design, family: PlantFamily) -> Design:
    """``design`` running on the family's plant (its controller unchanged)."""
    design = require_design(design)
    return design.replace(plant=family_plant(family, design.plant))


def family_measurement(family: PlantFamily, noise_r: float | None = None,
                       delay: int | None = None) -> Measurement:
    """The measurement of a family's runs: the family's stated one unless overridden."""
    return Measurement(noise_r=family.noise_r if noise_r is None else noise_r,
                       delay=family.delay if delay is None else delay)


def member_noise(family: PlantFamily, index: int) -> float:
    """The noise generator's seed of member ``index`` (the same for every controller)."""
    return noise_seed(family.seed, int(index))


def design_starts(design: Design, family: PlantFamily, scenario: Scenario,
                  seeds: Sequence[int], measurement: Measurement) -> np.ndarray:
    """``z0`` of every (member, seed) run of ``design`` (member-major rows)."""
    d = on_family(design, family)
    return np.vstack([initial_state(d, scenario, int(s), measurement=measurement,
                                    noise=member_noise(family, i),
                                    x0=family.member_state(i))[0]
                      for i in range(family.size) for s in seeds])


def quantile(values: np.ndarray, q: float) -> float:
    """The ``q`` % quantile (linear between order statistics), ``inf`` wherever it reaches
    an infinite (diverged) run; NaN for no values."""
    v = np.sort(np.asarray(values, dtype=float))
    if v.size == 0:
        return math.nan
    pos = q / 100.0 * (v.size - 1)
    lo, hi = int(math.floor(pos)), int(math.ceil(pos))
    w = pos - lo
    if w == 0.0 or v[lo] == v[hi]:
        return float(v[lo])
    if not math.isfinite(v[hi]):
        return math.inf
    return float((1 - w) * v[lo] + w * v[hi])


__all__ = ["design_starts", "family_measurement", "family_plant", "member_noise", "on_family",
           "quantile"]
