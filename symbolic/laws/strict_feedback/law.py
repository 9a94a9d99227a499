"""The strict-feedback law object: gains K_1..K_n, one approximator per uncertain step.

:class:`StrictFeedbackBackstepping` is the law a design built by
:func:`srwnn.symbolic.laws.strict_feedback.design.backstepping_design` carries on
``design.law``. Like the paper's :class:`srwnn.symbolic.laws.law.HeadingBackstepping` it
answers what every consumer asks without building a graph: its sizes (measurement x[n],
reference ``[y_d, ..., y_d^(n)]``, the robust-term weights), what it measures, its reference
vector, its graphs for the fingerprint. The graph builders are in this room
(:mod:`.chain`, :mod:`.derivation`).

The step approximators are fed ``(x_1, ..., x_i)`` by default (:class:`StateInputs`); the
design's ``approximator`` is their *stack* (:func:`stack_approximator`): the weights,
memories and initial draws of every step, one after the other, which the state layout, the
C interface and the initial-weight draw read like any network's. With dynamic surface
control the stack's memory also holds the n - 1 filter states.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from srwnn.symbolic.networks.approximator import Approximator, heading_inputs
from srwnn.symbolic.plants.strict_feedback import StrictFeedbackPlant
from srwnn.symbolic.scenarios.reference import reference_derivatives
from srwnn.symbolic.validate import require_positive

#: How the virtual controls' time derivatives are formed: ``"exact"`` (CasADi AD of each
#: alpha_(i-1) along the nominal closed loop) or ``"dsc"`` (dynamic surface control: each
#: alpha_(i-1) through a first-order filter whose rate replaces the derivative).
DERIVATIVES = ("exact", "dsc")

#: Default DSC filter time constant, s.
DSC_TAU = 0.05


def regressor_size(step: int) -> int:
    """Entries of the robust term's regressor ``Lambda_i = [1, |x_1|, ..., |x_i|]``."""
    return step + 1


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


@dataclass(frozen=True, eq=False)
class StrictFeedbackBackstepping:
    """The order-n strict-feedback adaptive backstepping law (docs/strict-feedback.md).

    Parameters
    ----------
    gains : tuple of float
        K_1..K_n, each > 0.
    steps : tuple of (int, Approximator)
        The approximated steps (1-based, increasing) and their approximators
        (:func:`step_approximator`).
    derivatives : {"exact", "dsc"}
        :data:`DERIVATIVES`.
    filter_tau : float
        The DSC filter time constant (s), > 0; unused with ``"exact"``.
    stack : Approximator
        The steps' stack (:func:`stack_approximator`), the design's ``approximator``.

    Raises
    ------
    ValueError
        Naming the field.
    """

    gains: tuple[float, ...]
    steps: tuple[tuple[int, Approximator], ...] = ()
    derivatives: str = "exact"
    filter_tau: float = DSC_TAU
    stack: Approximator | None = field(default=None, repr=False)

    name = "strict-feedback"
    title = "order-n strict-feedback adaptive backstepping"

    def __post_init__(self) -> None:
        gains = tuple(self.gains)
        if len(gains) < 2:
            raise ValueError(f"gains must list K_1..K_n (n >= 2), got {self.gains!r}")
        object.__setattr__(self, "gains", tuple(require_positive(f"gains[{i}] (K_{i})", k)
                                                for i, k in enumerate(gains, start=1)))
        n = len(gains)
        seen = [i for i, _ in self.steps]
        if seen != sorted(set(seen)) or any(not 1 <= i <= n for i in seen):
            raise ValueError(f"approximators must be keyed by steps 1..{n}, got {seen!r}")
        if self.derivatives not in DERIVATIVES:
            raise ValueError(f"derivatives must be one of {DERIVATIVES}, got "
                             f"{self.derivatives!r}")
        object.__setattr__(self, "filter_tau", require_positive("filter_tau",
                                                                self.filter_tau))
        if self.stack is None:
            object.__setattr__(self, "stack", stack_approximator(
                self.steps, n, self.n_filters))

    # ---- sizes and signals (what every consumer asks) ----------------------------------

    @property
    def order(self) -> int:
        """The order n."""
        return len(self.gains)

    @property
    def n_filters(self) -> int:
        """DSC filter states (n - 1), 0 with exact derivatives."""
        return self.order - 1 if self.derivatives == "dsc" else 0

    def n_measured(self, design: object) -> int:
        """The controller measures the whole state x (n)."""
        return self.order

    def n_ref(self, design: object) -> int:
        """``[y_d, y_d', ..., y_d^(n)]``."""
        return self.order + 1

    def n_theta(self, design: object) -> int:
        """Robust-term weights: ``i + 1`` per approximated step i."""
        return sum(regressor_size(i) for i, _ in self.steps)

    def theta_slices(self) -> dict[int, slice]:
        """Where each approximated step's robust-term weights sit in ``theta_u``."""
        out, k = {}, 0
        for i, _ in self.steps:
            out[i] = slice(k, k + regressor_size(i))
            k += regressor_size(i)
        return out

    def weight_slices(self) -> dict[int, tuple[slice, slice]]:
        """``step -> (slice of A, slice of mem)`` in the stack."""
        out, ia, im = {}, 0, 0
        for i, net in self.steps:
            out[i] = (slice(ia, ia + net.n_A), slice(im, im + net.n_mem))
            ia, im = ia + net.n_A, im + net.n_mem
        return out

    def filter_slice(self) -> slice:
        """Where the DSC filter states sit in the memory."""
        n_net = sum(net.n_mem for _, net in self.steps)
        return slice(n_net, n_net + self.n_filters)

    def measure(self, plant: object, x: ca.SX) -> ca.SX:
        """The controller reads the chain's state (the whole state, or the body's chain)."""
        return plant.chain(x)

    def reference(self, t: ca.SX, heading: Callable[[ca.SX], ca.SX]) -> ca.SX:
        """``[y_d, ..., y_d^(n)]`` by AD of the scenario's reference."""
        return reference_derivatives(t, heading, self.order)

    def omega(self, plant: StrictFeedbackPlant, x: ca.SX, x_dot: Callable[[], ca.SX],
              delta: ca.SX) -> ca.SX:
        """The logged uncertainty: the actual ``x_n'`` minus the law's model of it
        (``nominal_f_n + g_n u``), the part the step-n approximator learns."""
        xc = plant.chain(x)
        rate = ca.mtimes(ca.jacobian(xc, x), x_dot())
        n = self.order
        return rate[n - 1] - plant.nominal_f(xc)[n - 1] - plant.g(xc)[n - 1] * delta

    def check(self, design: object) -> None:
        """Refuse a design whose parts this law cannot run.

        Raises
        ------
        ValueError
            Naming the part: a plant that is not a strict-feedback plant of order n, an
            approximator that is not this law's stack, a modification or Lyapunov
            candidate the law does not have.
        """
        plant = design.plant
        if not isinstance(plant, StrictFeedbackPlant):
            raise ValueError(f"plant must be a StrictFeedbackPlant for the strict-feedback "
                             f"law, got {type(plant).__name__}")
        if plant.order != self.order:
            raise ValueError(f"gains must list one K_i per step: the plant has order "
                             f"{plant.order}, got {self.order} gains")
        if design.approximator is not self.stack:
            raise ValueError("approximator: the strict-feedback law's approximators are per "
                             "step (backstepping_design(approximators={step: ...}))")
        if design.modification.name != "none":
            raise ValueError(f"modification must be 'none' for the strict-feedback law (its "
                             f"robust modifications per step are not built), got "
                             f"{design.modification.name!r}")
        if getattr(design.lyapunov, "__name__", "") != "vn":
            raise ValueError("lyapunov must be V_n (srwnn.symbolic.laws.lyapunov.vn) for "
                             "the strict-feedback law")

    def describe(self) -> dict[str, object]:
        """JSON-friendly description."""
        return {"name": self.name, "order": self.order, "gains": list(self.gains),
                "steps": {str(i): net.describe() for i, net in self.steps},
                "derivatives": self.derivatives,
                "filter_tau": self.filter_tau if self.derivatives == "dsc" else None}

    def graphs(self, design: object) -> dict[str, ca.Function]:
        """The plant's graphs, each step's network and input map, and V_n."""
        plant, n = design.plant, self.order
        out = dict(plant.graphs())
        x, ref = ca.SX.sym("x", n), ca.SX.sym("ref", n + 1)
        for i, net in self.steps:
            out[f"network{i}"] = net.function
            out[f"inputs{i}"] = ca.Function(f"inputs{i}", [x, ref], [ca.SX(net.inputs(x, ref))])
        if design.disturbance is not None:
            t = ca.SX.sym("t")
            d = design.disturbance(t, x)
            out["disturbance"] = ca.Function("disturbance", [x, t], [ca.SX(d)])
        E = ca.SX.sym("E", n)
        At, tt = ca.SX.sym("A_tilde", self.stack.n_A), ca.SX.sym("theta_tilde",
                                                                  self.n_theta(design))
        l1, l2 = ca.SX.sym("lambda1"), ca.SX.sym("lambda2")
        V = design.lyapunov(E, At, tt, lambda1=l1, lambda2=l2)
        out["lyapunov"] = ca.Function("lyapunov", [E, At, tt, l1, l2], [ca.SX(V)])
        return out

    def key(self) -> tuple:
        """A hashable identity for in-process caches."""
        return (self.name, self.gains, tuple((i, id(a)) for i, a in self.steps),
                self.derivatives, self.filter_tau)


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


__all__ = ["DERIVATIVES", "DSC_TAU", "StackInputs", "StateInputs", "StrictFeedbackBackstepping",
           "regressor_size", "stack_approximator", "step_approximator", "steps_of"]
