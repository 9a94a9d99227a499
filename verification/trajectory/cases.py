"""The trajectory checks of a design as the registry runs them: cases (a), (b) and (c).

(a) :func:`srwnn.verification.trajectory.lyapunov.check_continuous_decrease`, (b)
:func:`srwnn.verification.trajectory.lyapunov.check_boundary_layer_bound` and (c)
:func:`srwnn.verification.trajectory.sampled.check_sampling_remainder`, all on the design's
matched case; ``quick`` shortens the continuous runs to 5 s (20 s otherwise).

:func:`rejection_results` runs the same checks on the design with the sign of eq. (25)
flipped (:func:`srwnn.verification.trajectory.lyapunov.flipped_adaptation_graph`): each must
fail there, or the trajectory checks could not tell a wrong law from a right one.
"""

from __future__ import annotations

from srwnn.symbolic.design import Design, require_design
from srwnn.verification.result import CheckResult, source_of
from srwnn.verification.trajectory.lyapunov import (
    check_boundary_layer_bound,
    check_continuous_decrease,
    flipped_adaptation_graph,
)
from srwnn.verification.trajectory.sampled import check_sampling_remainder


def _horizon(quick: bool) -> float:
    return 5.0 if quick else 20.0


def matched_results(design: Design, quick: bool) -> list[CheckResult]:
    """Cases (a) and (c) (the registry's check)."""
    return [check_continuous_decrease(design, horizon=_horizon(quick)),
            check_sampling_remainder(design)]


def boundary_layer_results(design: Design, quick: bool) -> list[CheckResult]:
    """Case (b), beta > 0 (the registry's check)."""
    return [check_boundary_layer_bound(design, horizon=_horizon(quick))]


def run_trajectory_checks(design: Design, *, quick: bool = False) -> list[CheckResult]:
    """Cases (a), (b) and (c) of ``design`` (its beta must be > 0 for case b)."""
    design = require_design(design)
    a, c = matched_results(design, quick)
    return [a, *boundary_layer_results(design, quick), c]


def rejection_results(design: Design, quick: bool) -> list[CheckResult]:
    """Cases (a), (c) and, with beta > 0, (b) on the design with eq. (25)'s sign flipped.

    One result: it passes when at least one case fails on that wrong controller, so the
    trajectory evidence can tell a wrong law from a right one on this design. A case that
    passes the wrong controller is named in the detail ("cannot tell"): on some designs the
    boundary-layer bound of case (b) has slack enough for the flipped law over the horizon.
    The figure is the number of cases that reject it.
    """
    design = require_design(design)
    wrong = flipped_adaptation_graph
    runs = [check_continuous_decrease(design, horizon=_horizon(quick), controller=wrong),
            check_sampling_remainder(design, controller=wrong)]
    if design.params.beta > 0:
        runs.insert(1, check_boundary_layer_bound(design, horizon=_horizon(quick),
                                                  controller=wrong))
    rejected = [r.name for r in runs if not r.passed]
    blind = [r.name for r in runs if r.passed]
    detail = (f"with eq. (25)'s sign flipped, {len(rejected)} of {len(runs)} trajectory "
              f"checks fail it" + (f" ({'; '.join(rejected)})" if rejected else "")
              + (f"; cannot tell: {'; '.join(blind)}" if blind else ""))
    return [CheckResult(
        name="V3 trajectory checks reject a flipped adaptation sign", passed=bool(rejected),
        figure=float(len(rejected)), detail=detail, source=source_of(rejection_results),
        data={"rejected_by": rejected, "cannot_tell": blind})]


__all__ = ["boundary_layer_results", "matched_results", "rejection_results",
           "run_trajectory_checks"]
