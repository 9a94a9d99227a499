"""Initial weights as Section IV draws them, for the SRWNN or a design's own network."""

from __future__ import annotations

import numpy as np

from srwnn.symbolic.networks.wavelet import D_MIN, ParameterLayout, draw_initial_weights


def initial_weights(
    layout: ParameterLayout, rng: np.random.Generator | int | None = None, d_min: float = D_MIN
) -> np.ndarray:
    """Draw an initial SRWNN parameter vector ``A`` (eq. 9 order).

    See :func:`srwnn.symbolic.networks.wavelet.draw_initial_weights`: ``a``, ``m``, ``w``
    uniform in [-1, 1], ``d`` uniform in [d_min, 1], ``theta`` 0.
    """
    return draw_initial_weights(layout, rng, d_min)


__all__ = ["D_MIN", "initial_weights"]
