"""Sampled closed loop and C export of the classical autopilots
(:mod:`srwnn.symbolic.baselines.autopilots`).

The loop is the design's: the controller reads ``plant.heading`` at ``t_n``, the command is
held while the plant is integrated by :func:`srwnn.numeric.simulate.rollout.rk4_hold` (the same
substeps and disturbance), and ``N`` samples are one ``mapaccum`` graph. The state is
``z = [plant x (n), controller state (k)]``.

C export: the baseline's step Function goes through CasADi's code generator with the
package's options (:data:`srwnn.numeric.codegen.sources.CODEGEN_OPTIONS`), is compiled by
:func:`srwnn.numeric.codegen.compile.compile_cached` and loaded back with ``casadi.external``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from srwnn.numeric.codegen.compile import compile_cached
from srwnn.numeric.codegen.sources import CODEGEN_OPTIONS
from srwnn.numeric.simulate.divergence import first_divergence
from srwnn.numeric.simulate.measurement import Measurement, as_measurement, noise_seed, read
from srwnn.numeric.simulate.measurement import start as measurement_start
from srwnn.numeric.simulate.rollout import rk4_hold
from srwnn.numeric.simulate.run import check_samples
from srwnn.symbolic.baselines.autopilots import Baseline
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.laws.control_law import tracking_errors
from srwnn.symbolic.plants.model import N_HEADING
from srwnn.symbolic.scenarios.catalog import Scenario
from srwnn.symbolic.scenarios.reference import reference_triple

#: Rows of a baseline's per-sample log.
BASELINE_LOG = ("t", "psi_d", "delta", "delta_unsat", "E1", "saturated")


def baseline_sample_function(baseline: Baseline, scenario: Scenario,
                             measurement: Measurement | None = None) -> ca.Function:
    """``(z, t) -> (z_next, log)``: one sample of the baseline and the plant over ``T``.

    ``z = [plant x, controller state, measurement state]``; with a ``measurement`` (noise,
    delay: :mod:`srwnn.numeric.simulate.measurement`) the baseline reads what it delivers,
    and the log's ``E1`` is the true heading error.
    """
    plant = baseline.plant
    meas = as_measurement(measurement)
    n, k = plant.n_states, baseline.n_state
    n_meas = meas.n_states(N_HEADING)
    z = ca.SX.sym("z", n + k + n_meas)
    t = ca.SX.sym("t")
    x, st, ms = z[:n], z[n:n + k], z[n + k:]
    ref = reference_triple(t, scenario.heading)
    y = plant.heading(x)
    reading, ms_next = read(meas, y, ms)
    delta, unsat, E1, _, st_next = baseline.signals(reading, ref, st)
    if meas.active:  # score what the vehicle did, not what the sensor said
        E1 = tracking_errors(y, ref, 0.0, plant.wrap_heading)[0]
    dist = baseline.disturbance if scenario.disturbance else None
    x_next = rk4_hold(plant, x, delta, t, baseline.T, scenario.substeps, dist)
    sat = ca.fabs(unsat) > baseline.delta_max if math.isfinite(baseline.delta_max) else 0
    log = ca.vertcat(t, ref[0], delta, unsat, E1, sat)
    parts = [x_next, st_next] + ([ms_next] if meas.active else [])
    return ca.Function(f"{baseline.name}_sample", [z, t], [ca.vertcat(*parts), log],
                       ["z", "t"], ["z_next", "log"])


def baseline_start(baseline: Baseline, scenario: Scenario, *,
                   measurement: Measurement | None = None, x0: np.ndarray | None = None,
                   noise: float | None = None) -> np.ndarray:
    """``z0`` of a baseline run: the plant's start (or ``x0``, a family member's, with the
    scenario's heading written in), the controller's, the measurement's."""
    plant = baseline.plant
    if x0 is None:
        x = plant.initial_state(scenario.psi0, scenario.r0)
    else:
        x = np.array(x0, dtype=float).reshape(-1)
        if plant.heading_index is not None:
            x[plant.heading_index[0]], x[plant.heading_index[1]] = scenario.psi0, scenario.r0
    meas = as_measurement(measurement)
    y0 = np.asarray(plant.heading(x), dtype=float).reshape(-1)
    if meas.noise_r > 0 and noise is None:
        noise = noise_seed(0)
    return np.concatenate([x, baseline.state0, measurement_start(meas, y0, noise)])


@dataclass(frozen=True)
class BaselineRun:
    """One baseline run: the per-sample signals (as :class:`SimulationResult` names them)."""

    name: str
    t: np.ndarray
    psi: np.ndarray
    psi_d: np.ndarray
    r: np.ndarray
    delta: np.ndarray
    delta_unsat: np.ndarray
    E1: np.ndarray
    saturated: np.ndarray


def simulate_baseline(baseline: Baseline, scenario: Scenario) -> BaselineRun:
    """Run the baseline over the scenario's horizon (CasADi VM, ``mapaccum``).

    Raises
    ------
    DivergenceError
        At the first non-finite or runaway signal (above
        :data:`srwnn.numeric.simulate.divergence.DIVERGENCE_BOUND`).
    """
    if not isinstance(baseline, Baseline):
        raise ValueError(f"baseline must be a Baseline, got {baseline!r}")
    n = check_samples(scenario, baseline.T)
    t = np.arange(n) * baseline.T
    x0 = baseline.plant.initial_state(scenario.psi0, scenario.r0)
    z0 = np.concatenate([x0, baseline.state0])
    roll = baseline_sample_function(baseline, scenario).mapaccum(f"{baseline.name}_rollout", n)
    Z, LOG = roll(z0, t[None, :])
    Z = np.asarray(Z, dtype=float).reshape(z0.size, n)
    LOG = np.asarray(LOG, dtype=float).reshape(len(BASELINE_LOG), n)
    names = [f"z[{i}]" for i in range(z0.size)]
    hits = [h for h in (first_divergence(BASELINE_LOG, LOG, t),
                        first_divergence(names, Z, t + baseline.T)) if h is not None]
    if hits:
        signal, time, value = min(hits, key=lambda h: h[1])
        raise DivergenceError(signal, time, value, baseline.name)
    before = np.hstack([z0[:, None], Z[:, :-1]])[: baseline.plant.n_states]
    head = np.asarray(baseline.plant.heading.map(n)(before), dtype=float).reshape(2, n)
    log = dict(zip(BASELINE_LOG, LOG, strict=True))
    return BaselineRun(name=baseline.name, t=log["t"], psi=head[0], psi_d=log["psi_d"],
                       r=head[1], delta=log["delta"], delta_unsat=log["delta_unsat"],
                       E1=log["E1"], saturated=log["saturated"] > 0.5)


def generate_c_function(step: ca.Function, out_dir: str | Path) -> tuple[Path, Path]:
    """Write ``<name>.c`` and ``<name>.h`` of ``step`` into ``out_dir`` (CasADi codegen).

    The options are the controller package's (plain C99, double, no memory objects), so the
    file has the standard CasADi interface ``name(arg, res, iw, w, mem)``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    name = step.name()
    gen = ca.CodeGenerator(f"{name}.c", dict(CODEGEN_OPTIONS))
    gen.add(step)
    gen.generate(str(out) + "/")
    c, h = out / f"{name}.c", out / f"{name}.h"
    if not c.is_file() or not h.is_file():
        raise OSError(f"CasADi did not write {c} and {h}")
    return c, h


def compiled_step(step: ca.Function, build_dir: str | Path) -> ca.Function:
    """Generate, compile (cached by source hash) and load ``step`` back as a Function."""
    c, h = generate_c_function(step, build_dir)
    lib = compile_cached([c, h], name=step.name())
    return ca.external(step.name(), str(lib))


__all__ = ["BASELINE_LOG", "BaselineRun", "baseline_sample_function", "baseline_start",
           "compiled_step", "generate_c_function", "simulate_baseline"]
