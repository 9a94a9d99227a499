"""How a serialized design's callable parts are named and rebuilt (:meth:`Design.deserialize`).

A design's network input map, disturbance and Lyapunov candidate are Python callables; the
serialized text carries their CasADi graphs and a stable label (:func:`callable_label`), and
the rebuilt parts are those graphs under the same label, so the fingerprint is the same.
"""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca

from srwnn.symbolic.laws.lyapunov import v3, vn
from srwnn.symbolic.networks.approximator import (
    Approximator,
    heading_inputs,
    srwnn_approximator,
)
from srwnn.symbolic.plants.disturbance import PAPER_DISTURBANCE


def callable_label(part: object) -> str | None:
    """A stable name of a callable part: its ``repr`` if that is free of memory addresses
    (the library's parts define one), else ``module.qualname`` (a plain function's
    ``repr`` holds its address, which would make the fingerprint differ between
    processes)."""
    if part is None:
        return None
    text = repr(part)
    if " at 0x" not in text and "object at" not in text:
        return text
    target = getattr(part, "func", part)  # a functools.partial names its function
    mod = getattr(target, "__module__", None) or type(target).__module__
    name = getattr(target, "__qualname__", None) or type(target).__qualname__
    return f"{mod}.{name}" + (" (partial)" if target is not part else "")


class _Named:
    """A rebuilt callable part: a CasADi Function with the name the original reported."""

    def __init__(self, function: ca.Function, label: str) -> None:
        self.function = function
        self.__name__ = label
        self.label = label

    def __repr__(self) -> str:
        return self.label


class _Inputs(_Named):
    def __init__(self, function: ca.Function, label: str,
                 measures: tuple[str, ...] = ()) -> None:
        super().__init__(function, label)
        self.measures = tuple(measures)

    def __call__(self, heading: ca.SX, ref: ca.SX) -> ca.SX:
        return self.function(heading, ref)


class _Disturbance(_Named):
    def __call__(self, t: object, x: object) -> object:
        return self.function(t, x)


class _Lyapunov(_Named):
    def __call__(self, E1: ca.SX, E2: ca.SX, A_tilde: ca.SX, theta_u_tilde: ca.SX, *,
                 lambda1: object, lambda2: object) -> ca.SX:
        return self.function(ca.vertcat(E1, E2), A_tilde, theta_u_tilde, lambda1, lambda2)


def rebuilt_network(fn: dict[str, ca.Function], desc: dict,
                     init: Callable[[object], object] | None) -> Approximator:
    """The network of a serialized design; the SRWNN's initial draw rebuilt from N_w."""
    options = dict(desc.get("options") or {})
    if desc.get("family") == "srwnn" and init is None:
        init = srwnn_approximator(int(options["n_wavelets"]), desc["gradient"],
                                  start=str(options.get("start", "paper"))).init
    inputs = (heading_inputs if desc["inputs"] == heading_inputs.__name__
              else _Inputs(fn["inputs"], desc["inputs"], tuple(desc.get("measures", ()))))
    return Approximator(fn["network"], inputs=inputs, init=init, name=desc["name"],
                        gradient=desc["gradient"], law_gradient=desc["law_gradient"],
                        family=desc["family"], options=options,
                        positive=tuple(desc.get("positive", ())))


def rebuilt_disturbance(fn: dict[str, ca.Function], label: str | None) -> object:
    if label is None:
        return None
    if label == repr(PAPER_DISTURBANCE):  # its rotated sines shape the rollout graph
        return PAPER_DISTURBANCE
    return _Disturbance(fn["disturbance"], label)


def rebuilt_lyapunov(function: ca.Function, label: str) -> Callable[..., ca.SX]:
    known = {v3.__name__: v3, vn.__name__: vn}
    return known[label] if label in known else _Lyapunov(function, label)


__all__ = ["callable_label", "rebuilt_disturbance", "rebuilt_lyapunov", "rebuilt_network"]
