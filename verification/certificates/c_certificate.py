"""What a C package's manifest certifies of its design (``srwnn codegen`` writes it).

:func:`certificate` collects what srwnn verified of a design for its C: the rounding bound of
the step (:mod:`srwnn.verification.certificates.rounding`) and the error measured against
CasADi's VM, the results of ``run_checks(design, quick=True)``, the Theorem 1 verdict, the
robust modification's ultimate bound (:mod:`srwnn.verification.proofs.ultimate_bound`),
``design.describe()`` and the hash of the CasADi graphs the C came from. ``srwnn
check-package`` recomputes each with the same functions
(:mod:`srwnn.verification.certificates.package`).
"""

from __future__ import annotations

import json

from srwnn.numeric.codegen.load import build_controller
from srwnn.numeric.codegen.package import graph_hash
from srwnn.numeric.codegen.sources import INPUT_MAX
from srwnn.numeric.diagnostics import is_remus_plant
from srwnn.symbolic.design import Design
from srwnn.symbolic.scenarios.catalog import Scenario
from srwnn.verification.certificates.rounding import (
    OperatingBox,
    RoundingBoundError,
    measured_error,
    rounding_bound,
)

#: Points of the box the certificate's measured error uses.
N_MEASURE = 10_000
_CHECKS: dict[tuple, list[dict]] = {}


def jsonable(obj: object) -> object:
    # describe() and verdicts may hold tuples or numpy scalars; JSON-normalise them once so
    # the manifest and a fresh computation compare equal.
    return json.loads(json.dumps(obj, default=str))


def design_checks(design: Design) -> list[dict]:
    """``run_checks(design, quick=True)`` as dicts (cached per design in this process)."""
    from srwnn.verification.checks import run_checks

    key = design.key()
    if key not in _CHECKS:
        _CHECKS[key] = [jsonable(r.to_dict()) for r in run_checks(design, quick=True)]
    return _CHECKS[key]


def verdict(design: Design) -> object:
    from srwnn.verification.proofs.theorem1 import theorem1_verdict

    return jsonable(theorem1_verdict(design))


def robust_bound(design: Design) -> dict | None:
    """The robust modification's ultimate bound as ``srwnn derive --json`` gives it, or None.

    None for the paper's laws (no modification: Theorem 1's verdict covers them). The proof
    module (:mod:`srwnn.verification.proofs.ultimate_bound`) is about the SRWNN on the REMUS
    yaw plant; for another design the entry says that nothing was proved.
    """
    mod = design.params.modification
    if mod == "none":
        return None
    if not (getattr(design, "is_srwnn", True) and is_remus_plant(design)):
        return {"modification": mod, "proved": False,
                "text": "not derived: the ultimate-bound proof covers the SRWNN on the REMUS "
                        "yaw plant only"}
    from srwnn.verification.proofs.ultimate_bound import ultimate_bound, ultimate_bound_json

    res = ultimate_bound(design.params, wavelets=(design.params.n_wavelets,))
    return jsonable(ultimate_bound_json(res))


def certificate(design: Design, precision: str = "double", scenario: Scenario | None = None,
                *, n_measure: int = N_MEASURE, checks: bool = True,
                input_max: float = INPUT_MAX) -> dict[str, object]:
    """Everything the manifest records of the design's verification.

    Parameters
    ----------
    design : Design
    precision : {"double", "single"}
    scenario : Scenario, optional
    n_measure : int
        Box points of the measured error.
    checks : bool
        Run ``run_checks`` (about 20 s); without, the certificate says so (``None``) and
        ``srwnn check-package`` fails on it.
    input_max : float
        The package's input range; the error is measured on a C built with it.

    Raises
    ------
    ValueError
        ``input_max`` smaller than the operating box the error is measured on.
    """
    box = max(OperatingBox().__dict__.values())
    if not input_max >= box:
        raise ValueError(f"input_max must be at least the operating box's largest entry "
                         f"({box:g}) for the certificate, got {input_max!r}")
    ctrl = build_controller(design, precision=precision, input_max=input_max)
    meas = measured_error(design, precision, n_measure, ctrl=ctrl)
    rounding, holds = rounding_record(design, precision, meas)
    return {
        "design": jsonable(design.describe()),
        "graph_sha256": graph_hash(design, scenario),
        "precision": precision,
        "rounding": rounding,
        "measured_error": meas, "measured_n": n_measure,
        "bound_holds": holds,
        "checks": design_checks(design) if checks else None,
        "theorem1": verdict(design),
        "ultimate_bound": robust_bound(design),
    }


def rounding_record(design: Design, precision: str, meas: dict) -> tuple[dict, bool | None]:
    """The rounding bound's record and whether the measured error is within it.

    ``({"not_derived": reason}, None)`` for a step with an op the analysis has no rule for
    (the heading wrap's ``atan2`` of the sway-yaw and 6-DOF plants).
    """
    try:
        bound = rounding_bound(design, precision)
        vm = rounding_bound(design, "double").outputs if precision == "single" else None
    except RoundingBoundError as exc:
        return {"not_derived": str(exc)}, None
    return bound.to_dict(), bound_holds(bound.outputs, meas, vm)


def bound_holds(bound: dict, meas: dict, vm_bound: dict | None) -> bool:
    # measured = |C - VM| <= |C - exact| + |VM - exact|: the VM's own (double) bound is added.
    for k, b in bound.items():
        extra = vm_bound[k] if vm_bound else [0.0] * len(b)
        if any(m > x + y for m, x, y in zip(meas.get(k, []), b, extra, strict=False)):
            return False
    return set(bound) == set(meas)
