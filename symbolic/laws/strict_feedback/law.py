"""The strict-feedback law object: gains K_1..K_n, one approximator per uncertain step.

:class:`StrictFeedbackBackstepping` is the law a design built by
:func:`srwnn.symbolic.laws.strict_feedback.design.backstepping_design` carries on
``design.law``. Like the heading laws (:class:`srwnn.symbolic.laws.law.HeadingLaw`) it
answers what every consumer asks without building a graph: its sizes (measurement x[n],
reference ``[y_d, ..., y_d^(n)]``, the robust-term weights), what it measures, its reference
vector, its graphs for the fingerprint, what a serialized design carries of it. The graph
builders are in this room (:mod:`.chain`, :mod:`.derivation`), the steps' networks and
their stack in :mod:`.steps`. With dynamic surface control the stack's memory also holds
the n - 1 filter states.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import ClassVar

import casadi as ca
import numpy as np

from srwnn.symbolic.laws.strict_feedback.steps import (
    RebuiltInputs,
    StateInputs,
    stack_approximator,
    steps_of,
)
from srwnn.symbolic.networks.approximator import Approximator, srwnn_approximator
from srwnn.symbolic.plants.strict_feedback import Body, StrictFeedbackPlant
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
    #: The dispatch key of the graph builders (a heading law's is ``"heading"``).
    kind = "strict-feedback"
    #: No controller states in ``aux`` (the DSC filters are carried by the law's own
    #: layout), no free command in the proofs.
    states: ClassVar[tuple[str, ...]] = ()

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

    def settings(self) -> dict[str, float]:
        """No settings of a heading law's kind (its gains and steps are fields)."""
        return {}

    def replace(self, **changes: object) -> StrictFeedbackBackstepping:
        """The law itself: it has no settings to change (as :meth:`settings` says).

        Raises
        ------
        ValueError
            For any change: naming it, and where the law's gains and steps are set.
        """
        for key in changes:
            raise ValueError(f"{key} is not a setting of the {self.name!r} law (settings: "
                             "none; its gains K_1..K_n and steps are srwnn."
                             "backstepping_design's)")
        return self

    def start(self, y0: np.ndarray) -> np.ndarray:
        """No controller states of its own in ``aux`` (the filters are in the memory)."""
        return np.zeros(0)

    def measure(self, design: object, plant: object, x: ca.SX) -> ca.SX:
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
            out["disturbance"] = ca.Function("disturbance", [t, x], [ca.SX(d)])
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

    def payload(self, design: object) -> dict[str, object]:
        """What ``Design.serialize`` carries of the law and its plant (Functions serialized)."""
        plant = design.plant
        body = plant.body
        x0 = np.asarray(plant.chain(ca.DM(plant.x0))).ravel()
        steps = []
        x, ref = ca.SX.sym("x", self.order), ca.SX.sym("ref", self.order + 1)
        for i, net in self.steps:
            steps.append({"step": i, "network": net.function.serialize(),
                          "description": net.describe(),
                          "inputs": ca.Function("inputs", [x, ref],
                                                [ca.SX(net.inputs(x, ref))]).serialize()})
        return {"gains": list(self.gains), "derivatives": self.derivatives,
                "filter_tau": self.filter_tau, "steps": steps,
                "plant": {"f": plant.f_function.serialize(), "g": plant.g_function.serialize(),
                          "nominal_f": plant.nominal_f_function.serialize(),
                          "known": bool(plant.options.get("known")),
                          "x0": None if body is not None else [float(v) for v in x0],
                          "u_max": None if math.isinf(plant.u_max) else plant.u_max,
                          "name": plant.name,
                          "disturbance_input": (None if plant.disturbance_input is None
                                                else list(plant.disturbance_input)),
                          "body": None if body is None else {
                              "rhs": body.rhs.serialize(), "chain": body.chain.serialize(),
                              "x0": list(body.x0), "name": body.name}}}

    @classmethod
    def from_payload(cls, payload: Mapping[str, object],
                     init: Callable[[np.random.Generator], np.ndarray] | None = None
                     ) -> tuple[StrictFeedbackPlant, StrictFeedbackBackstepping]:
        """The plant and law of :meth:`payload` (the networks' draws: the SRWNN's rebuilt
        from its options; another network's ``init`` is not carried)."""
        pl = payload["plant"]
        F = {k: ca.Function.deserialize(pl[k]) for k in ("f", "g", "nominal_f")}
        n = F["f"].numel_in(0)

        def parts(key: str) -> list[Callable[[ca.SX], ca.SX]]:
            return [lambda x, i=i, fn=F[key]: fn(x)[i] for i in range(n)]

        body = None
        if pl["body"] is not None:
            b = pl["body"]
            body = Body(rhs=ca.Function.deserialize(b["rhs"]),
                        chain=ca.Function.deserialize(b["chain"]), x0=tuple(b["x0"]),
                        name=b["name"])
        plant = StrictFeedbackPlant(parts("f"), parts("g"),
                                    None if pl["known"] else parts("nominal_f"),
                                    x0=pl["x0"], u_max=pl["u_max"], name=pl["name"],
                                    disturbance_input=pl["disturbance_input"], body=body)
        nets = {}
        for st in payload["steps"]:
            i, desc = int(st["step"]), st["description"]
            options = dict(desc.get("options") or {})
            if desc["family"] == "srwnn":
                net = srwnn_approximator(int(options["n_wavelets"]), desc["gradient"],
                                         int(desc["n_inputs"]))
            else:
                inputs = ca.Function.deserialize(st["inputs"])
                net = Approximator(
                    ca.Function.deserialize(st["network"]),
                    inputs=(StateInputs(i) if desc["inputs"] == StateInputs(i).__name__
                            else RebuiltInputs(inputs, desc["inputs"])),
                    init=init, name=desc["name"], gradient=desc["gradient"],
                    law_gradient=desc["law_gradient"], family=desc["family"],
                    options=options, positive=tuple(desc.get("positive", ())),
                    feeds=(n, n + 1))
            nets[i] = net
        law = cls(tuple(payload["gains"]), steps_of(nets, n), payload["derivatives"],
                  payload["filter_tau"])
        return plant, law


__all__ = ["DERIVATIVES", "DSC_TAU", "StrictFeedbackBackstepping", "regressor_size"]
