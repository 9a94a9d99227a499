"""Where a run diverged: the first non-finite or runaway signal of a rollout."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from srwnn.numeric.simulate.measurement import Measurement
from srwnn.numeric.simulate.rollout import LOG_FIELDS
from srwnn.numeric.state import RNG_STATE, state_names
from srwnn.symbolic.design import Design
from srwnn.symbolic.errors import DivergenceError

#: A signal whose magnitude exceeds this is treated as diverged (before it overflows).
DIVERGENCE_BOUND = 1e8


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


def check_rollout(design: Design, z0: np.ndarray, Z: np.ndarray,
                  LOG: np.ndarray, t: np.ndarray, seed: int | None,
                  dt: float | None = None, measurement: Measurement | None = None) -> None:
    """Raise :class:`DivergenceError` at the first non-finite or runaway sample of a rollout.

    ``Z`` holds the states after each step, ``LOG`` the :data:`LOG_FIELDS` at the grid
    times ``t``; ``dt`` is the grid spacing (``design.params.T`` by default).
    """
    # The state after sample n belongs to t_{n+1}; check it beside the log of t_n.
    hit_log = first_divergence(LOG_FIELDS, LOG, t)
    T = design.params.T if dt is None else dt
    names = state_names(design, measurement)
    keep = [i for i, n in enumerate(names) if n != RNG_STATE]  # an integer state by design
    hit_z = first_divergence([names[i] for i in keep], Z[keep], t + T)
    hits = [h for h in (hit_log, hit_z) if h is not None]
    if hits:
        signal, time, value = min(hits, key=lambda h: h[1])
        raise DivergenceError(signal, time, value,
                              f"seed {seed}" if seed is not None else "given A0")


__all__ = ["DIVERGENCE_BOUND", "check_rollout", "first_divergence"]
