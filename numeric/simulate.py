"""Run the sampled closed loop and return typed results: one seed, or a Monte Carlo over seeds.

The rollout itself is a CasADi graph (:func:`srwnn.numeric.rollout.rollout_function`, built
with ``mapaccum``) or the compiled C rollout; there is no Python loop per sample or substep.
A Monte Carlo maps the rollout over seeds with ``Function.map(n, "thread", 2)``.
"""

from __future__ import annotations

import csv
import functools
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from srwnn.numeric.initial import initial_weights
from srwnn.numeric.rollout import LOG_FIELDS, rollout_function, state_layout
from srwnn.symbolic.controller import controller_layout
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios import Scenario, paper_scenario

BACKENDS = ("casadi", "c")

#: A signal whose magnitude exceeds this is treated as diverged (before it overflows).
DIVERGENCE_BOUND = 1e8

#: Per-sample signals of :class:`SimulationResult`, in CSV column order.
SIGNALS = (
    "t", "psi", "psi_d", "r", "delta", "E1", "E2", "Omega", "Omega_hat", "delta_u_hat",
    "saturated",
)

#: Seeds per ``map`` call of a Monte Carlo: small enough for a live progress bar.
MC_CHUNK = 25


def _check_backend(backend: str) -> str:
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    return backend


def _refuse_overwrite(path: Path, overwrite: bool) -> Path:
    path = Path(path)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path} exists; pass overwrite=True to replace it")
    return path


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
        Initial SRWNN weights.
    params, scenario
        What was run.
    final_state : numpy.ndarray or None
        The closed-loop state ``z`` (:class:`srwnn.numeric.rollout.StateLayout`) after the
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
    params: ControllerParams = field(repr=False)
    scenario: Scenario = field(repr=False)
    final_state: np.ndarray | None = field(default=None, repr=False)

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
        """The scalar figures of the run (JSON-friendly).

        ``A_final`` and ``theta_u_final`` are the weights at the horizon ``t = n T`` (after
        the last sample's adaptation step), not the last row of ``A_hat`` (read at
        ``t_{n-1}``).
        """
        if self.final_state is None:
            A_end, th_end = self.A_hat[-1], self.theta_u_hat[-1]
        else:
            sl = state_layout(self.params).slices
            A_end, th_end = self.final_state[sl["A"]], self.final_state[sl["theta_u"]]
        return {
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
        """Write :meth:`to_dict` as JSON; refuse an existing file unless ``overwrite``."""
        path = _refuse_overwrite(Path(path), overwrite)
        path.write_text(json.dumps(self.to_dict(), indent=1) + "\n")
        return path

    def to_csv(self, path: str | Path, *, overwrite: bool = False) -> Path:
        """Write one row per sample (columns :data:`SIGNALS`, then ``A_hat_*``, ``theta_u_*``).

        Refuses an existing file unless ``overwrite``.
        """
        path = _refuse_overwrite(Path(path), overwrite)
        names = controller_layout(self.params).names()
        header = [*SIGNALS, *(f"A_hat_{n}" for n in names), "theta_u_1", "theta_u_2",
                  "theta_u_3"]
        with path.open("w", newline="") as fh:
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
    params, scenario
        What was run.
    diverged : tuple
        ``(seed, signal, time)`` of each run that diverged (only with ``skip_diverged``).
    """

    seeds: np.ndarray
    mse: np.ndarray
    max_abs_delta: np.ndarray
    saturated_fraction: np.ndarray
    params: ControllerParams = field(repr=False)
    scenario: Scenario = field(repr=False)
    diverged: tuple = ()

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
        """Spread and per-seed figures (JSON-friendly)."""
        return {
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
        """Write :meth:`to_dict` as JSON; refuse an existing file unless ``overwrite``."""
        path = _refuse_overwrite(Path(path), overwrite)
        path.write_text(json.dumps(self.to_dict(), indent=1) + "\n")
        return path


# Frozen dataclasses hash by value, so the built graphs are cached per (params, scenario).
# The scenario's heading callable is excluded from equality; it is added to the key by id.
@functools.lru_cache(maxsize=32)
def _rollout_cached(params: ControllerParams, scenario: Scenario, heading_id: int,
                    n: int) -> ca.Function:
    return rollout_function(params, scenario, n)


@functools.lru_cache(maxsize=32)
def _mapped_cached(params: ControllerParams, scenario: Scenario, heading_id: int, n: int,
                   width: int) -> ca.Function:
    return _rollout_cached(params, scenario, heading_id, n).map(width, "thread", 2)


def _rollout(params: ControllerParams, scenario: Scenario, n: int) -> ca.Function:
    return _rollout_cached(params, scenario, id(scenario.heading), n)


def _compiled(params: ControllerParams, scenario: Scenario, n: int) -> Callable:
    from srwnn.numeric.compiled import compiled_rollout  # lazily: it may run the compiler

    return compiled_rollout(params, scenario, n)


def _compiled_batch(params: ControllerParams, scenario: Scenario, n: int,
                    z0s: list[np.ndarray], t: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Compiled runs of a chunk, by the threaded batch rollout (2 threads)."""
    from srwnn.numeric.compiled import compiled_rollout_batch  # compiles on first use

    batch = compiled_rollout_batch(params, scenario, n)(np.vstack(z0s), t, full=True,
                                                        threads=2)
    return [(batch.Z[i], batch.LOG[i]) for i in range(len(z0s))]  # n_batch x rows x samples


def initial_state(
    params: ControllerParams, scenario: Scenario, seed: int | None = 0, A0: object | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The closed-loop state ``z0`` (:class:`StateLayout`) :func:`simulate` starts from.

    Returns
    -------
    z0 : numpy.ndarray
        ``[psi0, r0, A0, mem = 0, theta_u = 0]``.
    A0 : numpy.ndarray
        The initial weights: ``A0`` if given, else the draw of ``seed``.

    Raises
    ------
    ValueError
        Bad ``seed`` or ``A0``.
    """
    layout = controller_layout(params)
    if A0 is None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
        A = initial_weights(layout, int(seed))
    else:
        A = np.asarray(A0, dtype=float).reshape(-1)
        if A.size != layout.size or not np.all(np.isfinite(A)):
            raise ValueError(
                f"A0 must be {layout.size} finite numbers, got {np.asarray(A0).tolist()!r}"
            )
    z0 = state_layout(params).pack([scenario.psi0, scenario.r0], A)
    return z0, A


def first_divergence(names: Sequence[str], rows: np.ndarray, t: np.ndarray,
                     bound: float = DIVERGENCE_BOUND) -> tuple[str, float, float] | None:
    """Find the first sample at which a signal is non-finite or exceeds ``bound``.

    Parameters
    ----------
    names : sequence of str
        Signal name of each row of ``rows``.
    rows : numpy.ndarray
        ``len(names) x n`` signals.
    t : numpy.ndarray
        Time of each column.
    bound : float
        Magnitude treated as divergence.

    Returns
    -------
    tuple or None
        ``(signal, time, value)`` of the earliest offence (first row on ties), or ``None``.
    """
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(rows) | (np.abs(rows) > bound)
    if not bad.any():
        return None
    cols = np.where(bad.any(axis=0))[0]
    j = int(cols[0])
    i = int(np.where(bad[:, j])[0][0])
    return names[i], float(t[j]), float(rows[i, j])


def state_names(params: ControllerParams) -> list[str]:
    """Name of each entry of the closed-loop state ``z`` (:class:`StateLayout` order).

    ``psi``, ``r``, ``A_hat[<weight>]`` (eq. 9 order), ``mem[q]``, ``theta_u_hat[1..3]`` and,
    in the recurrent gradient mode, ``dmem_dA[q]`` (column-major).
    """
    lay = controller_layout(params)
    names = ["psi", "r", *(f"A_hat[{n}]" for n in lay.names()),
             *(f"mem[{q}]" for q in range(lay.n_pairs)), "theta_u_hat[1]",
             "theta_u_hat[2]", "theta_u_hat[3]"]
    sl = state_layout(params)
    names += [f"dmem_dA[{q}]" for q in range(sl.size - len(names))]
    return names


def check_rollout(params: ControllerParams, z0: np.ndarray, Z: np.ndarray, LOG: np.ndarray,
                  t: np.ndarray, seed: int | None, dt: float | None = None) -> None:
    """Raise :class:`DivergenceError` at the first non-finite or runaway sample of a rollout.

    ``Z`` holds the states after each step, ``LOG`` the :data:`LOG_FIELDS` at the grid
    times ``t``; ``dt`` is the grid spacing (``params.T`` by default).
    """
    # The state after sample n belongs to t_{n+1}; check it beside the log of t_n.
    hit_log = first_divergence(LOG_FIELDS, LOG, t)
    hit_z = first_divergence(state_names(params), Z, t + (params.T if dt is None else dt))
    hits = [h for h in (hit_log, hit_z) if h is not None]
    if hits:
        signal, time, value = min(hits, key=lambda h: h[1])
        raise DivergenceError(signal, time, value,
                              f"seed {seed}" if seed is not None else "given A0")


def _result(params: ControllerParams, scenario: Scenario, z0: np.ndarray, A0: np.ndarray,
            Z: np.ndarray, LOG: np.ndarray, seed: int | None) -> SimulationResult:
    s = state_layout(params).slices
    before = np.hstack([z0[:, None], Z[:, :-1]])  # state read at t_n
    log = dict(zip(LOG_FIELDS, LOG, strict=True))
    return SimulationResult(
        t=log["t"].copy(), psi=before[0].copy(), psi_d=log["psi_d"].copy(),
        r=before[1].copy(), delta=log["delta"].copy(), E1=log["E1"].copy(),
        E2=log["E2"].copy(), Omega=log["Omega"].copy(), Omega_hat=log["Omega_hat"].copy(),
        delta_u_hat=log["delta_u_hat"].copy(), A_hat=before[s["A"]].T.copy(),
        theta_u_hat=before[s["theta_u"]].T.copy(), saturated=log["saturated"] > 0.5,
        delta_unsat=log["delta_unsat"].copy(), seed=seed, A0=A0, params=params,
        scenario=scenario, final_state=Z[:, -1].copy(),
    )


def simulate(
    params: ControllerParams | None = None,
    scenario: Scenario | None = None,
    *,
    seed: int | None = 0,
    A0: object | None = None,
    backend: str = "casadi",
) -> SimulationResult:
    """Simulate the sampled closed loop over the scenario's horizon.

    Parameters
    ----------
    params : ControllerParams, optional
        Defaults to Section IV / Table 1.
    scenario : Scenario, optional
        Defaults to the paper scenario with the disturbance.
    seed : int, optional
        Seed of the initial weights (:func:`srwnn.numeric.initial.initial_weights`); ignored
        when ``A0`` is given.
    A0 : array_like, optional
        Initial SRWNN weights (eq. 9 order) instead of a seeded draw.
    backend : {"casadi", "c"}
        ``"casadi"``: the ``mapaccum`` graph in CasADi's virtual machine; ``"c"``: the
        compiled rollout of :mod:`srwnn.numeric.compiled`.

    Returns
    -------
    SimulationResult

    Raises
    ------
    ValueError
        Bad seed, ``A0`` or backend.
    DivergenceError
        A signal became non-finite or exceeded :data:`DIVERGENCE_BOUND`; the error names the
        first offending signal and its time.
    """
    params = ControllerParams() if params is None else params
    scenario = paper_scenario() if scenario is None else scenario
    _check_backend(backend)
    z0, A = initial_state(params, scenario, seed, A0)
    used_seed = None if A0 is not None else int(seed)
    n = scenario.n_samples(params.T)
    t = np.arange(n) * params.T
    if backend == "casadi":
        Z, LOG = _rollout(params, scenario, n)(z0, t[None, :])
    else:
        Z, LOG = _compiled(params, scenario, n)(z0, t)
    Z = np.asarray(Z, dtype=float).reshape(z0.size, n)
    LOG = np.asarray(LOG, dtype=float).reshape(len(LOG_FIELDS), n)
    check_rollout(params, z0, Z, LOG, t, used_seed)
    return _result(params, scenario, z0, A, Z, LOG, used_seed)


def _seed_list(seeds: object) -> np.ndarray:
    if isinstance(seeds, (int, np.integer)) and not isinstance(seeds, bool):
        if seeds < 1:
            raise ValueError(f"seeds must be >= 1, got {seeds!r}")
        return np.arange(int(seeds))
    arr = np.asarray(list(seeds))  # type: ignore[arg-type]
    if arr.size == 0 or arr.dtype.kind not in "iu" or np.any(arr < 0):
        raise ValueError(f"seeds must be non-negative integers, got {seeds!r}")
    return arr.astype(int)


def monte_carlo(
    params: ControllerParams | None = None,
    scenario: Scenario | None = None,
    seeds: int | Sequence[int] = 100,
    *,
    backend: str = "casadi",
    progress: bool = False,
    skip_diverged: bool = False,
) -> MonteCarloResult:
    """Run the closed loop for many seeds of the initial weights.

    Parameters
    ----------
    params, scenario
        As for :func:`simulate`.
    seeds : int or sequence of int
        ``N`` for seeds ``0..N-1``, or the seeds themselves.
    backend : {"casadi", "c"}
        ``"casadi"`` maps the rollout over the seeds (``Function.map(k, "thread", 2)``);
        ``"c"`` runs each chunk of :data:`MC_CHUNK` seeds through the compiled batch
        rollout on 2 threads.
    progress : bool
        Show a tqdm progress bar on stderr.
    skip_diverged : bool
        Record diverged seeds in ``MonteCarloResult.diverged`` instead of raising (for
        sensitivity sweeps into unstable regions).

    Returns
    -------
    MonteCarloResult

    Raises
    ------
    DivergenceError
        For the first seed (in order) whose run diverged, unless ``skip_diverged``; the
        message names the seed.
    """
    from tqdm import tqdm

    params = ControllerParams() if params is None else params
    scenario = paper_scenario() if scenario is None else scenario
    _check_backend(backend)
    seed_arr = _seed_list(seeds)
    n = scenario.n_samples(params.T)
    t = np.arange(n) * params.T
    nz = state_layout(params).size
    nl = len(LOG_FIELDS)
    rows = {"mse": [], "max_abs_delta": [], "saturated_fraction": []}
    done: list[int] = []
    diverged: list[tuple[int, str, float]] = []
    bar = tqdm(total=seed_arr.size, disable=not progress, unit="seed", desc="monte carlo",
               leave=False)
    try:
        for start in range(0, seed_arr.size, MC_CHUNK):
            chunk = seed_arr[start:start + MC_CHUNK]
            z0s = [initial_state(params, scenario, int(s), None)[0] for s in chunk]
            if backend == "casadi":
                f = _mapped_cached(params, scenario, id(scenario.heading), n, chunk.size)
                Zs, LOGs = f(np.column_stack(z0s), np.tile(t, chunk.size)[None, :])
                Zs = np.asarray(Zs).reshape(nz, chunk.size, n)
                LOGs = np.asarray(LOGs).reshape(nl, chunk.size, n)
                runs = [(Zs[:, i, :], LOGs[:, i, :]) for i in range(chunk.size)]
            else:
                runs = _compiled_batch(params, scenario, n, z0s, t)
            for s, z0, (Z, LOG) in zip(chunk, z0s, runs, strict=True):
                Z = Z.reshape(nz, n)
                LOG = LOG.reshape(nl, n)
                try:
                    check_rollout(params, z0, Z, LOG, t, int(s))
                except DivergenceError as exc:
                    if not skip_diverged:
                        raise
                    diverged.append((int(s), exc.signal, exc.time))
                    continue
                done.append(int(s))
                log = dict(zip(LOG_FIELDS, LOG, strict=True))
                rows["mse"].append(float(np.mean(log["E1"] ** 2)))
                rows["max_abs_delta"].append(float(np.max(np.abs(log["delta"]))))
                rows["saturated_fraction"].append(float(np.mean(log["saturated"] > 0.5)))
            bar.update(chunk.size)
    finally:
        bar.close()
    return MonteCarloResult(
        seeds=np.asarray(done, dtype=int), params=params, scenario=scenario,
        diverged=tuple(diverged), **{k: np.asarray(v, dtype=float) for k, v in rows.items()},
    )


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
