"""Initial SRWNN weights as Section IV draws them."""

from __future__ import annotations

import numpy as np

from srwnn.symbolic.wavelet_network import ParameterLayout

#: Lower end of the dilation draw: ``d_jk ~ U[D_MIN, 1]``. Section IV only says ``d_jk > 0``;
#: keeping d away from 0 avoids a near-singular first wavelet (docs/paper-notes.md).
D_MIN = 0.1


def initial_weights(
    layout: ParameterLayout, rng: np.random.Generator | int | None = None, d_min: float = D_MIN
) -> np.ndarray:
    """Draw an initial parameter vector ``A`` (eq. 9 order).

    ``a``, ``m``, ``w`` are uniform in [-1, 1]; ``d`` is uniform in [d_min, 1] (the paper's
    "but d_jk > 0"); ``theta`` is 0 ("no feedback units initially").

    Parameters
    ----------
    layout : ParameterLayout
    rng : numpy.random.Generator or int, optional
        Generator or seed; ``numpy.random.default_rng(rng)`` is used for an int or None.
    d_min : float
        Lower bound of the dilation draw, in (0, 1).

    Returns
    -------
    numpy.ndarray
        Vector of length ``layout.size``.
    """
    if not 0.0 < d_min < 1.0:
        raise ValueError(f"d_min must lie in (0, 1), got {d_min!r}")
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    nq = layout.n_pairs
    return layout.pack(
        a=gen.uniform(-1.0, 1.0, layout.n_inputs),
        m=gen.uniform(-1.0, 1.0, nq),
        d=gen.uniform(d_min, 1.0, nq),
        theta=np.zeros(nq),
        w=gen.uniform(-1.0, 1.0, layout.n_wavelets),
    )
