"""Every check of a design, one result type, one registry that decides what applies.

Each check returns :class:`CheckResult` ``(name, passed, figure, detail, source)``: ``figure``
is the headline number (a count of A_tilde terms left, a largest error, a certified
fraction) or ``None``, ``detail`` the sentence a person reads, ``source`` the
``module:function`` that ran. :data:`REGISTRY` lists the checks with the rule that says
whether one applies to a design: the exact proofs, derived laws, bound proofs, interval
certificates, the sampled-update check and the matched-teacher trajectory checks (the
design's nominal model plus its own network with weights A* as the plant; truncated
gradient) apply to every design; the sympy SRWNN oracles and the N_w / gradient-mode sweeps
to the paper's SRWNN only; a user's network gets its own-gradient checks instead (eq. 25
with its ``dy_dA``, and finite differences of its ``y``). What does not apply
is listed in :attr:`CheckList.skipped`, never run as a check that cannot fail.
``srwnn verify`` prints the list; ``srwnn reproduce`` puts it in its report.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from srwnn.symbolic.design import Design, as_design
from srwnn.symbolic.params import ControllerParams

#: The module path results name as their ``source``.
_HERE = "srwnn.verification"


@dataclass(frozen=True)
class CheckResult:
    """One verification's outcome.

    Attributes
    ----------
    name : str
        What was checked.
    passed : bool
    figure : float or None
        The headline number (``None`` when the check has none); never NaN in JSON.
    detail : str
        One or two sentences: the claim, what was found, the figure in words.
    source : str
        ``module:function`` that ran the check.
    """

    name: str
    passed: bool
    figure: float | None
    detail: str
    source: str

    def __post_init__(self) -> None:
        fig = self.figure
        if fig is not None:
            if isinstance(fig, bool) or not isinstance(fig, (int, float)):
                raise ValueError(f"figure must be a number or None, got {fig!r}")
            object.__setattr__(self, "figure", float(fig))
        object.__setattr__(self, "passed", bool(self.passed))

    def to_dict(self) -> dict[str, object]:
        """``{"name", "passed", "figure", "detail", "source"}``, strict JSON (NaN -> null)."""
        fig = self.figure
        return {"name": self.name, "passed": self.passed,
                "figure": fig if fig is None or math.isfinite(fig) else None,
                "detail": self.detail, "source": self.source}

    def figure_text(self) -> str:
        """The figure for a table: ``4.2e-13``, ``3``, or an em dash for ``None``."""
        fig = self.figure
        if fig is None or not math.isfinite(fig):
            return "—"
        return f"{fig:.0f}" if fig.is_integer() and abs(fig) < 1e6 else f"{fig:.3g}"


class CheckList(list):
    """The results of :func:`run_checks`; ``skipped`` holds ``(check, reason)`` pairs of the
    registry entries that do not apply to the design."""

    skipped: list[tuple[str, str]]

    def __init__(self, results: list[CheckResult] = (), skipped=()) -> None:
        super().__init__(results)
        self.skipped = list(skipped)


@dataclass(frozen=True)
class Check:
    """A registry entry: a group of checks and when it applies.

    Attributes
    ----------
    name : str
    applies : callable
        ``design -> bool``.
    run : callable
        ``(design, quick) -> list of CheckResult``.
    unless : str
        Why it is skipped when it does not apply.
    trajectory : bool
        Whether it runs along trajectories (``run_checks(trajectory=False)`` leaves it out).
    """

    name: str
    applies: Callable[[Design], bool]
    run: Callable[[Design, bool], list[CheckResult]]
    unless: str = ""
    trajectory: bool = False


def on_paper_plant(design: Design) -> bool:
    """The paper's SRWNN on the REMUS yaw plant of ``params.plant_split``."""
    from srwnn.verification.trajectory.matched import on_paper_plant as on_paper

    return on_paper(design)


def _any(design: Design) -> bool:
    return True


def _user_network(design: Design) -> bool:
    return not design.is_srwnn


def _matched(design: Design) -> bool:
    """The matched teacher case of :mod:`srwnn.verification.trajectory.lyapunov` can be built: the
    truncated gradient (no memory sensitivity carried), and teacher weights A* (the paper's
    SRWNN teacher, or a draw of the network's ``init``)."""
    from srwnn.symbolic.design import is_recurrent

    return not is_recurrent(design) and (on_paper_plant(design)
                                         or design.network.init is not None)


def _registry() -> list[Check]:
    from srwnn.verification import design_checks as dc

    srwnn_only = "the SRWNN of eqs. (6)-(9) only; this design has its own network"
    teacher = ("needs the matched teacher case: the truncated gradient and a network with "
               "an initial-weight draw (init) for the teacher weights A*")
    return [
        Check("A_tilde cancellation (design's laws)", _any, dc.cancellation_results),
        Check("A_tilde cancellation, N_w in {1, 2} x both gradient modes", on_paper_plant,
              dc.cancellation_sweep, srwnn_only),
        Check("eq. (25) with the network's own dy_dA", _user_network, dc.own_gradient_results,
              "the SRWNN's gradient is CasADi's own (covered by the oracles)"),
        Check("cancellation check rejects wrong designs", _any, dc.rejection_result),
        Check("V3_dot bound and Theorem 1", _any, dc.bound_results),
        Check("derived laws = eq. (25)-(26)", _any, dc.derived_law_results),
        Check("SRWNN vs sympy and finite differences", on_paper_plant, dc.srwnn_oracles,
              srwnn_only),
        Check("network dy_dA vs finite differences", _user_network, dc.network_oracle,
              "the SRWNN has its own oracles"),
        Check("sampled update A_next = A + T A_dot", _any, dc.sampled_update_results),
        Check("region certificates", _any, dc.certificate_results),
        Check("attribution of positive V3_dot terms", _any, dc.attribution_result),
        Check("Theorem 1 verdict", _any, dc.verdict_result),
        Check("ultimate bound of the robust modification (issue 9)",
              lambda d: d.params.modification != "none", _ultimate_bound_results,
              "the design adds no robust modification (modification = none)"),
        Check("V3 along trajectories (matched teacher, cases a and c)", _matched,
              dc.trajectory_results, teacher, trajectory=True),
        Check("V3 within the boundary-layer bound (matched teacher, case b)",
              lambda d: _matched(d) and d.params.beta > 0, dc.boundary_layer_result,
              "needs beta > 0 and " + teacher.removeprefix("needs "), trajectory=True),
    ]


def _ultimate_bound_results(design: Design, quick: bool) -> list[CheckResult]:
    """The proof steps and verdict of :mod:`srwnn.verification.proofs.ultimate_bound`."""
    from srwnn.verification.proofs.ultimate_bound import ultimate_bound_checks

    return [CheckResult(c.name, bool(c.passed), c.figure, c.detail,
                        "srwnn.verification.proofs.ultimate_bound.ultimate_bound_checks")
            for c in ultimate_bound_checks(design, quick=quick)]


def registry() -> list[Check]:
    """The check registry, in run order."""
    return _registry()


def _crashed(check: Check, exc: Exception) -> CheckResult:
    """A check that raised is a failed check, with the error as its detail."""
    text = " ".join(str(exc).split()) or type(exc).__name__
    return CheckResult(f"{check.name} (raised)", False, None,
                       f"{type(exc).__name__}: {text[:300]}", f"{_HERE}.checks:run_checks")


def run_checks(
    design: Design | ControllerParams | None = None, *, quick: bool = False,
    trajectory: bool = True,
) -> CheckList:
    """Run every check that applies to ``design``.

    Parameters
    ----------
    design : Design or ControllerParams, optional
        The paper's design by default; a bare ControllerParams is the paper's design with
        those params. For the SRWNN the exact proofs also cover N_w in {1, 2} and both
        gradient modes whatever the design says.
    quick : bool
        Fewer oracle points, shallower certificates, shorter trajectories (same proofs).
    trajectory : bool
        Run the trajectory checks where they apply (``srwnn reproduce`` runs its own).

    Returns
    -------
    CheckList
        The results in registry order; ``.skipped`` lists what did not apply and why. A
        check that raises is reported as failed, never hidden.
    """
    if design is not None and not isinstance(design, (Design, ControllerParams)):
        raise ValueError(f"design must be a Design or ControllerParams, got {design!r}")
    design = as_design(design)
    results: list[CheckResult] = []
    skipped: list[tuple[str, str]] = []
    for check in registry():
        if check.trajectory and not trajectory:
            skipped.append((check.name, "not requested (trajectory=False)"))
            continue
        if not check.applies(design):
            skipped.append((check.name, check.unless))
            continue
        try:
            results += check.run(design, quick)
        except Exception as exc:  # a crash is a failure to report, not to swallow
            results.append(_crashed(check, exc))
    return CheckList(results, skipped)


def all_passed(results: list[CheckResult]) -> bool:
    """Whether every check passed (and there was at least one)."""
    return bool(results) and all(r.passed for r in results)


def derived_law_check(params: Design | ControllerParams) -> CheckResult:
    """Prove that the laws derived from V3 alone equal eq. (25)-(26) (see design_checks)."""
    from srwnn.verification.design_checks import derived_law_check as check

    return check(params)


__all__ = ["Check", "CheckList", "CheckResult", "all_passed", "derived_law_check",
           "registry", "run_checks"]
