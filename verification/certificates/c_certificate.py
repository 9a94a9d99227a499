"""What a C package's manifest certifies of its design (``srwnn codegen`` writes it).

:func:`certificate` collects what srwnn verified of a design for its C: the rounding bound of
the step (:mod:`srwnn.verification.certificates.rounding`) and the error measured against
CasADi's VM, the results of ``run_checks(design, quick=True)``, the Theorem 1 verdict, the
robust modification's ultimate bound (:mod:`srwnn.verification.proofs.ultimate_bound`),
``design.describe()`` and the hash of the CasADi graphs the C came from. ``srwnn
check-package`` recomputes each with the same functions
(:mod:`srwnn.verification.certificates.package`).

Everything is computed on the design *as the manifest carries it*
(:func:`srwnn.numeric.codegen.spec.carried_design`: ``Design.deserialize(design.serialize())``,
the same graphs and fingerprint), so that ``check-package`` can reproduce every figure from the
manifest alone: the SRWNN's initial-weight draw is rebuilt from its options, a user network's
is Python code the manifest cannot hold, so the checks that need it (the matched teacher case)
are skipped, with that reason, in the certificate and its recheck alike.
"""

from __future__ import annotations

import json

from srwnn.numeric.codegen.input_range import INPUT_MAX
from srwnn.numeric.codegen.load import build_controller
from srwnn.numeric.codegen.package import graph_hash
from srwnn.numeric.codegen.spec import carried_design
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.scenarios.catalog import Scenario
from srwnn.verification.certificates.rounding import (
    OperatingBox,
    RoundingBoundError,
    measured_error,
    rounding_bound,
)
from srwnn.verification.checks import run_checks
from srwnn.verification.proofs.theorem1 import theorem1_verdict
from srwnn.verification.proofs.ultimate_bound import ultimate_bound, ultimate_bound_json

#: Points of the box the certificate's measured error uses.
N_MEASURE = 10_000
#: Results of :func:`checks_record` per design; the design is kept in the value so that the
#: ids in its key stay its own.
_CHECKS: dict[tuple, tuple[Design, dict[str, list]]] = {}


def jsonable(obj: object) -> object:
    """``obj`` JSON-normalised (tuples as lists, NumPy scalars as numbers), so that the
    manifest and a fresh computation compare equal."""
    return json.loads(json.dumps(obj, default=str))


def checks_record(design: Design) -> dict[str, list]:
    """``run_checks(design, quick=True)``: ``{"checks": [result dicts], "skipped": [[check,
    reason], ...]}`` (cached per design in this process)."""
    key = design.key()
    if key not in _CHECKS:
        results = run_checks(design, quick=True)
        if len(_CHECKS) >= 8:
            _CHECKS.pop(next(iter(_CHECKS)))
        _CHECKS[key] = (design, {"checks": [jsonable(r.to_dict()) for r in results],
                                 "skipped": jsonable(results.skipped)})
    return _CHECKS[key][1]


def design_checks(design: Design) -> list[dict]:
    """``run_checks(design, quick=True)`` as dicts (:func:`checks_record`'s ``checks``)."""
    return checks_record(design)["checks"]


def verdict(design: Design) -> object:
    """The Theorem 1 verdict of ``design``, JSON-normalised."""
    return jsonable(theorem1_verdict(design))


def robust_bound(design: Design) -> dict | None:
    """The robust modification's ultimate bound as ``srwnn derive --json`` gives it, or None.

    None for the paper's laws (no modification: Theorem 1's verdict covers them). A
    modification without a proved bound says so (``proved`` false, the reason in ``text``).
    """
    if require_design(design).modification.name == "none":
        return None
    return jsonable(ultimate_bound_json(ultimate_bound(design)))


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
        Not a Design, or ``input_max`` smaller than the operating box the error is measured
        on.
    """
    design = carried_design(require_design(design))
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
        "checks_skipped": checks_record(design)["skipped"] if checks else None,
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
