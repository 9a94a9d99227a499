"""Run the sampled closed loop and return typed results: one seed, or a Monte Carlo over seeds.

The rollout itself is a CasADi graph (:func:`srwnn.numeric.simulate.rollout.rollout_function`,
built
with ``mapaccum``) or the compiled C rollout; there is no Python loop per sample or substep.
A Monte Carlo maps the rollout over seeds with ``Function.map(n, "thread", 2)``.
"""

from __future__ import annotations

import collections
from collections.abc import Callable, Sequence

import casadi as ca
import numpy as np
from tqdm import tqdm

from srwnn.numeric.codegen.load import compiled_rollout, compiled_rollout_batch
from srwnn.numeric.memory import check_memory, memory_estimate, rollout_copies
from srwnn.numeric.simulate.divergence import check_rollout
from srwnn.numeric.simulate.measurement import Measurement, as_measurement, noise_seed
from srwnn.numeric.simulate.results import MonteCarloResult, SimulationResult
from srwnn.numeric.simulate.rollout import LOG_FIELDS, rollout_function
from srwnn.numeric.state import start_state, state_layout
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.scenarios.catalog import Scenario, as_scenario

BACKENDS = ("casadi", "c")

#: Seeds per ``map`` call of a Monte Carlo: small enough for a live progress bar.
MC_CHUNK = 25


#: Most controller samples one run may have: 10^7 (a 300-digit N_STEPS is a typo, not a run).
MAX_SAMPLES = 10**7


def check_samples(scenario: Scenario, T: float) -> int:
    """The number of samples of ``scenario`` at period ``T``; refuse a bad period.

    Raises
    ------
    ValueError
        If ``T`` exceeds the horizon or gives more than :data:`MAX_SAMPLES` samples.
    """
    if T > scenario.horizon:
        raise ValueError(f"period must lie in (0, horizon = {scenario.horizon:g}] s, got {T!r}")
    ratio = scenario.horizon / T
    if ratio > MAX_SAMPLES:
        raise ValueError(
            f"period {T!r} gives {ratio:.3g} samples over {scenario.horizon:g} s; at most "
            f"{MAX_SAMPLES:.0e} are allowed")
    return scenario.n_samples(T)


def check_run_memory(design: Design, n: int, *, seeds: int = 1, backend: str = "casadi",
                     what: str = "", measurement: Measurement | None = None) -> float:
    """Refuse ``seeds`` runs of ``n`` samples whose memory estimate is too large.

    One run at a time, or a Monte Carlo chunk of :data:`MC_CHUNK` seeds, holds its
    trajectories (:func:`srwnn.numeric.memory.rollout_copies`); every seed keeps a few
    figures. The estimate and its bound are :mod:`srwnn.numeric.memory`'s.

    Raises
    ------
    ValueError
        Naming ``what`` (default: the runs and samples).
    """
    rows = state_layout(design, measurement).size + len(LOG_FIELDS)
    need = memory_estimate(floats=rows * n, copies=rollout_copies(backend, min(seeds, MC_CHUNK)),
                           numbers=4 * seeds)
    return check_memory(what or f"{seeds} run(s) of {n} samples", need)


def _check_backend(backend: str) -> str:
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    return backend


#: Built rollout graphs, per (design content, scenario, heading, n, width). The design and
#: the heading are kept in the value so the ids in the key stay theirs.
_CACHE: collections.OrderedDict = collections.OrderedDict()
_CACHE_SIZE = 32


def _cached(kind: str, design: Design, scenario: Scenario, n: int, width: int,
            build: Callable[[], object], measurement: Measurement | None = None) -> object:
    key = (kind, design.key(), scenario, id(scenario.heading), n, width, measurement)
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key][0]
    value = build()
    _CACHE[key] = (value, design, scenario.heading)
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return value


def _rollout(design: Design, scenario: Scenario, n: int,
             measurement: Measurement | None = None) -> ca.Function:
    return _cached("rollout", design, scenario, n, 1,
                   lambda: rollout_function(design, scenario, n, measurement), measurement)


def _mapped(design: Design, scenario: Scenario, n: int, width: int,
            measurement: Measurement | None = None) -> ca.Function:
    return _cached("mapped", design, scenario, n, width,
                   lambda: _rollout(design, scenario, n, measurement).map(width, "thread", 2),
                   measurement)


def _compiled(design: Design, scenario: Scenario, n: int,
              measurement: Measurement | None = None) -> Callable:
    return compiled_rollout(design, scenario, n, measurement)  # compiles on first use


def _compiled_batch(design: Design, scenario: Scenario, n: int,
                    z0s: list[np.ndarray], t: np.ndarray,
                    measurement: Measurement | None = None
                    ) -> list[tuple[np.ndarray, np.ndarray]]:
    """Compiled runs of a chunk, by the threaded batch rollout (2 threads)."""
    batch = compiled_rollout_batch(design, scenario, n, measurement)(
        np.vstack(z0s), t, full=True, threads=2)
    return [(batch.Z[i], batch.LOG[i]) for i in range(len(z0s))]  # n_batch x rows x samples


def initial_state(
    design: Design, scenario: Scenario, seed: int | None = 0,
    A0: object | None = None, *, measurement: Measurement | None = None,
    noise: float | None = None, x0: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The closed-loop state ``z0`` (:class:`StateLayout`) :func:`simulate` starts from.

    Parameters
    ----------
    measurement : Measurement, optional
        The run's sensor effects; with noise, the generator starts at ``noise`` (by default
        :func:`srwnn.numeric.simulate.measurement.noise_seed` of the weight seed).
    x0 : numpy.ndarray, optional
        The plant state to start from (a plant family's member); the plant's own by default.

    Returns
    -------
    z0 : numpy.ndarray
        ``[x0 (the plant's, with the scenario's heading), A0, mem = 0, theta_u = 0]``.
    A0 : numpy.ndarray
        The initial weights: ``A0`` if given, else the network's draw for ``seed``.

    Raises
    ------
    ValueError
        Bad ``seed`` or ``A0``, or a network without an initial draw and no ``A0``.
    """
    design = require_design(design)
    net = design.approximator
    if A0 is None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
        if net.init is None:
            raise ValueError(f"A0 must be given: approximator {net.name!r} has no initial "
                             "weight draw (init)")
        A = net.draw(np.random.default_rng(int(seed)))  # checked: the user's code
    else:
        try:
            A = np.asarray(A0, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise ValueError(f"A0 must be {net.n_A} finite numbers, got {A0!r}") from None
    if A.size != net.n_A or not np.all(np.isfinite(A)):
        raise ValueError(
            f"A0 must be {net.n_A} finite numbers, got {np.asarray(A).tolist()!r}"
        )
    meas = as_measurement(measurement)
    if meas.noise_r > 0 and noise is None:
        noise = noise_seed(0 if seed is None else int(seed))
    return start_state(design, scenario, A, measurement=meas, noise_seed=noise, x0=x0), A


def _heading_rows(design: Design, X: np.ndarray) -> np.ndarray:
    """``[psi, r]`` of each column of plant states ``X`` (``n_x x n``)."""
    idx = design.plant.heading_index
    if idx is not None and design.plant.n_states == 2 and idx == (0, 1):
        return X[:2]
    f = design.plant.heading.map(X.shape[1])
    return np.asarray(f(X), dtype=float).reshape(2, X.shape[1])


def _result(design: Design, scenario: Scenario, z0: np.ndarray, A0: np.ndarray,
            Z: np.ndarray, LOG: np.ndarray, seed: int | None,
            measurement: Measurement | None = None) -> SimulationResult:
    s = state_layout(design, measurement).slices
    before = np.hstack([z0[:, None], Z[:, :-1]])  # state read at t_n
    heading = _heading_rows(design, before[s["x"]])
    log = dict(zip(LOG_FIELDS, LOG, strict=True))
    return SimulationResult(
        t=log["t"].copy(), psi=heading[0].copy(), psi_d=log["psi_d"].copy(),
        r=heading[1].copy(), delta=log["delta"].copy(), E1=log["E1"].copy(),
        E2=log["E2"].copy(), Omega=log["Omega"].copy(), Omega_hat=log["Omega_hat"].copy(),
        delta_u_hat=log["delta_u_hat"].copy(), A_hat=before[s["A"]].T.copy(),
        theta_u_hat=before[s["theta_u"]].T.copy(), saturated=log["saturated"] > 0.5,
        delta_unsat=log["delta_unsat"].copy(), seed=seed, A0=A0, design=design,
        scenario=scenario, final_state=Z[:, -1].copy(),
    )


def simulate(
    design: Design,
    scenario: Scenario | None = None,
    *,
    seed: int | None = 0,
    A0: object | None = None,
    backend: str = "casadi",
    measurement: Measurement | None = None,
    noise: float | None = None,
    x0: np.ndarray | None = None,
) -> SimulationResult:
    """Simulate the sampled closed loop over the scenario's horizon.

    Parameters
    ----------
    design : Design
    scenario : Scenario, optional
        Defaults to the paper scenario with the disturbance.
    seed : int, optional
        Seed of the initial weights (the network's draw, ``design.approximator.init``);
        ignored when ``A0`` is given.
    A0 : array_like, optional
        Initial network weights (eq. 9 order for the SRWNN) instead of a seeded draw.
    backend : {"casadi", "c"}
        ``"casadi"``: the ``mapaccum`` graph in CasADi's virtual machine; ``"c"``: the
        compiled rollout of :mod:`srwnn.numeric.codegen.load`.
    measurement : Measurement, optional
        Heading-rate noise and delay between the plant and the controller (none by
        default); ``noise`` seeds its generator (:func:`initial_state`).
    x0 : numpy.ndarray, optional
        The plant state to start from (a plant family's member).

    Returns
    -------
    SimulationResult

    Raises
    ------
    ValueError
        Not a Design; bad seed, ``A0`` or backend.
    DivergenceError
        A signal became non-finite or exceeded
        :data:`srwnn.numeric.simulate.divergence.DIVERGENCE_BOUND`; the error names the first
        offending signal and its time.
    """
    design = require_design(design)
    scenario = as_scenario(scenario)
    _check_backend(backend)
    meas = as_measurement(measurement)
    z0, A = initial_state(design, scenario, seed, A0, measurement=meas, noise=noise, x0=x0)
    used_seed = None if A0 is not None else int(seed)
    n = check_samples(scenario, design.params.T)
    check_run_memory(design, n, backend=backend, measurement=meas)
    t = np.arange(n) * design.params.T
    if backend == "casadi":
        Z, LOG = _rollout(design, scenario, n, meas)(z0, t[None, :])
    else:
        Z, LOG = _compiled(design, scenario, n, meas)(z0, t)
    Z = np.asarray(Z, dtype=float).reshape(z0.size, n)
    LOG = np.asarray(LOG, dtype=float).reshape(len(LOG_FIELDS), n)
    check_rollout(design, z0, Z, LOG, t, used_seed, measurement=meas)
    return _result(design, scenario, z0, A, Z, LOG, used_seed, meas)


def _seed_list(seeds: object) -> np.ndarray:
    if isinstance(seeds, (int, np.integer)) and not isinstance(seeds, bool):
        if seeds < 1:
            raise ValueError(f"seeds must be >= 1, got {seeds!r}")
        return np.arange(int(seeds))
    try:  # a bool or another scalar is not a seed list (a bool is not a count either)
        arr = np.asarray(list(seeds))  # type: ignore[arg-type]
    except TypeError:
        raise ValueError(f"seeds must be a count >= 1 or non-negative integers, got "
                         f"{seeds!r}") from None
    if arr.size == 0 or arr.dtype.kind not in "iu" or np.any(arr < 0):
        raise ValueError(f"seeds must be non-negative integers, got {seeds!r}")
    return arr.astype(int)


def monte_carlo(
    design: Design,
    scenario: Scenario | None = None,
    seeds: int | Sequence[int] = 100,
    *,
    backend: str = "casadi",
    progress: bool = False,
    skip_diverged: bool = False,
    measurement: Measurement | None = None,
) -> MonteCarloResult:
    """Run the closed loop for many seeds of the initial weights.

    Parameters
    ----------
    design, scenario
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
    measurement : Measurement, optional
        The runs' sensor effects (noise seeded by each run's seed).

    Returns
    -------
    MonteCarloResult

    Raises
    ------
    DivergenceError
        For the first seed (in order) whose run diverged, unless ``skip_diverged``; the
        message names the seed.
    """
    design = require_design(design)
    params = design.params
    scenario = as_scenario(scenario)
    _check_backend(backend)
    seed_arr = _seed_list(seeds)
    meas = as_measurement(measurement)
    n = check_samples(scenario, params.T)
    t = np.arange(n) * params.T
    nz = state_layout(design, meas).size
    check_run_memory(design, n, seeds=seed_arr.size, backend=backend, measurement=meas)
    nl = len(LOG_FIELDS)
    rows = {"mse": [], "max_abs_delta": [], "saturated_fraction": []}
    done: list[int] = []
    diverged: list[tuple[int, str, float]] = []
    bar = tqdm(total=seed_arr.size, disable=not progress, unit="seed", desc="monte carlo",
               leave=False)
    try:
        for start in range(0, seed_arr.size, MC_CHUNK):
            chunk = seed_arr[start:start + MC_CHUNK]
            z0s = [initial_state(design, scenario, int(s), None, measurement=meas)[0]
                   for s in chunk]
            if backend == "casadi":
                f = _mapped(design, scenario, n, chunk.size, meas)
                Zs, LOGs = f(np.column_stack(z0s), np.tile(t, chunk.size)[None, :])
                Zs = np.asarray(Zs).reshape(nz, chunk.size, n)
                LOGs = np.asarray(LOGs).reshape(nl, chunk.size, n)
                runs = [(Zs[:, i, :], LOGs[:, i, :]) for i in range(chunk.size)]
            else:
                runs = _compiled_batch(design, scenario, n, z0s, t, meas)
            for s, z0, (Z, LOG) in zip(chunk, z0s, runs, strict=True):
                Z = Z.reshape(nz, n)
                LOG = LOG.reshape(nl, n)
                try:
                    check_rollout(design, z0, Z, LOG, t, int(s), measurement=meas)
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
        seeds=np.asarray(done, dtype=int), design=design, scenario=scenario,
        diverged=tuple(diverged), **{k: np.asarray(v, dtype=float) for k, v in rows.items()},
    )


__all__ = [
    "BACKENDS", "MAX_SAMPLES", "MC_CHUNK", "check_run_memory", "check_samples",
    "initial_state", "monte_carlo", "simulate",
]
