"""The registry of checks: what applies to a design, declared in terms of its parts.

Each :class:`Check` names a group of checks, the function that runs it (``(design, quick) ->
list of CheckResult``; the functions live next to their concepts in ``proofs/``,
``certificates/``, ``oracles/`` and ``trajectory/``) and its :class:`Scope`: the plant kinds,
approximator families, modifications and gradient modes it applies to, and any further need
(beta > 0, an initial-weight draw for the teacher, an ultimate-bound argument). A check that
does not apply is listed in :attr:`CheckList.skipped` with the stated reason, never run as a
check that cannot fail. The one result type is :class:`srwnn.verification.result.CheckResult`.

The paper's checks (the plain A_tilde cancellation, Theorem 1, the attribution, the region
certificates of Theorem 1's bound, the matched-case trajectory checks) are about the laws of
eqs. (25)-(26): their scope is ``modification == "none"`` until the cancellation is
generalised to "the modification's stated terms" (issue 15 item 3). ``srwnn verify`` prints
the list; ``srwnn reproduce`` puts it in its report.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from srwnn.symbolic.design import Design, require_design
from srwnn.verification.certificates.region import region_results
from srwnn.verification.oracles.gradient import network_oracle_results, srwnn_oracle_results
from srwnn.verification.oracles.modification_rates import TYPED_OPERATORS, operator_results
from srwnn.verification.oracles.sampled_update import sampled_update_results
from srwnn.verification.proofs.attribution import attribution_results
from srwnn.verification.proofs.bound_forms import missing_argument
from srwnn.verification.proofs.cancellation import (
    cancellation_results,
    cancellation_sweep,
    own_gradient_results,
    rejection_results,
)
from srwnn.verification.proofs.derived_laws import derived_law_results
from srwnn.verification.proofs.law_structures import (
    law_rejection_results,
    law_structure_results,
)
from srwnn.verification.proofs.theorem1 import bound_results, verdict_results
from srwnn.verification.proofs.ultimate_bound import ultimate_bound_checks
from srwnn.verification.result import CheckResult, source_of
from srwnn.verification.trajectory.cases import boundary_layer_results, matched_results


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
    plant : OneOf or NoneOf, optional
        On ``design.plant.kind`` (``None``: any).
    approximator : OneOf or NoneOf, optional
        On ``design.approximator.family``.
    modification : OneOf or NoneOf, optional
        On ``design.modification.name``.
    gradient : OneOf or NoneOf, optional
        On ``design.approximator.gradient``.
    law : OneOf or NoneOf, optional
        On ``design.law.name`` (the law structure).
    needs : tuple of Need
        Further needs, each ``design -> reason`` (``""`` when met).

    A design out of scope is told which part is out and why (the match's ``why``).
    """

    plant: OneOf | NoneOf | None = None
    approximator: OneOf | NoneOf | None = None
    modification: OneOf | NoneOf | None = None
    gradient: OneOf | NoneOf | None = None
    needs: tuple[Need, ...] = ()
    law: OneOf | NoneOf | None = None

    def reason(self, design: Design) -> str:
        """``""`` if the check applies to ``design``, else why it does not."""
        parts = (("plant kind", self.plant, design.plant.kind),
                 ("approximator family", self.approximator, design.approximator.family),
                 ("modification", self.modification, design.modification.name),
                 ("gradient mode", self.gradient, design.approximator.gradient),
                 ("law", self.law, design.law.name))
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


def needs_plain_inputs(design: Design) -> str:
    """The matched teacher is a network of the plant's ``[psi, r]``: an input map that reads
    more (the previous command, a measured sway velocity) has none."""
    extra = design.approximator.measures
    return ("" if not extra else "needs a network of [psi, r] for the matched teacher; the "
            f"input map also reads {', '.join(extra)}")


#: The paper's checks are about the laws of eqs. (25)-(26).
PAPER_LAWS = OneOf("none", why="the paper's A_tilde cancellation and Theorem 1 are about the "
                   "laws of eqs. (25)-(26); a robust modification adds its stated term by "
                   "design (its own result is the ultimate bound)")
SRWNN = OneOf("srwnn", why="the SRWNN of eqs. (6)-(9) only; this design has its own network")
USER_NETWORK = NoneOf("srwnn", why="the SRWNN has its own oracles, and its law's gradient is "
                      "CasADi's own")
TRUNCATED = OneOf("truncated", why="the matched case carries no memory sensitivity")
EQ24 = OneOf("backstepping", why="the paper's checks are about eq. (24) and its errors E1, "
             "E2; another law structure has its own proof (V3_dot of the law)")
OTHER_LAWS = NoneOf("backstepping", why="eq. (24) has the paper's own proofs")
PAPER = Scope(modification=PAPER_LAWS, law=EQ24)
MATCHED = Scope(modification=PAPER_LAWS, gradient=TRUNCATED,
                needs=(needs_teacher, needs_plain_inputs), law=EQ24)


def registry() -> list[Check]:
    """The check registry, in run order."""
    return [
        Check("A_tilde cancellation (design's laws)", cancellation_results, PAPER),
        Check("A_tilde cancellation, N_w in {1, 2} x both gradient modes", cancellation_sweep,
              Scope(approximator=SRWNN, modification=PAPER_LAWS, law=EQ24)),
        Check("eq. (25) with the network's own dy_dA", own_gradient_results,
              Scope(approximator=USER_NETWORK, law=EQ24)),
        Check("cancellation check rejects wrong designs", rejection_results, PAPER),
        Check("V3_dot bound and Theorem 1", bound_results, PAPER),
        Check("derived laws = eq. (25)-(26)", derived_law_results, Scope(law=EQ24)),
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
              Scope(modification=OneOf(*TYPED_OPERATORS, why="only these modifications have "
                                       "an operator typed as an oracle"), law=EQ24)),
        Check("ultimate bound of the robust modification (issue 9)", ultimate_bound_checks,
              Scope(modification=NoneOf("none", why="the design adds no robust "
                                        "modification"), needs=(missing_argument,),
                    law=EQ24)),
        Check("V3 along trajectories (matched teacher, cases a and c)", matched_results,
              MATCHED, trajectory=True),
        Check("V3 within the boundary-layer bound (matched teacher, case b)",
              boundary_layer_results,
              Scope(modification=PAPER_LAWS, gradient=TRUNCATED,
                    needs=(needs_teacher, needs_beta, needs_plain_inputs), law=EQ24),
              trajectory=True),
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


__all__ = ["EQ24", "MATCHED", "OTHER_LAWS", "PAPER", "PAPER_LAWS", "SRWNN", "TRUNCATED",
           "USER_NETWORK", "Check", "CheckList", "NoneOf", "OneOf", "Scope", "all_passed",
           "crashed", "needs_beta", "needs_plain_inputs", "needs_teacher", "registry",
           "run_checks"]
