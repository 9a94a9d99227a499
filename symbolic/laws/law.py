"""The law of a design: what kind of backstepping it runs, as an object on the Design.

Two laws, in the registry :data:`LAWS`:

* ``"heading"``, :class:`HeadingBackstepping`: the paper's (eqs. 12-14, 24-26) on a heading
  plant (a :class:`srwnn.symbolic.plants.model.PlantModel`: measurement ``[psi, r]``,
  nominal ``F_bar``, ``B_bar``, reference ``[psi_d, psi_d_dot, psi_d_ddot]``, the robust
  term's ``theta_u`` of 3). Every design is this one unless built otherwise.
* ``"strict-feedback"``,
  :class:`srwnn.symbolic.laws.strict_feedback.law.StrictFeedbackBackstepping`: order-n
  adaptive backstepping on a :class:`srwnn.symbolic.plants.strict_feedback.
  StrictFeedbackPlant` (issue 18).

A law object answers what every consumer asks without building a graph: ``n_measured``,
``n_ref``, ``n_theta`` (the controller's interface, the state layout, the C sizes),
``measure`` (what the controller reads of the plant state), ``reference`` (the reference
vector at t), ``omega`` (the logged uncertainty), ``graphs`` (what the fingerprint hashes),
``check`` (the parts it can run) and ``describe``. Its graph builders are found by its
``name`` in the tables of the symbolic consumers (``symbolic/controller.py``,
``symbolic/laws/closed_loop.py``, ``symbolic/law_derivation.py``): the paper's builders sit
above ``design.py``, which holds the law, so they cannot be methods of it without an import
cycle (docs/architecture.md).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.laws.strict_feedback.law import StrictFeedbackBackstepping
from srwnn.symbolic.plants.disturbance import evaluate_disturbance
from srwnn.symbolic.plants.model import N_HEADING, N_THETA_U, PlantModel
from srwnn.symbolic.scenarios.reference import reference_triple
from srwnn.symbolic.validate import scalar_of_part


@dataclass(frozen=True)
class HeadingBackstepping:
    """The paper's heading backstepping law: eqs. (12)-(14), (24), laws from V3 (eq. 27)."""

    name = "heading"
    title = "the paper's heading backstepping (eqs. 12-14, 24-26)"

    def n_measured(self, design: object) -> int:
        """``[psi, r]``."""
        return N_HEADING

    def n_ref(self, design: object) -> int:
        """``[psi_d, psi_d_dot, psi_d_ddot]``."""
        return 3

    def n_theta(self, design: object) -> int:
        """``theta_u`` of the robust term, eq. (23)."""
        return N_THETA_U

    def measure(self, plant: PlantModel, x: ca.SX) -> ca.SX:
        """The plant's heading ``[psi, r]``."""
        return plant.heading(x)

    def reference(self, t: ca.SX, heading: Callable[[ca.SX], ca.SX]) -> ca.SX:
        """``[psi_d, psi_d_dot, psi_d_ddot]`` (:func:`reference_triple`)."""
        return reference_triple(t, heading)

    def omega(self, plant: PlantModel, x: ca.SX, x_dot: Callable[[], ca.SX],
              delta: ca.SX) -> ca.SX:
        """Omega of eq. (5): the actual yaw acceleration minus ``F_bar + B_bar delta``.

        The actual ``r_dot`` is the chain rule of ``heading(x)[1]`` along the plant
        (``x_dot()``, the plant's rate with the disturbance), by AD.
        """
        y = plant.heading(x)
        r_dot = ca.mtimes(ca.jacobian(y[1], x), x_dot())
        return r_dot - plant.nominal_F(y) - plant.nominal_B(y) * delta

    def check(self, design: object) -> None:
        """Refuse a design whose parts this law cannot run.

        Raises
        ------
        ValueError
            A plant that is not a heading ``PlantModel`` or a network not fed the heading
            law's signals.
        """
        if not isinstance(design.plant, PlantModel):
            raise ValueError(f"plant must be a PlantModel, got {type(design.plant).__name__}"
                             " (a StrictFeedbackPlant takes srwnn.backstepping_design)")
        if design.approximator.feeds != (N_HEADING, 3):
            raise ValueError(f"approximator: the heading law feeds its network ([psi, r], "
                             f"ref[3]), got feeds {design.approximator.feeds}")

    def describe(self) -> dict[str, object]:
        """JSON-friendly description."""
        return {"name": self.name}

    def graphs(self, design: object) -> dict[str, ca.Function]:
        """The plant (``rhs``, ``heading``, ``nominal_F``, ``nominal_B``), the network and
        its input map, the disturbance (``(t, x) -> d``) and the Lyapunov candidate at
        symbolic gains."""
        plant, net = design.plant, design.approximator
        h, ref = ca.SX.sym("heading", N_HEADING), ca.SX.sym("ref", 3)
        out = {"rhs": plant.rhs, "heading": plant.heading, "nominal_F": plant.nominal_F,
               "nominal_B": plant.nominal_B, "network": net.function,
               "inputs": ca.Function("inputs", [h, ref], [ca.SX(net.inputs(h, ref))])}
        if design.disturbance is not None:
            t, x = ca.SX.sym("t"), ca.SX.sym("x", plant.n_states)
            d = evaluate_disturbance(design.disturbance, t, x, plant.heading)
            out["disturbance"] = ca.Function("disturbance", [t, x], [ca.SX(d)])
        E = ca.SX.sym("E", 2)
        At, tt = ca.SX.sym("A_tilde", net.n_A), ca.SX.sym("theta_tilde", N_THETA_U)
        l1, l2 = ca.SX.sym("lambda1"), ca.SX.sym("lambda2")
        V = scalar_of_part("lyapunov", design.lyapunov, E[0], E[1], At, tt, lambda1=l1,
                           lambda2=l2)
        out["lyapunov"] = ca.Function("lyapunov", [E, At, tt, l1, l2], [V])
        return out

    def key(self) -> tuple:
        """A hashable identity for in-process caches."""
        return (self.name,)


#: The paper's law: one shared instance.
HEADING = HeadingBackstepping()

#: Laws by name.
LAWS: dict[str, type] = {"heading": HeadingBackstepping,
                         "strict-feedback": StrictFeedbackBackstepping}

#: What a law object is (the two of :data:`LAWS`).
Law = HeadingBackstepping | StrictFeedbackBackstepping


def require_law(law: object) -> Law:
    """``law`` if it is one of :data:`LAWS`'s; else ``ValueError`` naming it."""
    if type(law) not in LAWS.values():
        raise ValueError(f"law must be one of the laws {tuple(LAWS)} (srwnn.symbolic.laws.law)"
                         f", got {law!r}")
    return law


def require_heading_law(design: object, what: str) -> None:
    """Refuse a design whose law is not the paper's heading law where only it is built.

    Raises
    ------
    ValueError
        Naming ``what`` and the design's law (tuning, the comparison's baselines and the
        FMU's variable table are built for the heading law's [psi, r] and rudder).
    """
    name = design.law.name
    if name != HEADING.name:
        raise ValueError(f"{what}: built for the heading law ([psi, r], one rudder), got a "
                         f"design whose law is {name!r} (docs/strict-feedback.md)")


__all__ = ["HEADING", "LAWS", "HeadingBackstepping", "Law", "require_heading_law",
           "require_law"]
