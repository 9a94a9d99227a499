"""Typed results of a simulation and a Monte Carlo, and their writers (JSON, CSV).

Writers refuse an existing file unless asked, write atomically and write strict JSON
(:mod:`srwnn.numeric.files`).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from srwnn.numeric.files import atomic_path, write_json
from srwnn.numeric.state import state_layout, state_names
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import Scenario

#: Per-sample signals of :class:`SimulationResult`, in CSV column order.
SIGNALS = (
    "t", "psi", "psi_d", "r", "delta", "E1", "E2", "Omega", "Omega_hat", "delta_u_hat",
    "saturated",
)


@dataclass(frozen=True)
class SimulationResult:
    """One closed-loop run, sampled at the controller instants ``t_n = n T``.

    All per-sample arrays have length ``n`` (the number of samples); ``psi``, ``r``,
    ``A_hat`` (``n x n_A``) and ``theta_u_hat`` (``n x 3``) are the values the controller
    reads at ``t_n``, ``delta`` the command it holds over ``[t_n, t_n + T)``.

    Attributes
    ----------
    t, psi, psi_d, r, delta, E1, E2, Omega, Omega_hat, delta_u_hat : numpy.ndarray
        Time (s), heading and reference (rad), yaw rate (rad/s), rudder command (rad), the
        backstepping errors, the uncertainty Omega (eq. 5), its SRWNN estimate and the
        robust-term gain ``theta_u_hat^T Lambda_u``.
    A_hat : numpy.ndarray
        SRWNN weights (eq. 9 order), one row per sample.
    theta_u_hat : numpy.ndarray
        Error-bound weights, one row per sample.
    saturated : numpy.ndarray of bool
        Whether eq. (24)'s command exceeded the rudder limit at that sample.
    delta_unsat : numpy.ndarray
        Eq. (24) before the limit.
    seed : int or None
        Seed of the initial weights (``None`` when ``A0`` was given).
    A0 : numpy.ndarray
        Initial network weights.
    design, scenario
        What was run (``params`` is ``design.params``).
    final_state : numpy.ndarray or None
        The closed-loop state ``z`` (:class:`srwnn.numeric.simulate.rollout.StateLayout`) after the
        last sample, at ``t = n T`` (the horizon): the weights the last adaptation step
        produced, which no row of ``A_hat`` holds.
    """

    t: np.ndarray
    psi: np.ndarray
    psi_d: np.ndarray
    r: np.ndarray
    delta: np.ndarray
    E1: np.ndarray
    E2: np.ndarray
    Omega: np.ndarray
    Omega_hat: np.ndarray
    delta_u_hat: np.ndarray
    A_hat: np.ndarray
    theta_u_hat: np.ndarray
    saturated: np.ndarray
    delta_unsat: np.ndarray
    seed: int | None
    A0: np.ndarray
    design: Design = field(repr=False)
    scenario: Scenario = field(repr=False)
    final_state: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        require_design(self.design)

    @property
    def params(self) -> ControllerParams:
        """The gains of the design that was run."""
        return self.design.params

    @property
    def mse(self) -> float:
        """Mean squared tracking error ``mean(E1^2)`` over the samples (Table 1's figure)."""
        return float(np.mean(self.E1**2))

    @property
    def max_abs_delta(self) -> float:
        """Largest rudder command magnitude (rad)."""
        return float(np.max(np.abs(self.delta)))

    @property
    def saturated_fraction(self) -> float:
        """Fraction of samples at which the rudder limit was active."""
        return float(np.mean(self.saturated))

    def summary(self) -> dict[str, object]:
        """The scalar figures of the run (JSON-friendly), under ``"design"`` the design's
        identity (:meth:`srwnn.symbolic.design.Design.identity`).

        ``A_final`` and ``theta_u_final`` are the weights at the horizon ``t = n T`` (after
        the last sample's adaptation step), not the last row of ``A_hat`` (read at
        ``t_{n-1}``).
        """
        if self.final_state is None:
            A_end, th_end = self.A_hat[-1], self.theta_u_hat[-1]
        else:
            sl = state_layout(self.design).slices
            A_end, th_end = self.final_state[sl["A"]], self.final_state[sl["theta_u"]]
        return {
            "design": self.design.identity(),
            "mse": self.mse,
            "max_abs_delta": self.max_abs_delta,
            "saturated_fraction": self.saturated_fraction,
            "seed": self.seed,
            "disturbance": self.scenario.disturbance,
            "scenario": self.scenario.name,
            "horizon": self.scenario.horizon,
            "A0": [float(v) for v in self.A0],
            "A_final": [float(v) for v in A_end],
            "theta_u_final": [float(v) for v in th_end],
            "params": self.params.to_dict(),
        }

    def to_dict(self, signals: bool = True) -> dict[str, object]:
        """Summary plus (by default) every per-sample signal as a list."""
        out = self.summary()
        if signals:
            out["signals"] = {
                name: [float(v) for v in getattr(self, name)] for name in SIGNALS
            }
        return out

    def to_json(self, path: str | Path, *, overwrite: bool = False) -> Path:
        """Write :meth:`to_dict` as strict JSON, atomically; refuse an existing file unless
        ``overwrite``."""
        return write_json(path, self.to_dict(), overwrite=overwrite)

    def to_csv(self, path: str | Path, *, overwrite: bool = False) -> Path:
        """Write one row per sample (columns :data:`SIGNALS`, then ``A_hat_*``, ``theta_u_*``).

        Refuses an existing file unless ``overwrite``.
        """
        sl = state_layout(self.design).slices
        names = [n[len("A_hat["):-1] for n in state_names(self.design)[sl["A"]]]
        header = [*SIGNALS, *(f"A_hat_{n}" for n in names), "theta_u_1", "theta_u_2",
                  "theta_u_3"]
        path = Path(path)
        with atomic_path(path, overwrite=overwrite) as tmp, tmp.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            cols = [getattr(self, s).astype(float) for s in SIGNALS]
            for i in range(self.t.size):
                w.writerow([repr(float(c[i])) for c in cols]
                           + [repr(float(v)) for v in self.A_hat[i]]
                           + [repr(float(v)) for v in self.theta_u_hat[i]])
        return path


@dataclass(frozen=True)
class MonteCarloResult:
    """A Monte Carlo over seeds of the initial weights: per-seed figures and their spread.

    Attributes
    ----------
    seeds : numpy.ndarray of int
        Seeds whose run completed.
    mse, max_abs_delta, saturated_fraction : numpy.ndarray
        Per-seed figures (see :class:`SimulationResult`), aligned with ``seeds``.
    design, scenario
        What was run (``params`` is ``design.params``).
    diverged : tuple
        ``(seed, signal, time)`` of each run that diverged (only with ``skip_diverged``).
    """

    seeds: np.ndarray
    mse: np.ndarray
    max_abs_delta: np.ndarray
    saturated_fraction: np.ndarray
    design: Design = field(repr=False)
    scenario: Scenario = field(repr=False)
    diverged: tuple = ()

    def __post_init__(self) -> None:
        require_design(self.design)

    @property
    def params(self) -> ControllerParams:
        """The gains of the design that was run."""
        return self.design.params

    @property
    def mse_median(self) -> float:
        """Median MSE(E1) over the completed seeds (NaN if none completed).

        Diverged seeds are left out; ``percentile_band(mse, len(diverged))`` counts them.
        """
        return percentile_band(self.mse)[1]

    @property
    def mse_p05(self) -> float:
        """5th percentile of MSE(E1) over the completed seeds."""
        return percentile_band(self.mse)[0]

    @property
    def mse_p95(self) -> float:
        """95th percentile of MSE(E1) over the completed seeds."""
        return percentile_band(self.mse)[2]

    def to_dict(self) -> dict[str, object]:
        """Spread and per-seed figures (JSON-friendly), with the design's identity."""
        return {
            "design": self.design.identity(),
            "n_seeds": int(self.seeds.size),
            "seeds": [int(s) for s in self.seeds],
            "disturbance": self.scenario.disturbance,
            "scenario": self.scenario.name,
            "mse_median": self.mse_median,
            "mse_p05": self.mse_p05,
            "mse_p95": self.mse_p95,
            "mse": [float(v) for v in self.mse],
            "max_abs_delta": [float(v) for v in self.max_abs_delta],
            "saturated_fraction": [float(v) for v in self.saturated_fraction],
            "diverged": [{"seed": int(s), "signal": sig, "time": float(t)}
                         for s, sig, t in self.diverged],
            "params": self.params.to_dict(),
        }

    def to_json(self, path: str | Path, *, overwrite: bool = False) -> Path:
        """Write :meth:`to_dict` as strict JSON, atomically; refuse an existing file unless
        ``overwrite``."""
        return write_json(path, self.to_dict(), overwrite=overwrite)


def percentile_band(values: np.ndarray, n_diverged: int = 0) -> tuple[float, float, float]:
    """``(p05, median, p95)`` of ``values`` (NumPy's linear interpolation); NaN if empty.

    Parameters
    ----------
    values : numpy.ndarray
        Figures of the runs that completed.
    n_diverged : int
        Runs that diverged, counted as ``+inf`` (a diverged run's MSE is unbounded), so the
        band is over all runs rather than over the survivors: a percentile whose order
        statistics reach a diverged run is ``inf``.
    """
    vals = np.sort(np.asarray(values, dtype=float).reshape(-1))
    if isinstance(n_diverged, bool) or not isinstance(n_diverged, (int, np.integer)) \
            or n_diverged < 0:
        raise ValueError(f"n_diverged must be an integer >= 0, got {n_diverged!r}")
    total = vals.size + int(n_diverged)
    if total == 0:
        return (math.nan, math.nan, math.nan)
    if n_diverged == 0:
        return (float(np.percentile(vals, 5)), float(np.median(vals)),
                float(np.percentile(vals, 95)))
    band = []
    for q in (5.0, 50.0, 95.0):
        pos = q / 100.0 * (total - 1)
        lo = int(math.floor(pos))
        frac = pos - lo
        hi = min(lo + 1, total - 1)
        if lo >= vals.size or (frac > 0 and hi >= vals.size):
            band.append(math.inf)
        else:
            band.append(float(vals[lo] + (vals[hi] - vals[lo]) * frac) if frac > 0
                        else float(vals[lo]))
    return band[0], band[1], band[2]
