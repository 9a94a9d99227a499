"""The registry of checks: what applies to a design, declared in terms of its parts.

Each :class:`Check` names a group of checks, the function that runs it (``(design, quick) ->
list of CheckResult``; the functions live next to their concepts in ``proofs/``,
``certificates/``, ``oracles/`` and ``trajectory/``) and its :class:`Scope`: the plant kinds,
approximator families, modifications and gradient modes it applies to, and any further need
(beta > 0, an initial-weight draw for the teacher, an ultimate-bound argument). A check that
does not apply is listed in :attr:`CheckList.skipped` with the stated reason, never run as a
check that cannot fail. The one result type is :class:`srwnn.verification.result.CheckResult`.

The cancellation is generalised (issue 15 item 3): "the A_tilde and theta_tilde terms of
V3_dot are exactly the modification's stated terms" (zero for ``none``) applies to every
modification (:mod:`srwnn.verification.proofs.stated_terms`). What stays the paper's is
declared so, with the reason: Theorem 1, its bound and verdict, the region certificates of
that bound, the attribution of its positive terms and the matched-case Lyapunov
trajectories are statements about the laws of eqs. (25)-(26) without a robust term (a
modification's own result is its ultimate bound). The design's graphs are checked finite on
its operating box, the plant integration's order is measured on its plant, a library plant
is checked against its physics, and a plant that wraps the heading error gets the checks
across +-pi along its own trajectories. ``srwnn verify`` prints the list; ``srwnn
reproduce`` puts it in its report.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.structures import DEFAULT_LAW, LAWS
from srwnn.verification.certificates.region import region_results
from srwnn.verification.oracles.finite_graphs import finite_graphs_results
from srwnn.verification.oracles.gradient import network_oracle_results, srwnn_oracle_results
from srwnn.verification.oracles.integration import integration_results
from srwnn.verification.oracles.modification_rates import TYPED_OPERATORS, operator_results
from srwnn.verification.oracles.sampled_update import sampled_update_results
from srwnn.verification.plants.physics import PHYSICS_KINDS, plant_physics_results
from srwnn.verification.proofs.attribution import attribution_results
from srwnn.verification.proofs.bound_forms import missing_argument
from srwnn.verification.proofs.cancellation import own_gradient_results
from srwnn.verification.proofs.derived_laws import derived_law_results
from srwnn.verification.proofs.law_structures import (
    law_rejection_results,
    law_structure_results,
)
from srwnn.verification.proofs.stated_results import (
    stated_rejection_results,
    stated_terms_results,
    stated_terms_sweep,
)
from srwnn.verification.proofs.strict_feedback import (
    sf_identity_results,
    sf_order_sweep,
    sf_rejection_results,
)
from srwnn.verification.proofs.theorem1 import bound_results, verdict_results
from srwnn.verification.proofs.ultimate_bound import ultimate_bound_checks
from srwnn.verification.result import CheckResult, source_of
from srwnn.verification.trajectory.cases import (
    boundary_layer_results,
    matched_results,
    rejection_results,
)
from srwnn.verification.trajectory.strict_feedback import sf_trajectory_results
from srwnn.verification.trajectory.wrap import wrap_results, wraps


@dataclass(frozen=True, init=False)
class OneOf:
    """A part's name must be one of ``values``; ``why`` says why (in a skip reason)."""

    values: tuple[str, ...]
    why: str = ""

    def __init__(self, *values: str, why: str = "") -> None:
        object.__setattr__(self, "values", tuple(values))
        object.__setattr__(self, "why", why)

    def admits(self, value: str) -> bool:
        """Whether ``value`` is in scope."""
        return value in self.values

    def text(self) -> str:
        """How the scope reads in a reason."""
        return " or ".join(repr(v) for v in self.values)


@dataclass(frozen=True, init=False)
class NoneOf:
    """A part's name must be none of ``values``; ``why`` says why (in a skip reason)."""

    values: tuple[str, ...]
    why: str = ""

    def __init__(self, *values: str, why: str = "") -> None:
        object.__setattr__(self, "values", tuple(values))
        object.__setattr__(self, "why", why)

    def admits(self, value: str) -> bool:
        """Whether ``value`` is in scope."""
        return value not in self.values

    def text(self) -> str:
        """How the scope reads in a reason."""
        return "anything but " + " or ".join(repr(v) for v in self.values)


#: A further need of a check: ``design -> ""`` when met, else the reason it is not.
Need = Callable[[Design], str]


@dataclass(frozen=True)
class Scope:
    """The designs a check applies to, in terms of the design's parts.

    Attributes
    ----------
    law : OneOf or NoneOf, optional
        On ``design.law.name``: a heading law's structure (``"backstepping"``, eq. 24, the
        paper's; ``"command-filtered"``; ``"integral"``) or ``"strict-feedback"``.
    plant : OneOf or NoneOf, optional
        On ``design.plant.kind`` (``None``: any).
    approximator : OneOf or NoneOf, optional
        On ``design.approximator.family``.
    modification : OneOf or NoneOf, optional
        On ``design.modification.name``.
    gradient : OneOf or NoneOf, optional
        On ``design.approximator.gradient``.
    needs : tuple of Need
        Further needs, each ``design -> reason`` (``""`` when met).

    A design out of scope is told which part is out and why (the match's ``why``).
    """

    law: OneOf | NoneOf | None = None
    plant: OneOf | NoneOf | None = None
    approximator: OneOf | NoneOf | None = None
    modification: OneOf | NoneOf | None = None
    gradient: OneOf | NoneOf | None = None
    needs: tuple[Need, ...] = ()

    def reason(self, design: Design) -> str:
        """``""`` if the check applies to ``design``, else why it does not."""
        parts = (("law", self.law, design.law.name),
                 ("plant kind", self.plant, design.plant.kind),
                 ("approximator family", self.approximator, design.approximator.family),
                 ("modification", self.modification, design.modification.name),
                 ("gradient mode", self.gradient, design.approximator.gradient))
        for what, match, value in parts:
            if match is not None and not match.admits(value):
                why = f"{what} is {value!r}; the check applies to {match.text()}"
                return f"{why}: {match.why}" if match.why else why
        for need in self.needs:
            why = need(design)
            if why:
                return why
        return ""


@dataclass(frozen=True)
class Check:
    """A registry entry: a group of checks and the designs it applies to.

    Attributes
    ----------
    name : str
    run : callable
        ``(design, quick) -> list of CheckResult``.
    scope : Scope
    trajectory : bool
        Whether it runs along trajectories (``run_checks(trajectory=False)`` leaves it out).
    """

    name: str
    run: Callable[[Design, bool], list[CheckResult]]
    scope: Scope = Scope()
    trajectory: bool = False


def needs_beta(design: Design) -> str:
    """Case (b) of the trajectory checks needs a boundary layer."""
    return "" if design.params.beta > 0 else "needs beta > 0 (a boundary layer)"


def needs_teacher(design: Design) -> str:
    """The matched case needs teacher weights A*: the network's initial-weight draw."""
    return ("" if design.approximator.init is not None else
            "needs the matched teacher case: a network with an initial-weight draw (init) "
            "for the teacher weights A*")


#: The heading laws (the structures of eq. 24, command-filtered backstepping, the integral
#: law), and the order-n strict-feedback law (issue 18).
HEADING_LAW = OneOf(*LAWS, why="a check of a heading law (eqs. 12-14 on a heading plant); "
                    "the strict-feedback law has its own proofs of V_n")
SF_LAW = OneOf("strict-feedback", why="a check of the order-n strict-feedback law (V_n)")
EQ24 = OneOf(DEFAULT_LAW, why="the paper's checks are about eq. (24) and its errors E1, "
             "E2; another law structure has its own proof (V3_dot of the law)")
OTHER_LAWS = OneOf(*(n for n in LAWS if n != DEFAULT_LAW),
                   why="eq. (24) has the paper's own proofs")


def needs_exact(design: Design) -> str:
    """The continuous trajectory check needs exact derivatives (DSC's filters are sampled)."""
    return ("" if design.law.derivatives == "exact" else
            "needs exact derivatives: the DSC filters advance once per sample, which the "
            "continuous mode does not model")


def needs_teacher_steps(design: Design) -> str:
    """The matched teacher is the steps' own networks: it needs one, with a weight draw."""
    steps = [i for i, _ in design.law.steps]
    if not steps:
        return "needs an approximated step (the matched teacher is a network)"
    if any(net.init is None for _, net in design.law.steps):
        return "needs an initial-weight draw (init) for the teacher weights A*"
    return ""


def needs_plain_inputs(design: Design) -> str:
    """The matched teacher is a network of the plant's ``[psi, r]``: an input map that reads
    more (the previous command, a measured sway velocity) has none."""
    extra = design.approximator.measures
    return ("" if not extra else "needs a network of [psi, r] for the matched teacher; the "
            f"input map also reads {', '.join(extra)}")


#: The paper's checks are about the laws of eqs. (25)-(26).
PAPER_LAWS = OneOf("none", why="Theorem 1, its bound and the terms that make it positive are "
                   "about the laws of eqs. (25)-(26) without a robust term; a modification's "
                   "stated terms are checked by the stated-term check and its own result is "
                   "its ultimate bound")
SRWNN = OneOf("srwnn", why="the SRWNN of eqs. (6)-(9) only; this design has its own network")
USER_NETWORK = NoneOf("srwnn", why="the SRWNN has its own oracles, and its law's gradient is "
                      "CasADi's own")
TRUNCATED = OneOf("truncated", why="the matched case carries no memory sensitivity")
PAPER = Scope(law=EQ24, modification=PAPER_LAWS)
MATCHED = Scope(law=EQ24, modification=PAPER_LAWS, gradient=TRUNCATED,
                needs=(needs_teacher, needs_plain_inputs))
SF = Scope(law=SF_LAW)
#: Eq. (24)'s checks whatever the modification.
EQ24_ANY = Scope(law=EQ24)


def needs_stated_terms(design: Design) -> str:
    """The stated terms of a law structure other than eq. (24) are checked with a robust
    modification; without one its own proof (V3_dot of the law structure) shows the
    cancellation."""
    return ("" if design.law.name == DEFAULT_LAW or design.modification.name != "none" else
            "the law structure's own proof (V3_dot of the law structure) shows the "
            "cancellation; the stated terms are checked when it adds a robust modification")


#: The stated terms of V3_dot: eq. (24) with any modification, and any heading law with one
#: (the modification's rates are solved and stated in the law's own errors).
STATED = Scope(law=HEADING_LAW, needs=(needs_stated_terms,))


def registry() -> list[Check]:
    """The check registry, in run order."""
    return [
        Check("the design's graphs are finite", finite_graphs_results),
        Check("plant physics (dissipation, reference eigenvalues)", plant_physics_results,
              Scope(law=HEADING_LAW,
                    plant=OneOf(*PHYSICS_KINDS, why="a physics reference exists for the "
                                "library's REMUS models; a user plant states its own"))),
        Check("plant integration order (RK4)", integration_results),
        Check("A_tilde and theta_tilde terms = the modification's stated terms",
              stated_terms_results, STATED),
        Check("stated terms, N_w in {1, 2} x both gradient modes", stated_terms_sweep,
              Scope(law=EQ24, approximator=SRWNN)),
        Check("eq. (25) with the network's own dy_dA", own_gradient_results,
              Scope(law=EQ24, approximator=USER_NETWORK)),
        Check("stated-term check rejects wrong laws", stated_rejection_results, STATED),
        Check("V3_dot bound and Theorem 1", bound_results, PAPER),
        Check("derived laws = eq. (25)-(26)", derived_law_results, EQ24_ANY),
        Check("V3_dot of the law structure (closed form, bound, command-free)",
              law_structure_results, Scope(modification=PAPER_LAWS, law=OTHER_LAWS)),
        Check("law structure proof rejects wrong structures", law_rejection_results,
              Scope(law=OneOf("command-filtered", "integral", why="the wrong structures "
                              "are written for these laws"))),
        Check("SRWNN vs sympy and finite differences", srwnn_oracle_results,
              Scope(approximator=SRWNN)),
        Check("network dy_dA vs finite differences", network_oracle_results,
              Scope(approximator=USER_NETWORK)),
        Check("sampled update A_next = A + T A_dot", sampled_update_results),
        Check("region certificates", region_results, PAPER),
        Check("attribution of positive V3_dot terms", attribution_results, PAPER),
        Check("Theorem 1 verdict", verdict_results, PAPER),
        Check("modification rates = the typed operator", operator_results,
              Scope(law=EQ24,
                    modification=OneOf(*TYPED_OPERATORS, why="only these modifications have "
                                       "an operator typed as an oracle"))),
        Check("ultimate bound of the robust modification (issue 9)", ultimate_bound_checks,
              Scope(law=EQ24,
                    modification=NoneOf("none", why="the design adds no robust "
                                        "modification"), needs=(missing_argument,))),
        Check("V3 along trajectories (matched teacher, cases a and c)", matched_results,
              MATCHED, trajectory=True),
        Check("V3 within the boundary-layer bound (matched teacher, case b)",
              boundary_layer_results,
              Scope(law=EQ24, modification=PAPER_LAWS, gradient=TRUNCATED,
                    needs=(needs_teacher, needs_beta, needs_plain_inputs)), trajectory=True),
        Check("V3 trajectory checks reject a flipped adaptation sign", rejection_results,
              MATCHED, trajectory=True),
        Check("heading wrap across +-pi (the design on its own plant)", wrap_results,
              Scope(law=HEADING_LAW, needs=(wraps,)), trajectory=True),
        Check("V_n identity and bound (issue 18, the design itself)", sf_identity_results, SF),
        Check("V_n identity and bound at n = 2, 3, 4 (proof chain)", sf_order_sweep, SF),
        Check("V_n identity rejects wrong derivatives and laws", sf_rejection_results, SF),
        Check("V_n along trajectories (matched teacher, any order)", sf_trajectory_results,
              Scope(law=SF_LAW, needs=(needs_exact, needs_teacher_steps)), trajectory=True),
    ]


class CheckList(list):
    """The results of :func:`run_checks`; ``skipped`` holds ``(check, reason)`` pairs of the
    registry entries that do not apply to the design."""

    skipped: list[tuple[str, str]]

    def __init__(self, results: list[CheckResult] = (), skipped=()) -> None:
        super().__init__(results)
        self.skipped = list(skipped)


def crashed(check: Check, exc: Exception) -> CheckResult:
    """A check that raised is a failed check, with the error as its detail."""
    text = " ".join(str(exc).split()) or type(exc).__name__
    return CheckResult(f"{check.name} (raised)", False, None,
                       f"{type(exc).__name__}: {text[:300]}", source_of(check.run))


def run_checks(design: Design, *, quick: bool = False, trajectory: bool = True,
               checks: list[Check] | None = None) -> CheckList:
    """Run every check that applies to ``design``.

    Parameters
    ----------
    design : Design
        For the SRWNN the exact proofs also cover N_w in {1, 2} and both gradient modes
        whatever the design says.
    quick : bool
        Fewer oracle points, shallower certificates, shorter trajectories (same proofs).
    trajectory : bool
        Run the trajectory checks where they apply (``srwnn reproduce`` runs its own).
    checks : list of Check, optional
        The registry to run (:func:`registry` by default).

    Returns
    -------
    CheckList
        The results in registry order; ``.skipped`` lists what did not apply and why. A
        check that raises is reported as failed, never hidden.

    Raises
    ------
    ValueError
        If ``design`` is not a Design.
    """
    design = require_design(design)
    results: list[CheckResult] = []
    skipped: list[tuple[str, str]] = []
    for check in registry() if checks is None else checks:
        if check.trajectory and not trajectory:
            skipped.append((check.name, "not requested (trajectory=False)"))
            continue
        reason = check.scope.reason(design)
        if reason:
            skipped.append((check.name, reason))
            continue
        try:
            results += check.run(design, quick)
        except Exception as exc:  # a crash is a failure to report, not to swallow
            results.append(crashed(check, exc))
    return CheckList(results, skipped)


def all_passed(results: list[CheckResult]) -> bool:
    """Whether every check passed (and there was at least one)."""
    return bool(results) and all(r.passed for r in results)


__all__ = ["EQ24", "HEADING_LAW", "MATCHED", "OTHER_LAWS", "PAPER", "PAPER_LAWS", "SF",
           "SF_LAW", "SRWNN", "TRUNCATED", "USER_NETWORK", "Check", "CheckList", "NoneOf",
           "OneOf", "Scope", "all_passed", "crashed", "needs_beta", "needs_exact",
           "needs_plain_inputs", "needs_stated_terms", "needs_teacher",
           "needs_teacher_steps", "registry",
           "run_checks"]
