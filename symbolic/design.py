"""The design as one object: params, plant, approximator, modification, disturbance, Lyapunov.

Every consumer (controller graph, closed loop, derivation, checks, simulation, codegen, the
report) takes a :class:`Design` named ``design``; options, params or a design file become
one once, at the public edge (``srwnn/__init__`` and ``srwnn/commands/``, via
:func:`as_design`). Each part owns its properties: N_w and the gradient mode the SRWNN
approximator, the split the REMUS yaw plant, the modification's settings the modification.
``paper_design()`` is the paper's: the REMUS 100 yaw plant, the SRWNN observing Omega from
``(psi, r)``, the disturbance ``d_r = r sin(5 t)``, V3 of eq. (27), no modification.

:meth:`Design.fingerprint` names a design in every output: a hash of its description and of
its CasADi graphs, so two designs that differ anywhere that matters differ in it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca

from srwnn.symbolic.laws.law import HEADING, LAWS, Law, require_law
from srwnn.symbolic.laws.lyapunov import v3, vn
from srwnn.symbolic.laws.modifications import Modification, as_modification
from srwnn.symbolic.networks.approximator import (
    Approximator,
    heading_inputs,
    srwnn_approximator,
)
from srwnn.symbolic.params import FIELDS, ControllerParams
from srwnn.symbolic.plants.disturbance import PAPER_DISTURBANCE
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.remus_yaw import remus_yaw_plant

#: Bumped when the fingerprint's recipe changes (old fingerprints then never match). 2: the
#: description names the law (issue 18).
FINGERPRINT_VERSION = 2


@dataclass(frozen=True, eq=False)
class Design:
    """Everything a consumer needs to derive, check, simulate and export one controller.

    Parameters
    ----------
    params : ControllerParams
        Gains, T, beta, rudder limit.
    plant : PlantModel
        The actual plant and the nominal ``F_bar``, ``B_bar`` of the control law.
    approximator : Approximator or casadi.Function
        The network observing Omega; a bare ``(x, mem, A) -> (y, mem_next, dy_dA)`` Function
        is wrapped with the default inputs. The SRWNN (N_w = 1) by default; never None.
    modification : Modification or str
        The robust term on the laws solved from V3 (a name of
        :data:`srwnn.symbolic.laws.modifications.MODIFICATIONS` gets its defaults).
    disturbance : callable or None
        ``(t, x) -> d``, a yaw acceleration (rad/s^2) added to the plant along
        ``plant.disturbance_gain()``; ``None`` for none.
    lyapunov : callable
        ``(E1, E2, A_tilde, theta_u_tilde, lambda1=, lambda2=) -> V``; V3 of eq. (27).
    name : str
        Label for reports.
    law : HeadingBackstepping or StrictFeedbackBackstepping
        The backstepping it runs (:mod:`srwnn.symbolic.laws.law`): the paper's by default;
        ``srwnn.backstepping_design`` builds the order-n one. It checks the other parts.

    Raises
    ------
    ValueError
        Naming the field, for a part of the wrong type or one the law cannot run.
    """

    params: ControllerParams = field(default_factory=ControllerParams)
    plant: PlantModel = field(default_factory=remus_yaw_plant)
    approximator: Approximator = field(default_factory=srwnn_approximator)
    modification: Modification = field(default_factory=as_modification)
    disturbance: Callable[..., object] | None = PAPER_DISTURBANCE
    lyapunov: Callable[..., ca.SX] = v3
    name: str = "design"
    law: Law = HEADING

    def __post_init__(self) -> None:
        if not isinstance(self.params, ControllerParams):
            raise ValueError(f"params must be a ControllerParams, got {self.params!r}")
        require_law(self.law)
        if self.approximator is None:
            raise ValueError("approximator must be an Approximator or a casadi.Function, "
                             "got None (the SRWNN is the default: leave it out)")
        object.__setattr__(self, "approximator", Approximator.of(self.approximator))
        object.__setattr__(self, "modification", as_modification(self.modification))
        self.law.check(self)  # the plant, network and candidate this law can run
        if self.disturbance is not None:
            if not callable(self.disturbance):
                raise ValueError(f"disturbance must be callable or None, got "
                                 f"{self.disturbance!r}")
            self.plant.disturbance_gain()  # refuses a plant it cannot act on
        if not callable(self.lyapunov):
            raise ValueError(f"lyapunov must be callable, got {self.lyapunov!r}")
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")

    def replace(self, **changes: object) -> Design:
        """Return a copy with ``changes`` applied (and validated).

        ``params`` fields may be given directly (``design.replace(k1=2.0)``), and so may the
        modification's settings (``design.replace(sigma1=0.2)``).

        Raises
        ------
        ValueError
            For a name that is neither a part, a params field nor a modification setting.
        """
        own = {f.name for f in dataclasses.fields(self)}
        changes = dict(changes)
        param_changes = {k: changes.pop(k) for k in list(changes) if k in FIELDS}
        if param_changes:
            changes["params"] = changes.get("params", self.params).replace(**param_changes)
        mod = changes.get("modification", self.modification)
        extra = {k: changes.pop(k) for k in list(changes) if k not in own}
        if extra:
            changes["modification"] = as_modification(mod, **extra)
        return dataclasses.replace(self, **changes)

    def key(self) -> tuple:
        """A cheap hashable identity of the design's content (for in-process caches)."""
        return (self.params, id(self.plant), id(self.approximator), self.modification,
                id(self.disturbance), id(self.lyapunov), self.law.key())

    def describe(self) -> dict[str, object]:
        """JSON-friendly description (``srwnn design --show``)."""
        return {
            "name": self.name,
            "params": self.params.to_dict(),
            "plant": self.plant.describe(),
            "approximator": self.approximator.describe(),
            "modification": self.modification.describe(),
            "disturbance": callable_label(self.disturbance),
            "lyapunov": getattr(self.lyapunov, "__name__", callable_label(self.lyapunov)),
            "law": self.law.describe(),
        }

    def graphs(self) -> dict[str, ca.Function]:
        """The design's parts as CasADi Functions (what the fingerprint hashes): the law's."""
        return self.law.graphs(self)

    def fingerprint(self) -> str:
        """A stable hash of the design's description and its CasADi graphs (sha256 hex).

        Equal for two designs built the same way in any process; different when a gain, a
        part's option or any graph differs. Every JSON output of srwnn names its design by
        it (``"design": {"fingerprint": ...}``).
        """
        cached = self.__dict__.get("_fingerprint")
        if cached is not None:
            return cached
        h = hashlib.sha256(f"srwnn-design-v{FINGERPRINT_VERSION}\0".encode())
        desc = self.describe()
        desc.pop("name")  # a label: renaming a design does not change what it is
        h.update(json.dumps(desc, sort_keys=True, default=str).encode())
        for key, f in sorted(self.graphs().items()):
            h.update(f"\0{key}\0".encode())
            h.update(f.serialize().encode())
        digest = h.hexdigest()
        object.__setattr__(self, "_fingerprint", digest)
        return digest

    def identity(self) -> dict[str, str]:
        """The top-level ``"design"`` object of every JSON output: fingerprint and name."""
        return {"fingerprint": self.fingerprint(), "name": self.name}

    def serialize(self) -> str:
        """The design as JSON text: its description and its graphs (``Function.serialize``).

        Enough to rebuild it with :meth:`deserialize` in another process, with the same
        fingerprint: the C manifest carries it, so ``srwnn check-package`` can re-check any
        design, not only the paper's. The network's initial-weight draw is Python code and
        is not carried (except the SRWNN's, which is rebuilt from its options).
        """
        plant = self.plant
        return json.dumps({
            "format": f"srwnn-design-v{FINGERPRINT_VERSION}",
            "fingerprint": self.fingerprint(),
            "description": self.describe(),
            "plant": {"x0": list(plant.x0), "name": plant.name, "kind": plant.kind,
                      "options": dict(plant.options), "wrap_heading": plant.wrap_heading,
                      "disturbance_input": (None if plant.disturbance_input is None
                                            else list(plant.disturbance_input)),
                      "heading_index": (None if plant.heading_index is None
                                        else list(plant.heading_index))},
            "graphs": {k: f.serialize() for k, f in self.graphs().items()},
            "law": None if self.law is HEADING else self.law.payload(self),
        }, sort_keys=True, default=str)

    @classmethod
    def deserialize(cls, text: str,
                    init: Callable[[object], object] | None = None) -> Design:
        """Rebuild a design from :meth:`serialize`'s text.

        Parameters
        ----------
        text : str
        init : callable, optional
            The network's initial-weight draw (not carried in the text).

        Raises
        ------
        ValueError
            Malformed text, or a rebuilt design whose fingerprint differs from the one
            recorded (the text was edited, or this srwnn builds the parts differently).
        """
        try:
            data = json.loads(text)
            desc, graphs, pl = data["description"], data["graphs"], data["plant"]
            fn = {k: ca.Function.deserialize(v) for k, v in graphs.items()}
            params = dict(desc["params"])
            if params.get("delta_max") == "inf":
                params["delta_max"] = float("inf")
            law_name = desc.get("law", {}).get("name", HEADING.name)
            if law_name != HEADING.name:  # a law that carries its own parts
                plant, law = LAWS[law_name].from_payload(data["law"], init)
                design = cls(params=ControllerParams(**params), plant=plant,
                             approximator=law.stack, modification=desc["modification"]["name"],
                             disturbance=_rebuilt_disturbance(fn, desc["disturbance"]),
                             lyapunov=_rebuilt_lyapunov(fn["lyapunov"], desc["lyapunov"]),
                             name=desc["name"], law=law)
                return _checked(design, data["fingerprint"])
            plant = PlantModel(
                rhs=fn["rhs"], heading=fn["heading"], nominal_F=fn["nominal_F"],
                nominal_B=fn["nominal_B"], x0=tuple(pl["x0"]), name=pl["name"],
                disturbance_input=(None if pl["disturbance_input"] is None
                                   else tuple(pl["disturbance_input"])),
                heading_index=(None if pl["heading_index"] is None
                               else tuple(pl["heading_index"])),
                wrap_heading=bool(pl["wrap_heading"]), kind=pl["kind"], options=pl["options"])
            net_desc = desc["approximator"]
            approximator = _rebuilt_network(fn, net_desc, init)
            mod = dict(desc["modification"])
            design = cls(
                params=ControllerParams(**params), plant=plant, approximator=approximator,
                modification=as_modification(mod.pop("name"), **mod),
                disturbance=_rebuilt_disturbance(fn, desc["disturbance"]),
                lyapunov=_rebuilt_lyapunov(fn["lyapunov"], desc["lyapunov"]),
                name=desc["name"])
            recorded = data["fingerprint"]
        except (KeyError, TypeError, ValueError, RuntimeError) as exc:
            raise ValueError(f"serialized design: malformed ({type(exc).__name__}: "
                             f"{' '.join(str(exc).split())[:200]})") from None
        return _checked(design, recorded)


def _checked(design: Design, recorded: object) -> Design:
    """``design`` if its fingerprint is the recorded one, else ``ValueError``."""
    if design.fingerprint() != recorded:
        raise ValueError(f"serialized design: the rebuilt design's fingerprint "
                         f"{design.fingerprint()[:16]} differs from the recorded "
                         f"{str(recorded)[:16]}")
    return design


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
    def __call__(self, heading: ca.SX, ref: ca.SX) -> ca.SX:
        return self.function(heading, ref)


class _Disturbance(_Named):
    def __call__(self, t: object, x: object) -> object:
        return self.function(t, x)


class _Lyapunov(_Named):
    def __call__(self, E1: ca.SX, E2: ca.SX, A_tilde: ca.SX, theta_u_tilde: ca.SX, *,
                 lambda1: object, lambda2: object) -> ca.SX:
        return self.function(ca.vertcat(E1, E2), A_tilde, theta_u_tilde, lambda1, lambda2)


def _rebuilt_network(fn: dict[str, ca.Function], desc: dict,
                     init: Callable[[object], object] | None) -> Approximator:
    """The network of a serialized design; the SRWNN's initial draw rebuilt from N_w."""
    options = dict(desc.get("options") or {})
    if desc.get("family") == "srwnn" and init is None:
        init = srwnn_approximator(int(options["n_wavelets"]), desc["gradient"]).init
    inputs = (heading_inputs if desc["inputs"] == heading_inputs.__name__
              else _Inputs(fn["inputs"], desc["inputs"]))
    return Approximator(fn["network"], inputs=inputs, init=init, name=desc["name"],
                        gradient=desc["gradient"], law_gradient=desc["law_gradient"],
                        family=desc["family"], options=options,
                        positive=tuple(desc.get("positive", ())))


def _rebuilt_disturbance(fn: dict[str, ca.Function], label: str | None) -> object:
    if label is None:
        return None
    if label == repr(PAPER_DISTURBANCE):  # its rotated sines shape the rollout graph
        return PAPER_DISTURBANCE
    return _Disturbance(fn["disturbance"], label)


def _rebuilt_lyapunov(function: ca.Function, label: str) -> Callable[..., ca.SX]:
    known = {v3.__name__: v3, vn.__name__: vn}
    return known[label] if label in known else _Lyapunov(function, label)


def paper_design(plant_split: str = "linear", *, n_wavelets: int = 1,
                 gradient: str = "truncated", modification: object = "none",
                 params: ControllerParams | None = None, **changes: object) -> Design:
    """The paper's design: REMUS 100 yaw plant, SRWNN on (psi, r), ``r sin(5 t)``, V3.

    Parameters
    ----------
    plant_split : {"linear", "exact", "zero"}
        What the controller knows of the REMUS yaw plant (docs/paper-notes.md section 1).
    n_wavelets, gradient
        The SRWNN's N_w and gradient mode (Table 1: 1, truncated).
    modification : str or Modification
        The robust term (``"none"``: the paper's eqs. 25-26).
    params : ControllerParams, optional
        Section IV / Table 1 by default.
    **changes
        ControllerParams fields or settings of the modification, applied on top.

    Raises
    ------
    ValueError
        Naming any argument that is unknown or out of range.
    """
    params = ControllerParams() if params is None else params
    if not isinstance(params, ControllerParams):
        raise ValueError(f"params must be a ControllerParams, got {params!r}")
    param_changes = {k: changes.pop(k) for k in list(changes) if k in FIELDS}
    if param_changes:
        params = params.replace(**param_changes)
    return Design(params=params, plant=remus_yaw_plant(plant_split),
                  approximator=srwnn_approximator(n_wavelets, gradient),
                  modification=as_modification(modification, **changes), name="paper")


def as_design(design: object = None) -> Design:
    """A :class:`Design` from a Design, a bare ControllerParams (the paper's) or None.

    Only the public edge calls this (``srwnn/__init__`` and ``srwnn/commands/``); everything
    below takes a Design.

    Raises
    ------
    ValueError
        For anything else, naming the type.
    """
    if design is None:
        return paper_design()
    if isinstance(design, Design):
        return design
    if isinstance(design, ControllerParams):
        return paper_design(params=design)
    raise ValueError(f"design must be a Design or ControllerParams, got {design!r}")


def require_design(design: object, what: str = "design") -> Design:
    """``design`` if it is a :class:`Design`; else ``ValueError`` saying how to build one.

    The layers below the public edge call this: they never read a ControllerParams as the
    paper's design.
    """
    if isinstance(design, Design):
        return design
    raise ValueError(f"{what} must be a Design, got {type(design).__name__} (build one with "
                     "srwnn.paper_design(params=...) or srwnn.Design(...))")


__all__ = ["FINGERPRINT_VERSION", "Design", "as_design", "paper_design", "require_design"]
