"""The plant's physics, as ``srwnn verify`` checks it for the library's REMUS models.

The proofs are about the nominal model and the trajectory checks mostly run the matched
plant, so a wrong *actual* plant (a drag term ``v|v|`` written ``v^2``, which pushes the
vehicle instead of braking it) passed every check of ``srwnn verify``; only the plant tests
saw it (the mutation run, docs/verification.md). These checks apply where a physics
reference exists (``plant.kind``):

- ``remus-yaw``: the unforced yaw model dissipates, ``r r_dot <= 0`` with the rudder
  amidships, on the design's own plant graph over ``|r| <= 2`` rad/s (eq. 3: ``r_dot = F(r)``
  with ``F`` a damping);
- ``sway-yaw`` and ``remus-6dof``: the unforced model does not gain energy
  (:func:`srwnn.verification.plants.checks.energy_check`, at the plant's coefficients), and
  the sway-yaw linearisation has the reference's eigenvalues (Prestero's coefficients only,
  at cruise speed).
"""

from __future__ import annotations

import numpy as np

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.plants.sway_yaw import U0
from srwnn.verification.plants.checks import ENERGY_TOL, eigenvalue_check, energy_check
from srwnn.verification.result import CheckResult, source_of

#: Plant kinds with a physics reference.
PHYSICS_KINDS = ("remus-yaw", "sway-yaw", "remus-6dof")


def yaw_dissipation_check(design: Design, n: int = 2001) -> CheckResult:
    """``r r_dot(x, delta = 0) <= 0`` for ``|r| <= 2`` rad/s on the design's plant graph."""
    design = require_design(design)
    plant = design.plant
    X = np.zeros((plant.n_states, n))
    i_psi, i_r = plant.heading_index
    X[i_psi] = np.linspace(-np.pi, np.pi, n)
    X[i_r] = np.linspace(-2.0, 2.0, n)
    rates = np.asarray(plant.rhs.map(n)(X, np.zeros((1, n)), np.zeros((1, n))), dtype=float)
    power = X[i_r] * rates[i_r]
    worst = int(np.argmax(power)) if np.all(np.isfinite(power)) else int(
        np.argmax(~np.isfinite(power)))
    value = float(power[worst])
    passed = bool(np.all(np.isfinite(power)) and value <= ENERGY_TOL)
    return CheckResult(
        name="yaw model dissipates with the rudder amidships (eq. 3)", passed=passed,
        figure=value,
        detail=f"largest r r_dot {value:.3g} at r = {X[i_r, worst]:.3g} rad/s over {n} points "
        f"with |r| <= 2 (must be <= {ENERGY_TOL:g})"
        + ("" if passed else ": the unforced yaw model gains energy"),
        source=source_of(yaw_dissipation_check), data={"worst_r": float(X[i_r, worst])})


def energy_result(plant_name: str, coefficients: dict | None, quick: bool) -> CheckResult:
    """:func:`energy_check` as a CheckResult."""
    e = energy_check(plant_name, coefficients, n_samples=5000 if quick else 20000)
    return CheckResult(
        name=f"unforced {plant_name} model does not gain energy", passed=e.passed,
        figure=e.max_rate,
        detail=f"largest dE/dt {e.max_rate:.3g} W at {e.n_samples} states (must be <= "
        f"{e.tol:g})" + ("" if e.passed else f": it gains energy at {e.worst_state}"),
        source=source_of(energy_check), data={"worst_state": list(e.worst_state)})


def plant_physics_results(design: Design, quick: bool) -> list[CheckResult]:
    """The physics checks of the design's plant (the registry's check)."""
    design = require_design(design)
    plant = design.plant
    coefficients = plant.options.get("coefficients")
    if plant.kind == "remus-yaw":
        return [yaw_dissipation_check(design)]
    if plant.kind == "sway-yaw":
        out = [energy_result("sway-yaw", coefficients, quick)]
        if coefficients is None and plant.options.get("u0") == U0:
            eig = eigenvalue_check(U0)
            out.append(CheckResult(
                name="sway-yaw linearisation = Prestero's (reference eigenvalues)",
                passed=eig.passed, figure=eig.max_eigenvalue_error,
                detail=f"eigenvalues {eig.eigenvalues} against {eig.reference_eigenvalues}, "
                f"largest matrix difference {eig.max_matrix_error:.2g}",
                source=source_of(eigenvalue_check)))
        return out
    if plant.kind == "remus-6dof":
        return [energy_result("6dof", coefficients, quick)]
    raise ValueError(f"plant kind must be one of {PHYSICS_KINDS}, got {plant.kind!r}")


__all__ = ["PHYSICS_KINDS", "energy_result", "plant_physics_results",
           "yaw_dissipation_check"]
