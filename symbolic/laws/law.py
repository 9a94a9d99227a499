"""The law of a design: what kind of backstepping it runs, as an object on the Design.

Two kinds, each the dispatch key (``law.kind``) of the graph builders:

* ``"heading"``, :class:`HeadingLaw`: the paper's plant and signals (eqs. 12-14) on a
  heading plant (a :class:`srwnn.symbolic.plants.model.PlantModel`: measurement
  ``[psi, r(, extras)]``, nominal ``F_bar``, ``B_bar``, reference
  ``[psi_d, psi_d_dot, psi_d_ddot]``, the robust term's ``theta_u`` of 3). Its laws are the
  structures of :mod:`srwnn.symbolic.laws.structures` (eq. 24, the default;
  command-filtered backstepping; the integral law), which say how the command is formed.
* ``"strict-feedback"``,
  :class:`srwnn.symbolic.laws.strict_feedback.law.StrictFeedbackBackstepping`: order-n
  adaptive backstepping on a :class:`srwnn.symbolic.plants.strict_feedback.
  StrictFeedbackPlant` (issue 18).

A law object answers what every consumer asks without building a graph: ``n_measured``,
``n_ref``, ``n_theta`` (the controller's interface, the state layout, the C sizes),
``measure`` (what the controller reads of the plant state), ``reference`` (the reference
vector at t), ``omega`` (the logged uncertainty), ``graphs`` (what the fingerprint hashes),
``check`` (the parts it can run) and ``describe``. Its graph builders are found by its
``kind`` in the tables of the symbolic consumers (``symbolic/controller.py``,
``symbolic/laws/closed_loop.py``, ``symbolic/law_derivation.py``): the paper's builders sit
above ``design.py``, which holds the law, so they cannot be methods of it without an import
cycle (docs/architecture.md).
"""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca

from srwnn.symbolic.laws.strict_feedback.law import StrictFeedbackBackstepping
from srwnn.symbolic.plants.disturbance import evaluate_disturbance
from srwnn.symbolic.plants.model import N_HEADING, N_THETA_U, PlantModel
from srwnn.symbolic.scenarios.reference import reference_triple
from srwnn.symbolic.validate import scalar_of_part

#: The one extra signal the controller keeps itself rather than measures (the
#: ``(r, delta_prev)`` input map's previous command, :mod:`srwnn.symbolic.laws.signals`).
DELTA_PREV = "delta_prev"


def measured_names(approximator: object) -> tuple[str, ...]:
    """The plant state entries the network's input map asks for by name, in its order."""
    return tuple(n for n in getattr(approximator, "measures", ()) if n != DELTA_PREV)


def measure(plant: PlantModel, names: tuple[str, ...], x: ca.SX) -> ca.SX:
    """``y = [psi, r, x[name] for name in names]`` of the plant state ``x``.

    Raises
    ------
    ValueError
        If the plant does not name a state entry the measurement needs.
    """
    y = plant.heading(x)
    if not names:
        return y
    return ca.vertcat(y, *[x[plant.state_index(n)] for n in names])


class HeadingLaw:
    """The interface of every heading law: the paper's plant and signals (eqs. 12-14).

    The law structures of :mod:`srwnn.symbolic.laws.structures` (eq. 24, command-filtered
    backstepping, the integral law) are heading laws: they share the measurement
    ``[psi, r(, extras)]``, the reference ``[psi_d, psi_d_dot, psi_d_ddot]``, the robust
    term's ``theta_u`` of 3, Omega of eq. (5) and the parts a fingerprint hashes; they
    differ in how the command is formed (``build``).
    """

    #: Which backstepping (the dispatch key of the graph builders): ``"heading"`` here,
    #: ``"strict-feedback"`` for the order-n law.
    kind = "heading"

    def n_measured(self, design: object) -> int:
        """``[psi, r]`` and the plant entries the network's input map names."""
        return N_HEADING + len(measured_names(design.approximator))

    def n_ref(self, design: object) -> int:
        """``[psi_d, psi_d_dot, psi_d_ddot]``."""
        return 3

    def n_theta(self, design: object) -> int:
        """``theta_u`` of the robust term, eq. (23)."""
        return N_THETA_U

    def measure(self, design: object, plant: PlantModel, x: ca.SX) -> ca.SX:
        """The measured vector ``[psi, r(, extras)]`` of ``plant`` (the design's plant, or
        a member of its family) at ``x``."""
        return measure(plant, measured_names(design.approximator), x)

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

    def graphs(self, design: object) -> dict[str, ca.Function]:
        """The plant (``rhs``, ``heading``, ``nominal_F``, ``nominal_B``), the network and
        its input map, the disturbance (``(t, x) -> d``) and the Lyapunov candidate at
        symbolic gains."""
        plant, net = design.plant, design.approximator
        h = ca.SX.sym("heading", N_HEADING + len(net.measures))
        ref = ca.SX.sym("ref", 3)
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

#: What a law object is: a heading law (:mod:`srwnn.symbolic.laws.structures`) or the
#: order-n strict-feedback law.
Law = HeadingLaw | StrictFeedbackBackstepping


def require_heading_law(design: object, what: str) -> None:
    """Refuse a design whose law is not a heading law where only those are built.

    Raises
    ------
    ValueError
        Naming ``what`` and the design's law (tuning, the comparison's baselines and the
        FMU's variable table are built for the heading law's [psi, r] and rudder).
    """
    if design.law.kind != HeadingLaw.kind:
        raise ValueError(f"{what}: built for the heading law ([psi, r], one rudder), got a "
                         f"design whose law is {design.law.name!r} (docs/strict-feedback.md)")


__all__ = ["DELTA_PREV", "HeadingLaw", "Law", "measure", "measured_names",
           "require_heading_law"]
