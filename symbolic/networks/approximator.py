"""The network of a design: any ``(x, mem, A) -> (y, mem_next, dy_dA)`` Function and its inputs.

:class:`Approximator` wraps a user's network; :func:`srwnn_approximator` is the paper's SRWNN
(eqs. 6-9) on ``(psi, r)``.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.plants.model import N_HEADING, _require_function


def heading_inputs(heading: ca.SX, ref: ca.SX) -> ca.SX:
    """The paper's network inputs ``x = (x1, x2) = (psi, r)`` (Section III)."""
    return heading


@dataclass(frozen=True, eq=False)
class Approximator:
    """A network observing Omega and the signals that feed it.

    Parameters
    ----------
    function : casadi.Function
        ``(x, mem, A) -> (y, mem_next, dy_dA)``; ``y`` scalar, ``dy_dA`` the gradient of
        ``y`` in ``A`` (the laws use CasADi's own Jacobian; the network's ``dy_dA`` is
        checked against it).
    inputs : callable
        ``(heading [psi, r], ref [psi_d, psi_d_dot, psi_d_ddot]) -> network input``; the
        paper's ``(psi, r)`` by default.
    init : callable, optional
        ``numpy.random.Generator -> A0``: the initial-weight draw; without one a run needs
        ``A0``.
    name : str
    """

    function: ca.Function
    inputs: Callable[[ca.SX, ca.SX], ca.SX] = heading_inputs
    init: Callable[[np.random.Generator], np.ndarray] | None = None
    name: str = "network"

    def __post_init__(self) -> None:
        f = _require_function("approximator", self.function, 3, 3)
        n_x, n_mem, n_A = (f.numel_in(i) for i in range(3))
        if f.numel_out(0) != 1:
            raise ValueError(f"approximator output y must be scalar, got {f.numel_out(0)}")
        if f.numel_out(1) != n_mem:
            raise ValueError(f"approximator output mem_next must have {n_mem} entries, got "
                             f"{f.numel_out(1)}")
        if f.numel_out(2) != n_A:
            raise ValueError(
                f"approximator output dy_dA must have {n_A} entries, got {f.numel_out(2)}")
        if not callable(self.inputs):
            raise ValueError(f"inputs must be callable, got {self.inputs!r}")
        probe = self.inputs(ca.SX.sym("heading", N_HEADING), ca.SX.sym("ref", 3))
        if ca.SX(probe).numel() != n_x:
            raise ValueError(f"inputs must give the network's {n_x} inputs (approximator "
                             f"input x), got {ca.SX(probe).numel()}")

    @property
    def n_inputs(self) -> int:
        """Number of network inputs."""
        return self.function.numel_in(0)

    @property
    def n_mem(self) -> int:
        """Length of the network memory (0 for a static network is allowed)."""
        return self.function.numel_in(1)

    @property
    def n_A(self) -> int:
        """Number of adapted weights."""
        return self.function.numel_in(2)

    def replace(self, **changes: object) -> Approximator:
        """Return a copy with ``changes`` applied (and validated)."""
        return dataclasses.replace(self, **changes)


@functools.cache
def srwnn_approximator(n_wavelets: int = 1, n_inputs: int = N_HEADING) -> Approximator:
    """The SRWNN of eqs. (6)-(9) on ``(psi, r)`` as an :class:`Approximator`."""
    from srwnn.symbolic.networks.wavelet import ParameterLayout, srwnn_function

    layout = ParameterLayout(n_inputs, n_wavelets)

    def init(rng: np.random.Generator) -> np.ndarray:
        from srwnn.symbolic.networks.wavelet import draw_initial_weights

        return draw_initial_weights(layout, rng)

    return Approximator(srwnn_function(n_inputs, n_wavelets), init=init,
                        name=f"SRWNN (N_w = {n_wavelets})")


