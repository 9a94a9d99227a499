"""Parallel evaluation of a search's candidates on Dask (``dask.distributed``).

One task is a batch of rollouts in the compiled kernel (:mod:`srwnn.numeric.tuning.kernel`),
never one rollout. The kernel's source is scattered once to every worker and built there
once per process (:func:`srwnn.numeric.tuning.kernel.load_kernel`; ``client.run`` warms every
worker up before the first task, so no compile lands inside a timed task). Results are
gathered in submission order, so they never depend on which worker finished first: the same
seed gives the same design with 1, 2 or 20 workers, local or remote.
"""

from __future__ import annotations

import functools
import os
import statistics
import time

import numpy as np

from srwnn.numeric.tuning.cluster import dask_client
from srwnn.numeric.tuning.gains import CORE_GAINS, gain_value
from srwnn.numeric.tuning.kernel import KernelSpec, load_kernel, load_stats
from srwnn.numeric.tuning.search import RunSet, run_set
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.scenarios.catalog import paper_scenario

#: Default most rollouts per task: the smallest batch whose scheduling overhead stayed under
#: 5 % of the task on this (shared, loaded) 2-core machine (benchmarks/bench_tune.py,
#: docs/tuning.md). A generation is still split into at least one task per worker.
BATCH_SIZE = 1024


def _warm(spec: KernelSpec) -> str:
    """Worker side: build (or find) the kernel; return its digest."""
    return load_kernel(spec).spec.digest


def run_batch(spec: KernelSpec, z0: np.ndarray, p: np.ndarray, n_steps: int,
              T: float) -> np.ndarray:
    """Worker side: one task, ``len(z0)`` rollouts of the kernel (see ``Kernel.run``)."""
    return load_kernel(spec).run(z0, p, np.arange(n_steps) * T)


def worker_stats() -> dict[str, object]:
    """Worker side: :func:`srwnn.numeric.tuning.kernel.load_stats` of this worker process."""
    return load_stats()


class DaskEvaluator:
    """``evaluate(runs, P)`` (:data:`srwnn.numeric.tuning.search.Evaluate`) on a Dask client.

    Parameters
    ----------
    client : distributed.Client
    batch_size : int
        Rollouts per task (:data:`BATCH_SIZE` by default).
    """

    def __init__(self, client: object, batch_size: int = BATCH_SIZE) -> None:
        if isinstance(batch_size, bool) or not isinstance(batch_size, int) or batch_size < 1:
            raise ValueError(f"batch_size must be an integer >= 1, got {batch_size!r}")
        self.client = client
        self.batch_size = batch_size
        self._specs: dict[str, object] = {}
        self.tasks = 0

    def _spec_future(self, spec: KernelSpec) -> object:
        fut = self._specs.get(spec.digest)
        if fut is None:
            self.client.run(_warm, spec)  # every worker builds it now, once
            fut = self.client.scatter(spec, broadcast=True, hash=False)
            self._specs[spec.digest] = fut
        return fut

    def warm(self, runs: RunSet) -> None:
        """Build every kernel of ``runs`` on every worker (before any timing)."""
        for spec in runs.specs:
            self._spec_future(spec)

    def __call__(self, runs: RunSet, P: np.ndarray) -> np.ndarray:
        P = np.atleast_2d(np.asarray(P, dtype=float))
        futures, shapes = [], []
        n_workers = max(1, len(self.client.scheduler_info().get("workers", {})))
        rows = P.shape[0] * runs.per_manoeuvre
        # at most batch_size rollouts a task, and at least one task per worker; the split
        # changes no result (each rollout is computed alone), only the wall time
        size = max(1, min(self.batch_size, -(-rows // n_workers)))
        for spec, n, z0 in zip(runs.specs, runs.n_steps, runs.z0, strict=True):
            fut = self._spec_future(spec)
            Z = np.tile(z0, (P.shape[0], 1))  # candidate-major, seed-minor
            PP = np.repeat(P, z0.shape[0], axis=0)
            for lo in range(0, Z.shape[0], size):
                hi = min(lo + size, Z.shape[0])
                futures.append(self.client.submit(run_batch, fut, Z[lo:hi], PP[lo:hi], n,
                                                  runs.T, pure=False))
            shapes.append(z0.shape[0])
        self.tasks += len(futures)
        try:
            parts = self.client.gather(futures)  # in submission order
        except BaseException:
            for f in futures:
                f.cancel()
            raise
        blocks, k = [], 0
        for n_seeds in shapes:
            rows = P.shape[0] * n_seeds
            got, acc = [], 0
            while acc < rows:
                got.append(parts[k])
                acc += parts[k].shape[0]
                k += 1
            blocks.append(np.vstack(got).reshape(P.shape[0], n_seeds, -1))
        return np.concatenate(blocks, axis=1)


def _median_time(fn: object, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def tune_benchmark(design: Design, *, quick: bool = False, seeds: int = 16,
                   batch_sizes: tuple[int, ...] = (1, 4, 16, 64, 256, 1024)
                   ) -> dict[str, object]:
    """``srwnn bench``'s tune section: evaluations per second and Dask overhead per task.

    An evaluation is one candidate (``design``'s gains) scored on ``seeds`` rollouts of the paper
    scenario (60 s, 600 samples). Figures: the kernel in this process (one thread, no Dask);
    evaluations per second through a LocalCluster of 1 and 2 workers, for one large generation (64
    candidates in tasks of :data:`BATCH_SIZE`) and for the search loop's generation (8 candidates,
    CMA-ES's default population for 5 gains); the scheduling overhead per task against the batch
    size (1 worker: wall time per task minus the kernel's own time for the same batch, and its
    share of the wall time), and the smallest batch whose overhead stays under 5 %.

    Returns
    -------
    dict
        ``design`` (its identity) and JSON-friendly figures (seconds, per-second rates,
        fractions).
    """
    reps = 3 if quick else 5
    d = require_design(design)
    runs = run_set(d, [paper_scenario()], range(seeds), CORE_GAINS)
    spec, n, z0 = runs.specs[0], runs.n_steps[0], runs.z0[0]
    kern = load_kernel(spec)
    gains = np.array([gain_value(d, g) for g in CORE_GAINS])
    t = np.arange(n) * runs.T
    rng = np.random.default_rng(0)

    def batch(b: int) -> tuple[np.ndarray, np.ndarray]:
        rows = rng.integers(0, z0.shape[0], b)
        return z0[rows], np.tile(gains, (b, 1))

    Z, P = batch(256)
    kernel_s = _median_time(lambda: kern.run(Z, P, t), reps) / 256
    out: dict[str, object] = {
        "design": d.identity(),
        "load_average_1min_at_start": os.getloadavg()[0],
        "evaluation": f"1 candidate x {seeds} seeds of the paper scenario ({n} samples)",
        "kernel_rollouts_per_s_1_thread": 1.0 / kernel_s,
        "kernel_evaluations_per_s_1_thread": 1.0 / (kernel_s * seeds),
    }
    big = np.tile(gains, (64, 1))  # one design for all: the same work per rollout, no early stop
    small = big[:8]
    for workers in (1, 2):
        with dask_client(workers=workers) as client:
            evaluator = DaskEvaluator(client)
            evaluator.warm(runs)
            evaluator(runs, small)  # first round trips (connections, deserialisation)
            t_big = _median_time(functools.partial(evaluator, runs, big), reps)
            t_small = _median_time(functools.partial(evaluator, runs, small), reps)
            out[f"evaluations_per_s_{workers}_workers"] = 64 / t_big
            out[f"search_generation_evaluations_per_s_{workers}_workers"] = 8 / t_small
            # the kernel's own time per 256-rollout task with all workers busy: when it grows
            # with the workers, the cores are shared (other load), not Dask's doing
            Z, P = batch(256)
            fut = client.scatter(spec, broadcast=True, hash=False)
            inner = client.gather([client.submit(timed_batch, fut, Z, P, n, runs.T,
                                                 pure=False) for _ in range(2 * workers)])
            out[f"kernel_s_per_256_rollout_task_{workers}_workers"] = float(np.median(inner))
            if workers == 1:
                out["overhead"] = _overhead(client, spec, batch, n, runs.T, batch_sizes,
                                            reps)
    out["load_average_1min_at_end"] = os.getloadavg()[0]
    under = [row["batch_size"] for row in out["overhead"] if row["overhead_fraction"] < 0.05]
    out["batch_size_under_5_percent"] = min(under) if under else None
    out["speedup_2_workers"] = (out["evaluations_per_s_2_workers"]
                                / out["evaluations_per_s_1_workers"])
    return out


def timed_batch(spec: KernelSpec, z0: np.ndarray, p: np.ndarray, n_steps: int,
                T: float) -> float:
    """Worker side: :func:`run_batch`, returning the seconds the kernel itself took."""
    kern = load_kernel(spec)
    t = np.arange(n_steps) * T
    t0 = time.perf_counter()
    kern.run(z0, p, t)
    return time.perf_counter() - t0


def _overhead(client: object, spec: KernelSpec, batch: object, n: int, T: float,
              batch_sizes: tuple[int, ...], reps: int) -> list:
    # the kernel's time is taken inside each task, so load drifts hit both sides alike
    fut = client.scatter(spec, broadcast=True, hash=False)
    rows = []
    for b in batch_sizes:
        Z, P = batch(b)
        k = max(6, min(200, 4096 // b))
        walls, inner = [], []
        for _ in range(reps):
            t0 = time.perf_counter()
            inner += client.gather([client.submit(timed_batch, fut, Z, P, n, T, pure=False)
                                    for _ in range(k)])
            walls.append((time.perf_counter() - t0) / k)
        wall, compute = statistics.median(walls), statistics.median(inner)
        over = max(wall - compute, 0.0)
        rows.append({"batch_size": b, "tasks": k, "kernel_s_per_task": compute,
                     "wall_s_per_task": wall, "overhead_s_per_task": over,
                     "overhead_fraction": over / wall})
    return rows
