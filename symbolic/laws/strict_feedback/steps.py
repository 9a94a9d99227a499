"""The steps' networks of the strict-feedback law: each fed its states, and their stack.

The step approximators are fed ``(x_1, ..., x_i)`` by default (:class:`StateInputs`); the
design's ``approximator`` is their *stack* (:func:`stack_approximator`): the weights,
memories and initial draws of every step, one after the other, which the state layout, the
C interface and the initial-weight draw read like any network's.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.networks.approximator import Approximator, heading_inputs


@dataclass(frozen=True)
class StateInputs:
    """The network input of step ``i``: the states ``(x_1, ..., x_i)``."""

    step: int

    @property
    def __name__(self) -> str:  # the approximator's description names its input map
        return f"x1..x{self.step}"

    def __call__(self, x: ca.SX, ref: ca.SX) -> ca.SX:
        return x[: self.step]


def step_approximator(step: int, network: object, order: int) -> Approximator:
    """The approximator of step ``step`` of an order-``order`` chain.

    An Approximator with the default input map, or a bare ``(x, mem, A) -> (y, mem_next,
    dy_dA)`` Function, is fed ``(x_1, ..., x_step)``; an Approximator with its own input
    map must take ``(x[order], ref[order + 1])`` (``feeds = (order, order + 1)``).

    Raises
    ------
    ValueError
        Naming the step: not an Approximator or Function, a network whose input count is not
        ``step`` (default inputs), a recurrent gradient (not supported by this law).
    """
    where = f"approximators[{step}]"
    if isinstance(network, Approximator):
        net = network
    elif isinstance(network, ca.Function):
        n_in = network.numel_in(0) if network.n_in() == 3 else -1
        if n_in != step:
            raise ValueError(f"{where}: the network of step {step} is fed x_1..x_{step} "
                             f"({step} inputs), got a Function with {n_in} inputs")
        try:
            net = Approximator(network, inputs=StateInputs(step), feeds=(order, order + 1),
                               name=network.name())
        except ValueError as exc:
            raise ValueError(f"{where}: {exc}") from None
    else:
        raise ValueError(f"{where} must be an Approximator or a casadi.Function "
                         f"(x, mem, A) -> (y, mem_next, dy_dA), got {type(network).__name__}")
    if net.inputs is heading_inputs:
        if net.n_inputs != step:
            raise ValueError(f"{where}: the network of step {step} is fed x_1..x_{step} "
                             f"({step} inputs), got {net.name!r} with {net.n_inputs}")
        net = net.replace(inputs=StateInputs(step), feeds=(order, order + 1))
    elif net.feeds != (order, order + 1):
        raise ValueError(f"{where}: an input map of step {step} takes (x[{order}], "
                         f"ref[{order + 1}]) (feeds = {(order, order + 1)}), got feeds "
                         f"{net.feeds}")
    if net.gradient != "truncated":
        raise ValueError(f"{where}: the strict-feedback law supports the truncated gradient "
                         f"only (memory held between samples), got {net.gradient!r}")
    return net


def stack_approximator(steps: tuple[tuple[int, Approximator], ...], order: int,
                       n_filters: int = 0) -> Approximator:
    """The steps' approximators as one: weights, memories and draws one after the other.

    ``y`` is the sum of the steps' outputs and ``dy_dA`` the steps' gradients one after the
    other (the gradient of that sum, the blocks being disjoint); the law itself evaluates
    each step on its own. ``n_filters`` memory entries follow the networks' (the DSC filter
    states; this function passes them through, the law advances them).
    """
    x = ca.SX.sym("x", max(sum(net.n_inputs for _, net in steps), 1))
    n_mem = sum(net.n_mem for _, net in steps) + n_filters
    n_A = sum(net.n_A for _, net in steps)
    mem, A = ca.SX.sym("mem", n_mem), ca.SX.sym("A", n_A)
    y, mem_next, grads = ca.SX(0), [], []
    ix = im = ia = 0
    for _, net in steps:
        yi, mi, gi = net.function(x[ix:ix + net.n_inputs], mem[im:im + net.n_mem],
                                  A[ia:ia + net.n_A])
        y = y + yi
        mem_next.append(mi)
        grads.append(ca.reshape(gi, net.n_A, 1))
        ix, im, ia = ix + net.n_inputs, im + net.n_mem, ia + net.n_A
    mem_next.append(mem[im:])
    fn = ca.Function("strict_feedback_stack", [x, mem, A],
                     [y, ca.vertcat(*mem_next), ca.vertcat(*grads) if grads else ca.SX(0, 1)],
                     ["x", "mem", "A"], ["y", "mem_next", "dy_dA"])
    inits = [net.init for _, net in steps]

    def init(rng: np.random.Generator) -> np.ndarray:
        parts = [np.asarray(f(rng), dtype=float).reshape(-1) for f in inits]
        return np.concatenate(parts) if parts else np.zeros(0)

    positive, labels, offset = [], [], 0
    for i, net in steps:
        positive += [offset + k for k in net.positive]
        labels += [f"x{i}.{w}" for w in net.weight_names]
        offset += net.n_A
    names = ", ".join(f"step {i}: {net.name}" for i, net in steps) or "none"
    return Approximator(
        fn, inputs=StackInputs(tuple(net.inputs for _, net in steps), x.numel()),
        init=init if all(f is not None for f in inits) else None,
        name=f"strict-feedback steps ({names})", family="stack",
        options={"steps": [i for i, _ in steps], "filters": n_filters},
        positive=tuple(positive), labels=tuple(labels), feeds=(order, order + 1))


@dataclass(frozen=True)
class StackInputs:
    """The stack's network input: each step's input map, one after the other."""

    maps: tuple[Callable[[ca.SX, ca.SX], ca.SX], ...]
    size: int

    @property
    def __name__(self) -> str:
        return "steps(" + ", ".join(getattr(m, "__name__", "?") for m in self.maps) + ")"

    def __call__(self, x: ca.SX, ref: ca.SX) -> ca.SX:
        parts = [ca.SX(m(x, ref)) for m in self.maps]
        return ca.vertcat(*parts) if parts else ca.SX.zeros(self.size)


class RebuiltInputs:
    """A rebuilt step input map: a CasADi Function with the name the original reported."""

    def __init__(self, function: ca.Function, label: str) -> None:
        self.function = function
        self.__name__ = label

    def __call__(self, x: ca.SX, ref: ca.SX) -> ca.SX:
        return self.function(x, ref)

    def __repr__(self) -> str:
        return self.__name__


def steps_of(approximators: Mapping[int, object] | None, order: int
             ) -> tuple[tuple[int, Approximator], ...]:
    """``{step: network}`` as the law's sorted steps, each network adapted to its step.

    Raises
    ------
    ValueError
        For a key that is not a step 1..order, naming it.
    """
    if approximators is None:
        return ()
    if not isinstance(approximators, Mapping):
        raise ValueError(f"approximators must be a dict {{step: Approximator}}, got "
                         f"{approximators!r}")
    out = []
    for i in sorted(approximators, key=lambda k: (not isinstance(k, int), k)):
        if isinstance(i, bool) or not isinstance(i, int) or not 1 <= i <= order:
            raise ValueError(f"approximators keys must be steps 1..{order} (1-based), got "
                             f"{i!r}")
        out.append((i, step_approximator(i, approximators[i], order)))
    return tuple(out)


__all__ = ["RebuiltInputs", "StackInputs", "StateInputs", "stack_approximator",
           "step_approximator", "steps_of"]
