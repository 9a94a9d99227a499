"""The network of a design: any ``(x, mem, A) -> (y, mem_next, dy_dA)`` Function and its inputs.

:class:`Approximator` wraps a user's network; :func:`srwnn_approximator` is the paper's SRWNN
(eqs. 6-9) on ``(psi, r)``. What belongs to a network belongs here: how the law forms
dOmega_hat/dA_hat (``gradient``: the paper's truncated one, or the recurrent one that carries
the memory's sensitivity), which weights a projection keeps positive (``positive``: the
SRWNN's dilations), and the network's size options (``options``: N_w for the SRWNN).
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import casadi as ca
import numpy as np

from srwnn.symbolic.networks.wavelet import (
    GRADIENT_MODES,
    MAX_WAVELETS,
    ParameterLayout,
    draw_initial_weights,
    srwnn_function,
)
from srwnn.symbolic.plants.model import N_HEADING, require_function
from srwnn.symbolic.validate import first_line, require_count

#: Where the adaptation law takes dOmega_hat/dA_hat from: ``"ad"``, CasADi's Jacobian of
#: ``y`` (the SRWNN, whose ``dy_dA`` is that Jacobian); ``"own"``, the network's ``dy_dA``
#: output (a user's network: a wrong ``dy_dA`` then leaves A_tilde terms in V3_dot).
LAW_GRADIENTS = ("ad", "own")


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
        ``y`` in ``A``.
    inputs : callable
        ``(heading [psi, r], ref [psi_d, psi_d_dot, psi_d_ddot]) -> network input``; the
        paper's ``(psi, r)`` by default.
    init : callable, optional
        ``numpy.random.Generator -> A0``: the initial-weight draw; without one a run needs
        ``A0``.
    name : str
    gradient : {"truncated", "recurrent"}
        How the law forms dOmega_hat/dA_hat: holding the memory constant (the paper's), or
        carrying the memory sensitivity ``dmem_dA`` as controller state (real-time recurrent
        learning). Without memory the two coincide.
    law_gradient : {"own", "ad"}
        Where the law takes that gradient from (:data:`LAW_GRADIENTS`).
    family : str
        What kind of network this is, for the checks' declarations of what they apply to
        (``"srwnn"`` for the paper's; ``"user"`` by default).
    options : mapping
        The network's size options, for reports (``{"n_wavelets": 1}`` for the SRWNN).
    positive : tuple of int
        Entries of ``A`` a projection keeps positive (the SRWNN's dilations ``d_jk``).
    labels : tuple of str
        A name for each weight (``a_1, m_11, ...`` for the SRWNN); ``A_0, A_1, ...`` if
        none are given (:attr:`weight_names`).
    feeds : (int, int)
        The sizes of the two signals ``inputs`` takes: the measurement and the reference.
        The heading law's ``([psi, r], [psi_d, psi_d_dot, psi_d_ddot])`` by default; a step
        of the order-n strict-feedback law feeds ``(x[n], [y_d, ..., y_d^(n)])``
        (:mod:`srwnn.symbolic.laws.strict_feedback.law`).

    Raises
    ------
    ValueError
        Naming the field, for a Function of the wrong signature or sizes, or a bad option.
    """

    function: ca.Function
    inputs: Callable[[ca.SX, ca.SX], ca.SX] = heading_inputs
    init: Callable[[np.random.Generator], np.ndarray] | None = None
    name: str = "network"
    gradient: str = "truncated"
    law_gradient: str = "own"
    family: str = "user"
    options: Mapping[str, object] = field(default_factory=dict)
    positive: tuple[int, ...] = ()
    labels: tuple[str, ...] = ()
    feeds: tuple[int, int] = (N_HEADING, 3)

    def __post_init__(self) -> None:
        f = require_function("approximator", self.function, 3, 3)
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
        if self.init is not None and not callable(self.init):
            raise ValueError(f"init must be callable or None, got {self.init!r}")
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")
        if self.gradient not in GRADIENT_MODES:
            raise ValueError(f"gradient must be one of {GRADIENT_MODES}, got {self.gradient!r}")
        if self.law_gradient not in LAW_GRADIENTS:
            raise ValueError(f"law_gradient must be one of {LAW_GRADIENTS}, got "
                             f"{self.law_gradient!r}")
        if not isinstance(self.family, str) or not self.family:
            raise ValueError(f"family must be a non-empty string, got {self.family!r}")
        if not isinstance(self.options, Mapping):
            raise ValueError(f"options must be a mapping, got {self.options!r}")
        object.__setattr__(self, "options", MappingProxyType(dict(self.options)))
        pos = tuple(self.positive)
        if not all(isinstance(i, (int, np.integer)) and 0 <= i < n_A for i in pos):
            raise ValueError(f"positive must be indices into the {n_A} weights, got "
                             f"{self.positive!r}")
        object.__setattr__(self, "positive", tuple(int(i) for i in pos))
        labels = tuple(self.labels)
        if labels and (len(labels) != n_A or not all(isinstance(x, str) for x in labels)):
            raise ValueError(f"labels must be {n_A} strings (one per weight), got "
                             f"{self.labels!r}")
        object.__setattr__(self, "labels", labels)
        feeds = tuple(self.feeds)
        if len(feeds) != 2 or not all(isinstance(k, (int, np.integer)) and k >= 1
                                      for k in feeds):
            raise ValueError(f"feeds must be two sizes >= 1 (measurement, reference), got "
                             f"{self.feeds!r}")
        feeds = (int(feeds[0]), int(feeds[1]))
        object.__setattr__(self, "feeds", feeds)
        measures = getattr(self.inputs, "measures", ())
        if not isinstance(measures, tuple) or not all(isinstance(m, str) and m
                                                       for m in measures):
            raise ValueError(f"inputs.measures must be a tuple of signal names, got "
                             f"{measures!r}")
        width = feeds[0] + len(measures)  # the named plant states follow the measurement
        try:
            probe = self.inputs(ca.SX.sym("heading", width), ca.SX.sym("ref", feeds[1]))
            n_probe = ca.SX(probe).numel()
        except Exception as exc:  # a user's callable may fail in any way: name it
            raise ValueError(f"inputs must map (heading[{width}], ref[{feeds[1]}]) to the "
                             f"network input; calling it raised {first_line(exc)}") from None
        if n_probe != n_x:
            raise ValueError(f"inputs must give the network's {n_x} inputs (approximator "
                             f"input x), got {n_probe}")

    @classmethod
    def of(cls, network: object) -> Approximator:
        """An Approximator from one, or from a bare ``(x, mem, A) -> (y, mem_next, dy_dA)``
        CasADi Function (wrapped with the default inputs, named after the Function).

        Raises
        ------
        ValueError
            For anything else.
        """
        if isinstance(network, Approximator):
            return network
        if isinstance(network, ca.Function):
            return cls(network, name=network.name())
        raise ValueError(f"approximator must be an Approximator or a casadi.Function "
                         f"(x, mem, A) -> (y, mem_next, dy_dA), got {type(network).__name__}")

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

    @property
    def weight_names(self) -> tuple[str, ...]:
        """A name for each weight: :attr:`labels`, or ``A_0, A_1, ...``."""
        return self.labels or tuple(f"A_{i}" for i in range(self.n_A))

    @property
    def recurrent(self) -> bool:
        """Whether the law carries the memory sensitivity ``dmem_dA`` (RTRL gradient)."""
        return self.gradient == "recurrent" and self.n_mem > 0

    def draw(self, rng: np.random.Generator) -> np.ndarray:
        """The initial weights ``init(rng)``, checked: ``n_A`` finite floats.

        ``init`` is the user's code: a failure, or a result that is not ``n_A`` finite
        numbers, is a ``ValueError`` naming the approximator, in one line.

        Raises
        ------
        ValueError
            No ``init``, or it failed or returned something else.
        """
        if self.init is None:
            raise ValueError(f"approximator {self.name!r} has no initial weight draw (init)")
        try:
            A = np.asarray(self.init(rng), dtype=float).reshape(-1)
        except Exception as exc:  # the user's draw may fail in any way: name it
            raise ValueError(f"approximator {self.name!r}: its init (the initial weight "
                             f"draw) must return {self.n_A} numbers; {first_line(exc)}"
                             ) from None
        if A.size != self.n_A or not np.all(np.isfinite(A)):
            raise ValueError(f"approximator {self.name!r}: its init (the initial weight "
                             f"draw) must return {self.n_A} finite numbers, got "
                             f"{A.tolist()!r}")
        return A

    def describe(self) -> dict[str, object]:
        """JSON-friendly description."""
        out = {"name": self.name, "family": self.family, "n_inputs": self.n_inputs,
               "n_mem": self.n_mem, "n_A": self.n_A, "gradient": self.gradient,
               "law_gradient": self.law_gradient, "options": dict(self.options),
               "positive": list(self.positive),
               "inputs": getattr(self.inputs, "__name__", repr(self.inputs))}
        if self.measures:  # named only where a map needs more than [psi, r]
            out["measures"] = list(self.measures)
        return out

    @property
    def measures(self) -> tuple[str, ...]:
        """The signals its input map reads beyond ``[psi, r]`` (in that order)."""
        return tuple(getattr(self.inputs, "measures", ()))

    def replace(self, **changes: object) -> Approximator:
        """Return a copy with ``changes`` applied (and validated)."""
        return dataclasses.replace(self, **changes)


def srwnn_layout(n_wavelets: int, n_inputs: int = N_HEADING) -> ParameterLayout:
    """The SRWNN's parameter layout (eq. 9) of ``n_wavelets``, validated.

    Raises
    ------
    ValueError
        Naming ``n_wavelets`` outside ``[1, MAX_WAVELETS]``.
    """
    n_wavelets = require_count("n_wavelets", n_wavelets)
    if n_wavelets > MAX_WAVELETS:
        raise ValueError(f"n_wavelets must be at most {MAX_WAVELETS}, got {n_wavelets!r}")
    return ParameterLayout(n_inputs, n_wavelets)


#: How the SRWNN's weights start: the paper's draw, or the same draw with the output weights
#: ``a`` and ``w`` at 0 (the network starts at zero output and learns from there).
SRWNN_STARTS = ("paper", "zero-output")


def srwnn_approximator(n_wavelets: int = 1, gradient: str = "truncated",
                       n_inputs: int = N_HEADING, start: str = "paper") -> Approximator:
    """The SRWNN of eqs. (6)-(9) on ``(psi, r)`` as an :class:`Approximator`.

    Parameters
    ----------
    n_wavelets : int
        N_w, in ``[1, MAX_WAVELETS]`` (Table 1: 1).
    gradient : {"truncated", "recurrent"}
        The paper's truncated dOmega_hat/dA_hat, or the recurrent one.
    start : {"paper", "zero-output"}
        The initial-weight draw: the paper's (``a``, ``m``, ``w`` uniform in [-1, 1]), or
        the same draw with ``a = w = 0``: ``Omega_hat = 0`` at the start, so a network
        beside a good nominal model does not begin with a bias of order 1 rad/s^2.

    Raises
    ------
    ValueError
        Naming ``n_wavelets`` (not an integer in range), ``gradient`` or ``start``.
    """
    # validated before the cache: 2.0 or True must not hit the entry of 2 or 1
    layout = srwnn_layout(n_wavelets, require_count("n_inputs", n_inputs))
    if not isinstance(gradient, str) or gradient not in GRADIENT_MODES:
        raise ValueError(f"gradient must be one of {GRADIENT_MODES}, got {gradient!r}")
    if not isinstance(start, str) or start not in SRWNN_STARTS:
        raise ValueError(f"start must be one of {SRWNN_STARTS}, got {start!r}")
    return _srwnn_approximator(layout.n_wavelets, gradient, layout.n_inputs, start)


@functools.cache
def _srwnn_approximator(n_wavelets: int, gradient: str, n_inputs: int,
                        start: str = "paper") -> Approximator:
    layout = ParameterLayout(n_inputs, n_wavelets)
    zero = (layout.slices["a"], layout.slices["w"]) if start == "zero-output" else ()

    def init(rng: np.random.Generator) -> np.ndarray:
        A = draw_initial_weights(layout, rng)  # the paper's draw, so m, d, theta are its
        for sl in zero:
            A[sl] = 0.0
        return A

    d = layout.slices["d"]
    options: dict[str, object] = {"n_wavelets": layout.n_wavelets}
    if start != "paper":  # stated only when set: the paper's SRWNN keeps its description
        options["start"] = start
    return Approximator(srwnn_function(n_inputs, layout.n_wavelets), init=init,
                        name=f"SRWNN (N_w = {layout.n_wavelets})"
                        + ("" if start == "paper" else f", {start} start"),
                        gradient=gradient, law_gradient="ad", family="srwnn",
                        options=options, positive=tuple(range(layout.size))[d],
                        labels=tuple(layout.names()), feeds=(n_inputs, 3))


def srwnn_parameter_layout(approximator: Approximator) -> ParameterLayout:
    """The eq. (9) layout of an SRWNN approximator (``family == "srwnn"``).

    Raises
    ------
    ValueError
        If the approximator is not the SRWNN.
    """
    if approximator.family != "srwnn":
        raise ValueError(f"approximator must be the SRWNN (family 'srwnn'), got "
                         f"{approximator.family!r} ({approximator.name})")
    return ParameterLayout(approximator.n_inputs, int(approximator.options["n_wavelets"]))
