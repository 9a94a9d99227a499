"""Speed of a plant's closed-loop rollout: compiled C against real time and CasADi's VM.

Issue 10, item 6: a 200 s rollout of the 6-DOF plant in the compiled backend, as a ratio to
real time (goal >= 4000x on one core) and to the CasADi virtual machine (goal >= 100x). Both
run one rollout on one thread (the compiled ``srwnn_rollout``, and the ``mapaccum`` graph of
:func:`srwnn.numeric.simulate.rollout.rollout_function` called from Python); each figure is a
median of ``repeats`` timings in one process, so the ratios compare like with like. Reported,
never asserted.
"""

from __future__ import annotations

import math
import time

import numpy as np

from srwnn.numeric.bench.timing import autorange, median_seconds
from srwnn.numeric.codegen.load import build_controller
from srwnn.numeric.simulate.rollout import rollout_function
from srwnn.numeric.simulate.run import check_samples, initial_state
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.plants.library import get_plant
from srwnn.symbolic.scenarios.catalog import Scenario, get_scenario
from srwnn.symbolic.validate import require_count

#: The issue's goals.
REALTIME_GOAL = 4000.0
VM_GOAL = 100.0

#: Rudder limit of the plant benchmark (rad): 15 deg, a rudder's range on the 6-DOF model.
PLANT_DELTA_MAX = math.radians(15.0)


def plant_design(design: Design, plant: str = "6dof") -> Design:
    """``design`` on the library plant ``plant``, with the rudder limit at 15 deg."""
    return require_design(design).replace(plant=get_plant(plant), delta_max=PLANT_DELTA_MAX,
                                          name=f"{design.name} on {plant}")


def rollout_speed(design: Design, scenario: Scenario, *, repeats: int = 5,
                  seed: int = 0) -> dict[str, object]:
    """Time one rollout of ``scenario`` compiled and in CasADi's VM.

    Returns
    -------
    dict
        ``design`` (its identity), ``plant``, ``scenario``, ``horizon_s``, ``n_samples``,
        ``substeps``, ``compile_s`` (generate + compile + load, cached on disk by source
        hash), ``compiled_s``, ``casadi_s`` (seconds per rollout), ``realtime_over_compiled``,
        ``casadi_over_compiled``, ``max_abs_difference`` (final states, the two backends),
        ``goals`` (issue 10 item 6: met or not).
    """
    design = require_design(design)
    repeats = require_count("repeats", repeats)
    n = check_samples(scenario, design.params.T)
    t = np.arange(n) * design.params.T
    z0, _ = initial_state(design, scenario, seed)
    t0 = time.perf_counter()
    ctrl = build_controller(design, scenario)
    compile_s = time.perf_counter() - t0
    vm = rollout_function(design, scenario, n)
    Zc, _ = ctrl.rollout(z0, t)
    Zv, _ = vm(z0, t[None, :])
    diff = float(np.max(np.abs(np.asarray(Zv)[:, -1].ravel() - Zc[:, -1])))
    compiled_s = median_seconds(lambda: ctrl.rollout(z0, t),
                                number=autorange(lambda: ctrl.rollout(z0, t), target_s=0.2),
                                repeats=repeats)
    casadi_s = median_seconds(lambda: vm(z0, t[None, :]), number=1, repeats=repeats)
    realtime = scenario.horizon / compiled_s
    vm_ratio = casadi_s / compiled_s
    return {
        "design": design.identity(),
        "plant": design.plant.name, "scenario": scenario.name, "horizon_s": scenario.horizon,
        "n_samples": n, "substeps": scenario.substeps, "n_states": design.plant.n_states,
        "compile_s": compile_s, "compiled_s": compiled_s, "casadi_s": casadi_s,
        "realtime_over_compiled": realtime, "casadi_over_compiled": vm_ratio,
        "max_abs_difference": diff,
        "goals": {"realtime_4000x": realtime >= REALTIME_GOAL, "casadi_100x": vm_ratio >= VM_GOAL},
    }


def bench_plants(design: Design, plants: tuple[str, ...] = ("remus-yaw", "sway-yaw", "6dof"),
                 scenario: str = "zigzag", repeats: int = 5) -> list[dict[str, object]]:
    """:func:`rollout_speed` of ``design`` on each library plant (:func:`plant_design`), on
    one named scenario (200 s)."""
    return [rollout_speed(plant_design(design, p), get_scenario(scenario), repeats=repeats)
            for p in plants]
