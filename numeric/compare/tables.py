"""Every controller on the same plant, scenario and seeds: the ``srwnn compare`` tables.

Controllers (:data:`CONTROLLERS`), all on the given design's plant, with its parameters (Table 1
for the paper's: untuned) or gains from the stated rules of
:mod:`srwnn.symbolic.baselines.autopilots` / :mod:`srwnn.symbolic.baselines.backstepping`:

``srwnn``         the given design as it is (the paper's SRWNN adaptive backstepping);
``backstepping``  the same law with ``Omega_hat = 0`` and ``lambda1 = 0``;
``wnn``           the same law with the WNN (theta = 0);
``rbf``           the same law with a Gaussian RBF network (5 x 5 centres, w(0) = 0);
``pid``           PID heading autopilot with anti-windup (Nomoto pole placement);
``ismc``          Fossen's integral sliding-mode heading autopilot.

Metrics after the settling time (:func:`settling_time`: 10 s, or a quarter of a horizon
shorter than 40 s): RMS and maximum of the wrapped heading error |E1| (deg), IAE (deg s),
rudder total variation ``sum |delta_{n+1} - delta_n|`` (deg) and the fraction of samples at
the rudder limit. Where the initial weights are random (``srwnn``, ``wnn``) the row is the
median with the 5 % and 95 % percentiles over the seeds; the other controllers are
deterministic and run once. A diverged run counts as an infinite error (``null`` in JSON).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from srwnn.numeric.compare.baselines import simulate_baseline
from srwnn.numeric.memory import check_memory, memory_estimate
from srwnn.numeric.simulate.results import percentile_band
from srwnn.numeric.simulate.run import simulate
from srwnn.symbolic.baselines.autopilots import ismc_baseline, pid_baseline
from srwnn.symbolic.baselines.backstepping import no_network_design, rbf_design, wnn_design
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.laws.law import require_heading_law
from srwnn.symbolic.laws.signals import measured_names
from srwnn.symbolic.networks.approximator import heading_inputs
from srwnn.symbolic.networks.inputs import INPUT_MAPS, get_input_map, with_input_map
from srwnn.symbolic.scenarios.catalog import Scenario
from srwnn.symbolic.scenarios.compare import find_scenario
from srwnn.symbolic.scenarios.reference import reference_function


@dataclass(frozen=True)
class Controller:
    """A registry entry of ``srwnn compare``: a label and how to build it for a design.

    ``build(design, network_design, rbf_box)`` returns a Design or an autopilot Baseline;
    ``network_design`` is the design with its network fed by the chosen input map (for the
    ``srwnn`` row, the design's own network; for the WNN and RBF rows, a named input map of
    :data:`INPUT_MAPS`: the design's own if it is one, else ``(psi, r)``, since a user's
    map feeds a user's network of its own size). ``random``: whether its initial weights are
    drawn per seed.
    """

    label: str
    build: Callable[[Design, Design, tuple], object]
    random: bool = False


#: The controllers of ``srwnn compare``, in table order. A baseline is one module in
#: symbolic/baselines/ plus one line here (each gets its gains from its own stated rule).
CONTROLLER_REGISTRY: dict[str, Controller] = {
    # the design given (Table 1's by default; a tuned or identified one when --design says)
    "srwnn": Controller("SRWNN backstepping (the design given)", lambda d, net, box: net, True),
    "backstepping": Controller("backstepping, no network",
                               lambda d, net, box: no_network_design(d)),
    "wnn": Controller("WNN backstepping (theta = 0)", lambda d, net, box: wnn_design(net),
                      True),
    "rbf": Controller("Gaussian RBF backstepping", lambda d, net, box: rbf_design(net, box)),
    "pid": Controller("PID autopilot (anti-windup)", lambda d, net, box: pid_baseline(d)),
    "ismc": Controller("integral SMC (Fossen)", lambda d, net, box: ismc_baseline(d)),
}

#: Controller keys, in table order, with their labels.
CONTROLLERS: dict[str, str] = {k: c.label for k, c in CONTROLLER_REGISTRY.items()}

#: Controllers whose initial weights are drawn per seed.
RANDOM = tuple(k for k, c in CONTROLLER_REGISTRY.items() if c.random)

#: Metrics of a row, in table order, with units.
METRICS: dict[str, str] = {
    "rms_deg": "RMS |E1| (deg)", "max_deg": "max |E1| (deg)", "iae": "IAE (deg s)",
    "rudder_tv_deg": "rudder TV (deg)", "saturated_fraction": "saturated",
}

#: Default settling time (s) and the horizon below which a quarter of it is used.
SETTLE_S = 10.0


def settling_time(scenario: Scenario) -> float:
    """The stated settling time: 10 s, or a quarter of a horizon shorter than 40 s."""
    return min(SETTLE_S, scenario.horizon / 4)


def run_metrics(t: np.ndarray, E1: np.ndarray, delta: np.ndarray, saturated: np.ndarray,
                settle: float) -> dict[str, float]:
    """The :data:`METRICS` of one run after ``settle`` seconds (E1 wrapped to (-pi, pi])."""
    keep = np.asarray(t) >= settle - 1e-12
    if not keep.any():
        raise ValueError(f"settle must be below the horizon, got {settle!r}")
    e = np.degrees(np.abs(np.angle(np.exp(1j * np.asarray(E1)[keep]))))
    d = np.degrees(np.asarray(delta)[keep])
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    return {"rms_deg": float(np.sqrt(np.mean(e**2))), "max_deg": float(np.max(e)),
            "iae": float(np.sum(e) * dt), "rudder_tv_deg": float(np.sum(np.abs(np.diff(d)))),
            "saturated_fraction": float(np.mean(np.asarray(saturated)[keep]))}


def reference_envelope(scenario: Scenario, T: float) -> tuple[float, float, float]:
    """``(min psi_d, max psi_d, max |psi_d_dot|)`` over the horizon at the sampling grid."""
    t = np.arange(scenario.n_samples(T)) * T
    ref = np.asarray(reference_function(scenario.heading).map(t.size)(t[None, :]))
    return float(ref[0].min()), float(ref[0].max()), max(float(np.abs(ref[1]).max()), 0.1)


def design_input_map(design: Design) -> str | None:
    """The name of the design's input map in :data:`INPUT_MAPS`, or ``None``."""
    name = getattr(design.approximator.inputs, "__name__", None)
    if design.approximator.inputs is heading_inputs:
        return "psi-r"
    return name if name in INPUT_MAPS else None


def controllers(design: Design, scenario: Scenario, input_map: str | None = "psi-r"
                ) -> dict[str, object]:
    """Each controller of :data:`CONTROLLERS` for ``design``'s plant (a Design or Baseline).

    The network designs read ``input_map`` (``None``: the design's own map); the RBF box
    is that map's box over the scenario's reference envelope.
    """
    own = design if input_map is None else with_input_map(design, input_map)
    lo, hi, rate = reference_envelope(scenario, design.params.T)
    name = (input_map if input_map is not None else design_input_map(design)) or "psi-r"
    box = get_input_map(name).box(design.params, design.plant, lo, hi, rate)
    # the baselines' networks read a named map: the design's own, or (psi, r) for a user's
    named = own if design_input_map(own) is not None else with_input_map(design, name)
    return {key: c.build(design, own if key == "srwnn" else named, box)
            for key, c in CONTROLLER_REGISTRY.items()}


@dataclass(frozen=True)
class Trace:
    """What a figure shows of one run."""

    t: np.ndarray
    psi: np.ndarray
    psi_d: np.ndarray
    delta: np.ndarray


def run_one(ctrl: object, scenario: Scenario, seed: int, backend: str = "casadi"
            ) -> tuple[dict[str, float] | None, Trace | None]:
    """Metrics and trace of one run; ``(None, None)`` if it diverged."""
    try:
        if isinstance(ctrl, Design):
            res = simulate(ctrl, scenario, seed=seed, backend=backend)
        else:
            res = simulate_baseline(ctrl, scenario)
    except DivergenceError:
        return None, None
    m = run_metrics(res.t, res.E1, res.delta, res.saturated, settling_time(scenario))
    return m, Trace(res.t, res.psi, res.psi_d, res.delta)


def aggregate(runs: Sequence[dict[str, float] | None]) -> dict[str, float]:
    """Median and 5/95 % band of each metric over ``runs`` (``None`` = diverged = inf)."""
    done = [r for r in runs if r is not None]
    n_div = len(runs) - len(done)
    out: dict[str, float] = {}
    for key in METRICS:
        vals = np.array([r[key] for r in done], dtype=float)
        # a diverged run's errors and rudder activity are unbounded; its saturation is
        # undefined and left out
        p05, med, p95 = percentile_band(vals, 0 if key == "saturated_fraction" else n_div)
        out[key], out[f"{key}_p05"], out[f"{key}_p95"] = med, p05, p95
    out["n_diverged"] = n_div
    return out


def _scenario(scenario: str | Scenario) -> Scenario:
    return scenario if isinstance(scenario, Scenario) else find_scenario(scenario)


def check_seed_memory(seeds: int, runs_per_seed: int, what: str = "--seeds") -> None:
    """Refuse ``seeds`` whose per-run metrics (a dict of :data:`METRICS` per run of a random
    controller, ``runs_per_seed`` runs a seed) would not fit (:mod:`srwnn.numeric.memory`).

    Raises
    ------
    ValueError
        Naming ``what``.
    """
    check_memory(f"{what} {int(seeds)}: the per-run metrics", memory_estimate(
        numbers=max(int(seeds), 0) * (runs_per_seed * (2 * len(METRICS) + 1) + 1)))


def _seed_list(seeds: int | Sequence[int], runs_per_seed: int) -> list[int]:
    if isinstance(seeds, (int, np.integer)) and not isinstance(seeds, bool):
        # estimated before the list of seeds itself is built (10^8 is a typo)
        check_seed_memory(seeds, runs_per_seed, "seeds")
    seed_list = list(range(seeds)) if isinstance(seeds, (int, np.integer)) else list(seeds)
    if not seed_list or any(isinstance(s, bool) or int(s) != s or s < 0 for s in seed_list):
        raise ValueError(f"seeds must be >= 1 or a list of integers >= 0, got {seeds!r}")
    return [int(s) for s in seed_list]


def compare_rows(design: Design, scenario: str | Scenario,
                 seeds: int | Sequence[int] = 10, *, input_map: str | None = None,
                 backend: str = "casadi", progress: bool = False,
                 traces: dict[str, Trace] | None = None) -> list[dict[str, object]]:
    """One row per controller: the metrics on ``design``'s plant and ``scenario``.

    Parameters
    ----------
    design : Design
        The design compared (the ``srwnn`` row); every other controller is built on its
        plant and params (:func:`controllers`).
    scenario : str or Scenario
        A name for :func:`srwnn.symbolic.scenarios.compare.find_scenario`, or a Scenario.
    seeds : int or sequence of int
        ``N`` for seeds ``0..N-1`` (initial weights of the random networks).
    input_map : str, optional
        Inputs of the network designs (:data:`srwnn.symbolic.networks.inputs.INPUT_MAPS`);
        the design's own by default.
    traces : dict, optional
        Filled with the first seed's :class:`Trace` per controller (for figures).

    Returns
    -------
    list of dict
        ``controller``, ``label``, ``plant``, ``scenario``, every metric with ``_p05`` /
        ``_p95``, ``n_seeds``, ``n_diverged``, ``settle_s``.
    """
    design = require_design(design)
    require_heading_law(design, "compare")
    seed_list = _seed_list(seeds, len(RANDOM))
    scenario = _scenario(scenario)
    ctrls = controllers(design, scenario, input_map)
    total = sum(len(seed_list) if k in RANDOM else 1 for k in ctrls)
    rows = []
    with tqdm(total=total, disable=not progress, desc="compare", unit="run",
              leave=False) as bar:
        for key, ctrl in ctrls.items():
            runs = []
            for i, seed in enumerate(seed_list if key in RANDOM else seed_list[:1]):
                m, tr = run_one(ctrl, scenario, seed, backend)
                runs.append(m)
                if traces is not None and i == 0 and tr is not None:
                    traces[key] = tr
                bar.update()
            rows.append({"controller": key, "label": CONTROLLERS[key],
                         "plant": design.plant.name,
                         "scenario": scenario.name, **aggregate(runs), "n_seeds": len(runs),
                         "settle_s": settling_time(scenario),
                         "input_map": input_map or design_input_map(design)})
    return rows


def winner(rows: Sequence[dict[str, object]], metric: str = "rms_deg") -> str | None:
    """The controller with the lowest median ``metric`` (``None`` if all diverged)."""
    finite = [r for r in rows if r[metric] is not None and math.isfinite(r[metric])]
    return min(finite, key=lambda r: r[metric])["controller"] if finite else None


def input_map_rows(design: Design, scenario: str | Scenario,
                   seeds: int | Sequence[int] = 10, *, backend: str = "casadi"
                   ) -> list[dict[str, object]]:
    """``design`` with each input map of :data:`INPUT_MAPS` its plant can feed (a map that
    measures a state the plant does not name, ``(v, r)`` on the yaw-only plant, is left
    out): MSE(E1) and RMS bands."""
    design = require_design(design)
    seed_list = _seed_list(seeds, len(INPUT_MAPS))
    scenario = _scenario(scenario)
    rows = []
    for name in INPUT_MAPS:
        d = with_input_map(design, name)
        if any(m not in design.plant.state_names for m in measured_names(d)):
            continue
        runs, mses = [], []
        for s in seed_list:
            m, _ = run_one(d, scenario, s, backend)
            runs.append(m)
            if m is not None:
                mses.append((np.radians(m["rms_deg"])) ** 2)
        agg = aggregate(runs)
        p05, med, p95 = percentile_band(np.array(mses), agg["n_diverged"])
        rows.append({"input_map": name, "plant": design.plant.name,
                     "scenario": scenario.name,
                     "mse_after_settle": med, "mse_p05": p05, "mse_p95": p95,
                     **{k: agg[k] for k in ("rms_deg", "rms_deg_p05", "rms_deg_p95",
                                            "n_diverged")},
                     "n_seeds": len(seed_list)})
    return rows
