"""Diagnostics of a reproduction: the numbers ``srwnn reproduce`` measures, not how it prints them.

The ideal-controller floor against the sampling period, the rudder authority against the
cross-flow drag along the reference, the Monte Carlo band that counts diverged seeds, and
the sensitivity sweep over lambda1, the rudder limit and the plant split.
``srwnn/reproduction/report.py``
renders what these return and computes nothing itself.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from srwnn.numeric.simulate.results import MonteCarloResult, percentile_band
from srwnn.numeric.simulate.run import monte_carlo, simulate
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.networks.approximator import srwnn_parameter_layout
from srwnn.symbolic.plants.remus_yaw import remus_split, remus_yaw_plant
from srwnn.symbolic.scenarios.catalog import Scenario, paper_scenario
from srwnn.symbolic.scenarios.reference import reference_function

#: Table 1 of the paper.
PAPER_TABLE1 = {"with": 0.0071, "without": 0.0079, "n_wavelets": 1, "T": 0.1, "beta": 0.7}

#: Sensitivity sweep axes.
SWEEP_LAMBDA1 = (1e-4, 1e-3, 1e-2, 1e-1, 1.0, 10.0)
SWEEP_SATURATION = {"0.5 rad": 0.5, "0.5 deg": math.radians(0.5), "none": math.inf}
SWEEP_SPLITS = ("linear", "exact", "zero")

#: Sampling periods of the ideal-controller diagnostic.
IDEAL_PERIODS = (0.1, 0.05, 0.01, 0.001)


def is_remus_plant(design: Design) -> bool:
    """Whether the design's plant is the paper's REMUS yaw plant (any split, any speed)."""
    return require_design(design).plant.kind == "remus-yaw"


def remus_design(design: Design, split: str) -> Design:
    """``design`` on the REMUS yaw plant of its own speed with the split ``split``.

    Raises
    ------
    ValueError
        If the design's plant is not the REMUS yaw plant (it owns the split).
    """
    u0 = float(design.plant.options["u0"]) if is_remus_plant(design) else None
    if u0 is None:
        raise ValueError(f"design: the plant split belongs to the remus-yaw plant, got "
                         f"{design.plant.name!r} (kind {design.plant.kind!r})")
    return design.replace(plant=remus_yaw_plant(split, u0))


def ideal_floor(design: Design, periods: tuple[float, ...] = IDEAL_PERIODS
                ) -> list[dict[str, object]]:
    """MSE(E1) of the ideal controller of ``design`` against the sampling period (no d_r).

    Ideal: the controller knows the plant exactly (the split ``"exact"``, so Omega = 0), no
    rudder limit, the SRWNN starts with zero output (a = m = w = 0, d = 0.5, theta = 0) and
    adaptation is off (lambda1 = lambda2 = 1e-12). What is left is the transient of eqs.
    (12)-(24) from the chosen initial state at the design's K1, K2 (Table 1: 0.5, 0.3), plus
    what the zero-order hold costs against the stiff cross-flow drag (the ``"linear"`` rows).
    One RK4 substep per 10 ms (at least one per sample). A diagnostic for the notes, not a
    tuning.

    Raises
    ------
    ValueError
        If the design is not the SRWNN on the REMUS yaw plant (the diagnostic is theirs).
    """
    lay = srwnn_parameter_layout(require_design(design).approximator)
    A0 = lay.pack(a=np.zeros(lay.n_inputs), m=np.zeros(lay.n_pairs),
                  d=np.full(lay.n_pairs, 0.5), theta=np.zeros(lay.n_pairs),
                  w=np.zeros(lay.n_wavelets))
    rows = []
    for linear in (False, True):
        split = "linear" if linear else "exact"
        for T in periods:
            d = remus_design(design, split).replace(delta_max=math.inf, lambda1=1e-12,
                                                     lambda2=1e-12, T=T)
            sc = replace(paper_scenario(False), substeps=max(1, int(round(T / 0.01))))
            rows.append({"plant_split": split, "T": T, "mse": simulate(d, sc, A0=A0).mse})
    return rows


def rudder_authority(design: Design, scenario: Scenario) -> dict[str, float]:
    """What the rudder can do against the REMUS cross-flow drag along the reference.

    Parameters
    ----------
    design : Design
        A design on the REMUS yaw plant (its split picks the actual model).
    scenario : Scenario

    Returns
    -------
    dict
        ``peak_ref_rate`` (max |psi_d_dot| over the samples, rad/s), ``f_quadratic`` (the
        actual plant's ``r|r|`` coefficient), ``drag_at_peak`` (``|f_quadratic|
        peak_ref_rate^2``, rad/s^2) and ``rudder_authority`` (``B delta_max``, rad/s^2).

    Raises
    ------
    ValueError
        If the design's plant is not the REMUS yaw plant.
    """
    params = require_design(design).params
    actual = remus_split(design.plant).actual
    t = np.arange(scenario.n_samples(params.T)) * params.T
    ref = np.asarray(reference_function(scenario.heading)(t[None, :]))
    peak = float(np.max(np.abs(ref[1])))
    return {"peak_ref_rate": peak, "f_quadratic": actual.f_quadratic,
            "drag_at_peak": abs(actual.f_quadratic) * peak**2,
            "rudder_authority": actual.b * params.delta_max}


def mc_band(mc: MonteCarloResult) -> dict[str, object]:
    """MSE band over all seeds of a Monte Carlo, a diverged seed counted as an infinite MSE.

    Over the survivors alone, a cell where most seeds diverge would show the small median of
    the few that did not (and could be picked as the sweep's best).
    """
    p05, median, p95 = percentile_band(mc.mse, len(mc.diverged))
    return {"median": median, "p05": p05, "p95": p95,
            "n": int(mc.seeds.size), "diverged": len(mc.diverged),
            "saturated_fraction_median": (float(np.median(mc.saturated_fraction))
                                          if mc.seeds.size else math.nan)}


def sensitivity_sweep(design: Design, seeds: int, *,
                      log: Callable[[str], None] | None = None) -> list[dict[str, object]]:
    """MSE bands over lambda1 x rudder limit x plant split, both paper scenarios.

    The plant split is swept only on the REMUS yaw plant; another plant keeps its own (one
    row label, the plant's kind). Each row: ``plant_split``, ``saturation`` (a key of
    :data:`SWEEP_SATURATION`), ``lambda1``, and ``with`` / ``without`` bands
    (:func:`mc_band`).
    """
    remus = is_remus_plant(design)
    splits = SWEEP_SPLITS if remus else (design.plant.kind,)
    rows: list[dict[str, object]] = []
    for split in splits:
        on = remus_design(design, split) if remus else design
        for sat_name, sat in SWEEP_SATURATION.items():
            for lam in SWEEP_LAMBDA1:
                d = on.replace(lambda1=lam, delta_max=sat)
                row: dict[str, object] = {"plant_split": split, "saturation": sat_name,
                                          "lambda1": lam}
                for key in ("with", "without"):
                    mc = monte_carlo(d, paper_scenario(key == "with"), seeds,
                                     skip_diverged=True)
                    row[key] = mc_band(mc)
                rows.append(row)
        if log is not None:
            log(f"sweep: plant split {split} done")
    return rows


def sweep_bands(rows: list[dict[str, object]], split: str
                ) -> tuple[np.ndarray, dict[str, tuple[np.ndarray, ...]]]:
    """The lambda1 axis and, per rudder limit, the (p05, median, p95) arrays with d_r."""
    mine = [r for r in rows if r["plant_split"] == split]
    lambdas = list(dict.fromkeys(r["lambda1"] for r in mine))
    bands = {}
    for sat_name in dict.fromkeys(r["saturation"] for r in mine):
        cells = [r for r in mine if r["saturation"] == sat_name]
        bands[f"rudder limit {sat_name}"] = tuple(
            np.array([r["with"][k] for r in cells]) for k in ("p05", "median", "p95"))
    return np.array(lambdas), bands
