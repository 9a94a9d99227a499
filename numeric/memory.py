"""The one memory guard: a count a user gives is checked against what it will hold, first.

Every count that sizes memory (samples of a run, seeds of a Monte Carlo or a comparison,
rollouts of a benchmark, timing rounds, candidates and seeds of a search, Dask workers) goes
through :func:`check_memory` with the one estimate :func:`memory_estimate`, before any work,
so that a typo (``--seeds 100000000``, ``--horizon 1e6``) is a one-line refusal naming the
option, never ``std::bad_alloc`` or the kernel's OOM killer after minutes of work.

The estimate counts what a count holds: NumPy floats (trajectories, start states), each held
``copies`` times by the code that fills them, Python numbers (per-run results in lists and
dicts, then their JSON text) and worker processes. The factors are measured upper envelopes
(CPython 3.11, CasADi 3.8.2, this machine; peak RSS of the run minus before it):

- CasADi VM rollout (``mapaccum``, a tower of nested unrolled loops of 10 steps): 35 to 47
  copies of each trajectory float at N_w = 1 to 8 over 10^5 samples (7.3 kB a sample at
  N_w = 1; 10^6 samples reached 7 GB), so :data:`VM_COPIES` = 56;
- the VM rollout mapped over a Monte Carlo chunk (2 threads): 8 to 9 copies per seed of the
  chunk (10^4 and 10^5 samples, 25 seeds), :data:`VM_MAP_COPIES` = 12;
- the compiled rollout: 2.6 copies (one run), 3 (a batch), :data:`COMPILED_COPIES` = 4;
- a Python float in a list or dict, then its JSON text: :data:`BYTES_PER_NUMBER` = 64;
- a Dask worker process with the tuning kernel loaded: 80 MB, :data:`WORKER_BYTES` = 256 MiB.
"""

from __future__ import annotations

import math

#: Most memory one srwnn run may plan for (a quarter of this machine's 24 GiB).
MAX_BYTES = 6 * 2**30

#: Copies of each trajectory float a CasADi VM rollout holds (measured 35-47).
VM_COPIES = 56

#: Copies per seed of a VM Monte Carlo chunk (the rollout mapped over seeds; measured 8-9).
VM_MAP_COPIES = 12

#: Copies of each trajectory float the compiled rollout holds (measured 2.6-3).
COMPILED_COPIES = 4

#: Bytes of one Python number in a list or dict and then in JSON text (measured ~60).
BYTES_PER_NUMBER = 64

#: Bytes of one Dask worker process (measured 80 MB with the tuning kernel loaded).
WORKER_BYTES = 256 * 2**20


def rollout_copies(backend: str, runs: int = 1) -> int:
    """Copies of one run's trajectory floats that ``runs`` rollouts at once hold on
    ``backend`` (``"casadi"``: the VM; else compiled), measured (above)."""
    if backend == "casadi":  # a mapped chunk never holds less than one VM rollout
        return VM_COPIES if runs <= 1 else max(VM_COPIES, VM_MAP_COPIES * runs)
    return COMPILED_COPIES * max(runs, 1)


def memory_estimate(*, floats: float = 0, copies: float = 1, numbers: float = 0,
                    processes: float = 0) -> float:
    """Bytes a count will hold: ``floats`` NumPy floats held ``copies`` times, ``numbers``
    Python numbers (lists, dicts, JSON text) and ``processes`` Dask workers.

    Floats, not ints, so that a 300-digit count is estimated without building a huge int.
    """
    return (8.0 * float(floats) * float(copies) + BYTES_PER_NUMBER * float(numbers)
            + WORKER_BYTES * float(processes))


def check_memory(what: str, need: float) -> float:
    """Return ``need`` (bytes), or raise ``ValueError`` naming ``what`` if above
    :data:`MAX_BYTES`.

    Parameters
    ----------
    what : str
        The count and its value, as the caller names it (``"--seeds 100000000"``, ``"seeds
        10**8 x 600 samples"``).
    need : float
        :func:`memory_estimate` of it.
    """
    if not (math.isfinite(need) and need <= MAX_BYTES):
        raise ValueError(f"{what} would need about {need / 2**30:.3g} GiB of memory; at most "
                         f"{MAX_BYTES / 2**30:g} GiB are allowed")
    return need


__all__ = ["BYTES_PER_NUMBER", "COMPILED_COPIES", "MAX_BYTES", "VM_COPIES", "VM_MAP_COPIES",
           "WORKER_BYTES", "check_memory", "memory_estimate", "rollout_copies"]
