"""Every controller on a held-out plant family (issue 17): the robustness tables.

A family (:mod:`srwnn.symbolic.plants.families`) is one parametric plant whose members are
start states, so each controller is built once per manoeuvre and run on every member:

- the backstepping designs (the design itself, the same law with no network, the WNN and
  the RBF baselines: :func:`srwnn.numeric.compare.tables.controllers`) through the tuning
  kernel (:mod:`srwnn.numeric.tuning.kernel`, gains as run-time inputs, one compiled
  library per design structure and manoeuvre, shared with ``srwnn tune``), one run per
  member and seed of the initial weights;
- PID and ISMC through their sampled loop in CasADi's VM, mapped over the members, one run
  per member (they are deterministic).

Every controller keeps the gains its rule gives on the *nominal* plant (the design's, and
the baselines' stated rules on the design's nominal model): nothing is retuned per member.
Every run reads the family's measurement (heading-rate noise and one sample of delay by
default), the same noise sequence for every controller on a member (the generator is seeded
by the family seed and the member index, :func:`srwnn.numeric.simulate.measurement.noise_seed`).

Metrics after the settling time, as :func:`srwnn.numeric.compare.tables.run_metrics`: RMS and
maximum of the true heading error, the rudder's total variation, the saturated fraction. A
row pools the runs of one controller on one manoeuvre (members x seeds), and an ``all`` row
pools every manoeuvre: the median, the **worst decile** (the 90th percentile of the runs'
RMS) and the maximum RMS, the median rudder TV, the median saturated fraction and the number
of diverged runs (a diverged run counts as an infinite error in every statistic, as in
``srwnn compare``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from tqdm import tqdm

from srwnn.numeric.compare.baselines import baseline_sample_function, baseline_start
from srwnn.numeric.compare.tables import CONTROLLERS, RANDOM, controllers, settling_time
from srwnn.numeric.simulate.divergence import DIVERGENCE_BOUND
from srwnn.numeric.simulate.family import (
    design_starts,
    family_plant,
    member_noise,
    on_family,
    quantile,
)
from srwnn.numeric.simulate.measurement import Measurement
from srwnn.numeric.simulate.run import check_samples, initial_state
from srwnn.numeric.tuning.gains import gain_value, searched_gains
from srwnn.numeric.tuning.kernel import OUT_FIELDS, kernel_spec, load_kernel
from srwnn.symbolic.baselines.autopilots import Baseline, ismc_baseline, pid_baseline
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.plants.families import PlantFamily
from srwnn.symbolic.scenarios.catalog import Scenario

#: The quantile the "worst decile" of a family is read at.
WORST_DECILE = 90.0

def settle_index(scenario: Scenario, T: float) -> int:
    """The first sample at or after the settling time (:func:`settling_time`)."""
    return int(math.ceil(settling_time(scenario) / T - 1e-9))


def _kernel_run(kern: object, Z0: np.ndarray, P: np.ndarray, t: np.ndarray, settle: int,
                threads: int) -> np.ndarray:
    chunks = np.array_split(np.arange(Z0.shape[0]), max(1, min(threads, Z0.shape[0])))

    def one(idx: np.ndarray) -> np.ndarray:
        return kern.run(Z0[idx], P[idx], t, settle=settle)

    if len(chunks) == 1:
        return one(chunks[0])
    with ThreadPoolExecutor(len(chunks)) as pool:  # ctypes releases the GIL
        return np.vstack(list(pool.map(one, chunks)))


def kernel_metrics(out: np.ndarray, n: int, settle: int) -> list[dict[str, float] | None]:
    """The metrics of each run of a kernel's output (``None``: diverged)."""
    col = {name: i for i, name in enumerate(OUT_FIELDS)}
    k = n - settle
    runs: list[dict[str, float] | None] = []
    for row in out:
        if row[col["n_finite"]] < n:
            runs.append(None)
            continue
        runs.append({"rms_deg": math.degrees(math.sqrt(row[col["sum_E1_sq_settled"]] / k)),
                     "max_deg": math.degrees(row[col["max_abs_E1_settled"]]),
                     "rudder_tv_deg": math.degrees(row[col["rudder_tv_settled"]]),
                     "saturated_fraction": row[col["n_saturated_settled"]] / k})
    return runs


def run_design(design: Design, family: PlantFamily | None, scenario: Scenario,
               seeds: Sequence[int], measurement: Measurement, *, threads: int = 2
               ) -> list[dict[str, float] | None]:
    """``design`` (its own gains) on every member and seed: one compiled kernel.

    ``family = None`` runs the design's own plant (one run per seed), with the same metrics.
    """
    design = require_design(design)
    d = design if family is None else on_family(design, family)
    names = searched_gains(design)
    spec = kernel_spec(d, scenario, names, measurement)
    kern = load_kernel(spec)
    T = design.params.T
    n = check_samples(scenario, T)
    if family is None:
        Z0 = np.vstack([initial_state(design, scenario, int(s), measurement=measurement)[0]
                        for s in seeds])
    else:
        Z0 = design_starts(design, family, scenario, seeds, measurement)
    P = np.tile([gain_value(design, k) for k in names], (Z0.shape[0], 1))
    settle = settle_index(scenario, T)
    return kernel_metrics(_kernel_run(kern, Z0, P, np.arange(n) * T, settle, threads), n,
                          settle)


def run_baseline(baseline: Baseline, family: PlantFamily, scenario: Scenario,
                 measurement: Measurement) -> list[dict[str, float] | None]:
    """A classical autopilot (gains of its rule on the nominal plant) on every member."""
    plant = family_plant(family, baseline.plant)
    b = Baseline(name=baseline.name, signals=baseline.signals, state0=baseline.state0,
                 plant=plant, disturbance=baseline.disturbance, T=baseline.T,
                 delta_max=baseline.delta_max, gains=baseline.gains)
    n = check_samples(scenario, b.T)
    t = np.arange(n) * b.T
    Z0 = np.column_stack([baseline_start(b, scenario, measurement=measurement,
                                         x0=family.member_state(i),
                                         noise=member_noise(family, i))
                          for i in range(family.size)])
    roll = baseline_sample_function(b, scenario, measurement).mapaccum(
        f"{b.name}_rollout", n).map(family.size, "thread", 2)
    Z, LOG = roll(Z0, np.tile(t, family.size)[None, :])
    Z = np.asarray(Z, dtype=float).reshape(Z0.shape[0], family.size, n)
    LOG = np.asarray(LOG, dtype=float).reshape(-1, family.size, n)
    settle = settle_index(scenario, b.T)
    runs: list[dict[str, float] | None] = []
    for i in range(family.size):
        z, log = Z[:, i, :], LOG[:, i, :]
        if measurement.noise_r > 0:
            z = z[:-1]  # the generator's state: an integer up to 2^31 by design
        with np.errstate(invalid="ignore"):
            bad = (~np.isfinite(z) | (np.abs(z) > DIVERGENCE_BOUND)).any() or (
                ~np.isfinite(log)).any()
        if bad:
            runs.append(None)
            continue
        e = np.abs(np.angle(np.exp(1j * log[4, settle:])))
        d = log[2, settle:]
        runs.append({"rms_deg": math.degrees(float(np.sqrt(np.mean(e**2)))),
                     "max_deg": math.degrees(float(np.max(e))),
                     "rudder_tv_deg": math.degrees(float(np.sum(np.abs(np.diff(d))))),
                     "saturated_fraction": float(np.mean(log[5, settle:] > 0.5))})
    return runs


def summarise(runs: Sequence[dict[str, float] | None]) -> dict[str, float]:
    """The family statistics of ``runs`` (module docstring); ``inf`` where any diverged."""
    done = [r for r in runs if r is not None]
    n_div = len(runs) - len(done)

    def values(key: str) -> np.ndarray:
        return np.array([r[key] for r in done] + [math.inf] * n_div, dtype=float)

    rms, tv = values("rms_deg"), values("rudder_tv_deg")
    sat = np.array([r["saturated_fraction"] for r in done], dtype=float)
    mx = values("max_deg")
    return {
        "rms_deg": quantile(rms, 50.0),
        "rms_deg_worst_decile": quantile(rms, WORST_DECILE),
        "rms_deg_max": float(np.max(rms)) if rms.size else math.nan,
        "max_deg": float(np.max(mx)) if mx.size else math.nan,
        "rudder_tv_deg": quantile(tv, 50.0),
        "rudder_tv_deg_worst_decile": quantile(tv, WORST_DECILE),
        "saturated_fraction": quantile(sat, 50.0),
        "n_runs": len(runs), "n_diverged": n_div,
    }


def family_rows(design: Design, family: PlantFamily, scenarios: Sequence[Scenario],
                seeds: Sequence[int], measurement: Measurement, *,
                input_map: str | None = None, which: Sequence[str] | None = None,
                progress: bool = False, extra: dict[str, Design] | None = None,
                per_run: dict[tuple[str, str], list] | None = None,
                baseline_design: Design | None = None) -> list[dict[str, object]]:
    """One row per controller and manoeuvre, and per controller an ``all`` row (module
    docstring).

    Parameters
    ----------
    design : Design
        The design compared, on the family's base plant; the baselines are built on it.
    family : PlantFamily
    scenarios : sequence of Scenario
    seeds : sequence of int
        Seeds of the random initial weights (``srwnn``, ``wnn``); the other controllers run
        once per member.
    measurement : Measurement
    input_map : str, optional
        The network designs' inputs (as ``srwnn compare --inputs``); the design's own by
        default.
    which : sequence of str, optional
        Controllers of :data:`CONTROLLERS` to run (all by default).
    extra : dict, optional
        More designs to run, by row name (e.g. a tuned design beside the given one).
    per_run : dict, optional
        Filled with each controller's and manoeuvre's per-run metrics (for figures).
    baseline_design : Design, optional
        The design PID's and ISMC's rules read (its nominal model and K1, K2); ``design``
        by default. ``design.replace(plant=family.nominal)`` gives them the plant's own
        nominal model when the design was told another (an identified one).

    Raises
    ------
    ValueError
        A controller name that is not in :data:`CONTROLLERS`, or a design on another plant.
    """
    design = require_design(design)
    family_plant(family, design.plant)  # refuses a design on another plant, before any run
    which = list(CONTROLLERS) if which is None else list(which)
    for key in which:
        if key not in CONTROLLERS:
            raise ValueError(f"controller must be one of {tuple(CONTROLLERS)}, got {key!r}")
    seeds = [int(s) for s in seeds]
    pooled: dict[str, list] = {}
    rows: list[dict[str, object]] = []
    labels = {**CONTROLLERS, **{k: v.name for k, v in (extra or {}).items()}}
    total = len(scenarios) * (len(which) + len(extra or {}))
    with tqdm(total=total, disable=not progress, desc="family", unit="set",
              leave=False) as bar:
        for sc in scenarios:
            ctrls = controllers(design, sc, input_map)
            if baseline_design is not None:
                ctrls["pid"] = pid_baseline(require_design(baseline_design))
                ctrls["ismc"] = ismc_baseline(require_design(baseline_design))
            todo: dict[str, object] = {k: ctrls[k] for k in which}
            todo.update(extra or {})
            for key, ctrl in todo.items():
                if isinstance(ctrl, Design):
                    random = key in RANDOM or key in (extra or {})
                    runs = run_design(ctrl, family, sc, seeds if random else seeds[:1],
                                      measurement)
                else:
                    runs = run_baseline(ctrl, family, sc, measurement)
                pooled.setdefault(key, []).extend(runs)
                if per_run is not None:
                    per_run[(key, sc.name)] = runs
                rows.append(_row(key, labels[key], family, sc.name, runs, seeds, key))
                bar.update()
    for key, runs in pooled.items():
        rows.append(_row(key, labels[key], family, "all", runs, seeds, key))
    return rows


def _row(key: str, label: str, family: PlantFamily, scenario: str, runs: list,
         seeds: Sequence[int], controller: str) -> dict[str, object]:
    return {"controller": controller, "label": label, "plant_family": family.name,
            "family_size": family.size, "family_seed": family.seed, "scenario": scenario,
            **summarise(runs),
            "seeds_per_member": len(seeds) if key in RANDOM else None}


#: Least share of the median RMS by which the same law without the network must be worse for
#: the network to count as contributing: a difference in the fourth digit is not a
#: contribution (a network whose adaptation gain the search drove to 1e-4 gives one).
CONTRIBUTION_MIN = 0.01


def ratio_goal(rows: Sequence[dict[str, object]], subject: str = "srwnn",
               reference: str = "ismc", ablation: str = "backstepping"
               ) -> dict[str, object]:
    """The issue's goal on the pooled (``all``) rows: ``subject`` against ``reference``.

    Median RMS at most 0.75x the reference's, worst decile no worse, rudder TV at most 1.5x,
    no divergence, and the ablation (the same law without the network) worse than the
    subject: ``contribution = 1 - subject / ablation`` (median RMS) at least
    :data:`CONTRIBUTION_MIN` (``network_contributes``; ``ablation_worse`` is the bare
    inequality), and its worst decile's too (``contribution_worst_decile``, reported).
    """
    pooled = {r["controller"]: r for r in rows if r["scenario"] == "all"}
    if subject not in pooled or reference not in pooled:
        raise ValueError(f"rows must hold the 'all' rows of {subject!r} and {reference!r}")
    s, ref = pooled[subject], pooled[reference]
    checks = {
        "median_rms_ratio": s["rms_deg"] / ref["rms_deg"],
        "worst_decile_ratio": s["rms_deg_worst_decile"] / ref["rms_deg_worst_decile"],
        "rudder_tv_ratio": s["rudder_tv_deg"] / ref["rudder_tv_deg"],
        "diverged": s["n_diverged"],
    }
    out: dict[str, object] = {"subject": subject, "reference": reference, **checks,
                              "median_met": checks["median_rms_ratio"] <= 0.75,
                              "worst_decile_met": checks["worst_decile_ratio"] <= 1.0,
                              "rudder_tv_met": checks["rudder_tv_ratio"] <= 1.5,
                              "no_divergence_met": checks["diverged"] == 0}
    if ablation in pooled:
        ab = pooled[ablation]
        out["ablation_rms_deg"] = ab["rms_deg"]
        out["ablation_rms_deg_worst_decile"] = ab["rms_deg_worst_decile"]
        out["contribution"] = 1.0 - s["rms_deg"] / ab["rms_deg"]
        out["contribution_worst_decile"] = (1.0 - s["rms_deg_worst_decile"]
                                            / ab["rms_deg_worst_decile"])
        out["ablation_worse"] = ab["rms_deg"] > s["rms_deg"]
        out["network_contributes"] = out["contribution"] >= CONTRIBUTION_MIN
    out["met"] = all(bool(out[k]) for k in ("median_met", "worst_decile_met",
                                            "rudder_tv_met", "no_divergence_met")) and bool(
        out.get("network_contributes", False))
    return out


__all__ = ["CONTRIBUTION_MIN", "WORST_DECILE", "family_rows", "kernel_metrics", "ratio_goal",
           "run_baseline", "run_design", "settle_index", "summarise"]
