"""The trajectory checks of a design as the registry runs them: cases (a), (b) and (c).

(a) :func:`srwnn.verification.trajectory.lyapunov.check_continuous_decrease`, (b)
:func:`srwnn.verification.trajectory.lyapunov.check_boundary_layer_bound` and (c)
:func:`srwnn.verification.trajectory.sampled.check_sampling_remainder`, all on the design's
matched case; ``quick`` shortens the continuous runs to 5 s (20 s otherwise).
"""

from __future__ import annotations

from srwnn.symbolic.design import Design, require_design
from srwnn.verification.result import CheckResult
from srwnn.verification.trajectory.lyapunov import (
    check_boundary_layer_bound,
    check_continuous_decrease,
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


__all__ = ["boundary_layer_results", "matched_results", "run_trajectory_checks"]
