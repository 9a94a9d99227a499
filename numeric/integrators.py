"""The one fixed-step integrator: classical RK4 over stage-indexed rates.

Both the sampled rollout (the plant under a zero-order-held rudder) and the continuous mode
(controller inside the right-hand side) integrate with this, so a change of scheme is one
change.
"""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca


def rk4(rate: Callable[[int, ca.SX], ca.SX], x: ca.SX, h: float, steps: int) -> ca.SX:
    """``steps`` classical RK4 steps of length ``h`` from ``x``.

    Parameters
    ----------
    rate : callable
        ``(j, x) -> x_dot`` at the stage time ``t0 + j h / 2`` (``j = 0 .. 2 steps``), so a
        caller can precompute time-dependent terms at the ``2 steps + 1`` stage times.
    x : casadi.SX
        Start value.
    h : float
        Step length.
    steps : int
        Number of steps.
    """
    for i in range(steps):
        k1 = rate(2 * i, x)
        k2 = rate(2 * i + 1, x + h / 2 * k1)
        k3 = rate(2 * i + 1, x + h / 2 * k2)
        k4 = rate(2 * i + 2, x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x
