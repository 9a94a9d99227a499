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

from srwnn.symbolic.design_rebuild import (
    callable_label,
    rebuilt_disturbance,
    rebuilt_lyapunov,
    rebuilt_network,
)
from srwnn.symbolic.laws.law import Law
from srwnn.symbolic.laws.lyapunov import v3
from srwnn.symbolic.laws.modifications import Modification, as_modification
from srwnn.symbolic.laws.strict_feedback.law import StrictFeedbackBackstepping
from srwnn.symbolic.laws.structures import DEFAULT_LAW, as_law
from srwnn.symbolic.networks.approximator import (
    Approximator,
    srwnn_approximator,
)
from srwnn.symbolic.params import FIELDS, ControllerParams
from srwnn.symbolic.plants.disturbance import PAPER_DISTURBANCE
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.remus_yaw import remus_yaw_plant

#: Bumped when the fingerprint's recipe changes (old fingerprints then never match). The
#: description names the law only when it is not eq. (24), so the designs of eq. (24) keep
#: their fingerprints.
FINGERPRINT_VERSION = 1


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
    law : Law or str
        The backstepping it runs and how the command is formed: a heading law (a name of
        :data:`srwnn.symbolic.laws.structures.LAWS` gets its defaults): eq. (24) by
        default, or command-filtered backstepping, or the integral law; or the order-n
        strict-feedback law that ``srwnn.backstepping_design`` builds. It checks the other
        parts.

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
    law: Law = field(default_factory=as_law)

    def __post_init__(self) -> None:
        if not isinstance(self.params, ControllerParams):
            raise ValueError(f"params must be a ControllerParams, got {self.params!r}")
        if self.approximator is None:
            raise ValueError("approximator must be an Approximator or a casadi.Function, "
                             "got None (the SRWNN is the default: leave it out)")
        object.__setattr__(self, "approximator", Approximator.of(self.approximator))
        object.__setattr__(self, "modification", as_modification(self.modification))
        object.__setattr__(self, "law", as_law(self.law))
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
        law's settings (``design.replace(integral_gain=0.2)``) and the modification's
        (``design.replace(sigma1=0.2)``).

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
        law = as_law(changes.get("law", self.law))
        law_changes = {k: changes.pop(k) for k in list(changes)
                       if k not in own and k in law.settings()}
        if law_changes:
            changes["law"] = law.replace(**law_changes)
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
        """JSON-friendly description (``srwnn design --show``).

        The law is named only when it is not eq. (24) (``"law"``), so the paper's design and
        every design of eq. (24) keep the description (and the fingerprint) they had.
        """
        out = {
            "name": self.name,
            "params": self.params.to_dict(),
            "plant": self.plant.describe(),
            "approximator": self.approximator.describe(),
            "modification": self.modification.describe(),
            "disturbance": callable_label(self.disturbance),
            "lyapunov": getattr(self.lyapunov, "__name__", callable_label(self.lyapunov)),
        }
        if self.law.name != DEFAULT_LAW:
            out["law"] = self.law.describe()
        return out

    def graphs(self) -> dict[str, ca.Function]:
        """The design's parts as CasADi Functions (what the fingerprint hashes): the law's
        (:meth:`srwnn.symbolic.laws.law.HeadingLaw.graphs`)."""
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
                                        else list(plant.heading_index)),
                      "state_names": list(getattr(plant, "state_names", ()))},
            "graphs": {k: f.serialize() for k, f in self.graphs().items()},
            "law": self.law.payload(self) if self.law.kind == "strict-feedback" else None,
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
            if data.get("law") is not None:  # a law that carries its own parts
                plant, law = StrictFeedbackBackstepping.from_payload(data["law"], init)
                design = cls(params=ControllerParams(**params), plant=plant,
                             approximator=law.stack, modification=desc["modification"]["name"],
                             disturbance=rebuilt_disturbance(fn, desc["disturbance"]),
                             lyapunov=rebuilt_lyapunov(fn["lyapunov"], desc["lyapunov"]),
                             name=desc["name"], law=law)
                return _checked(design, data["fingerprint"])
            plant = PlantModel(
                rhs=fn["rhs"], heading=fn["heading"], nominal_F=fn["nominal_F"],
                nominal_B=fn["nominal_B"], x0=tuple(pl["x0"]), name=pl["name"],
                disturbance_input=(None if pl["disturbance_input"] is None
                                   else tuple(pl["disturbance_input"])),
                heading_index=(None if pl["heading_index"] is None
                               else tuple(pl["heading_index"])),
                wrap_heading=bool(pl["wrap_heading"]), kind=pl["kind"], options=pl["options"],
                state_names=tuple(pl.get("state_names", ())))
            net_desc = desc["approximator"]
            approximator = rebuilt_network(fn, net_desc, init)
            mod = dict(desc["modification"])
            law = dict(desc.get("law") or {"name": DEFAULT_LAW})
            law = as_law(law.pop("name"), **{k: float(v) for k, v in law.items()})
            design = cls(
                params=ControllerParams(**params), plant=plant, approximator=approximator,
                modification=as_modification(mod.pop("name"), **mod),
                disturbance=rebuilt_disturbance(fn, desc["disturbance"]),
                lyapunov=rebuilt_lyapunov(fn["lyapunov"], desc["lyapunov"]),
                name=desc["name"], law=law)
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
