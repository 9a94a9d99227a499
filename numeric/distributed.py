"""Parallel evaluation of a search's candidates on Dask (``dask.distributed``).

One task is a batch of rollouts in the compiled kernel (:mod:`srwnn.numeric.tuning_kernel`),
never one rollout. The kernel's source is scattered once to every worker and built there
once per process (:func:`srwnn.numeric.tuning_kernel.load_kernel`; ``client.run`` warms every
worker up before the first task, so no compile lands inside a timed task). Results are
gathered in submission order, so they never depend on which worker finished first: the same
seed gives the same design with 1, 2 or 20 workers, local or remote.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import numpy as np

from srwnn.numeric.tuning import RunSet
from srwnn.numeric.tuning_kernel import KernelSpec, load_kernel, load_stats

#: Default rollouts per task: the smallest batch whose scheduling overhead stayed under 5 %
#: of the task on this 2-core machine (benchmarks/bench_tune.py, docs/tuning.md).
BATCH_SIZE = 64


def _warm(spec: KernelSpec) -> str:
    """Worker side: build (or find) the kernel; return its digest."""
    return load_kernel(spec).spec.digest


def run_batch(spec: KernelSpec, z0: np.ndarray, p: np.ndarray, n_steps: int,
              T: float) -> np.ndarray:
    """Worker side: one task, ``len(z0)`` rollouts of the kernel (see ``Kernel.run``)."""
    return load_kernel(spec).run(z0, p, np.arange(n_steps) * T)


def worker_stats() -> dict[str, object]:
    """Worker side: :func:`srwnn.numeric.tuning_kernel.load_stats` of this worker process."""
    return load_stats()


@contextlib.contextmanager
def dask_client(scheduler: str | None = None, workers: int = 1) -> Iterator[object]:
    """A Dask client: a local cluster of ``workers`` processes, or ``scheduler``'s cluster.

    Parameters
    ----------
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a running ``dask scheduler``; ``None`` starts a
        ``LocalCluster(n_workers=workers, threads_per_worker=1, processes=True)``.
    workers : int
        Worker processes of the local cluster (ignored with ``scheduler``).

    Raises
    ------
    ValueError
        ``workers`` < 1, or a scheduler address that is not ``tcp://HOST:PORT``.
    """
    from dask.distributed import Client, LocalCluster

    if scheduler is None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, host="127.0.0.1")
        client = Client(cluster)
        try:
            yield client
        finally:
            client.close()
            cluster.close()
        return
    if not isinstance(scheduler, str) or not scheduler.startswith(("tcp://", "tls://")):
        raise ValueError(f"scheduler must be an address tcp://HOST:PORT, got {scheduler!r}")
    client = Client(scheduler, timeout="20s")
    try:
        yield client
    finally:
        client.close()


class DaskEvaluator:
    """``evaluate(runs, P)`` (:data:`srwnn.numeric.tuning.Evaluate`) on a Dask client.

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
        for spec, n, z0 in zip(runs.specs, runs.n_steps, runs.z0, strict=True):
            fut = self._spec_future(spec)
            Z = np.tile(z0, (P.shape[0], 1))  # candidate-major, seed-minor
            PP = np.repeat(P, z0.shape[0], axis=0)
            for lo in range(0, Z.shape[0], self.batch_size):
                hi = min(lo + self.batch_size, Z.shape[0])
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
