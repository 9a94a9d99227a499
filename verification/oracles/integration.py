"""The plant integration of one sample converges at the order of its scheme (RK4: 4).

Every rollout integrates the design's plant over a sample with the rudder held
(:func:`srwnn.numeric.simulate.rollout.rk4_hold`). A wrong stage of the scheme (``x + h k1``
for ``x + h/2 k1``) still converges, only slower, so no trajectory check sees it: the
trajectories stay plausible and the integrator-error estimates of the Lyapunov checks stay
small. This check measures the order on the design's own plant: over one period ``T`` from
states of the operating box (yaw rates away from 0, where ``r|r|`` drag is smooth), the
difference to a fine reference (256 substeps) at 2, 4 and 8 substeps; halving the step must
divide it by about 2^4. The figure is the median observed order; it passes at 3.5 or more.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from srwnn.numeric.simulate.rollout import rk4_hold
from srwnn.symbolic.design import Design, require_design
from srwnn.verification.result import CheckResult, source_of

#: Substeps compared, and the reference's.
SUBSTEPS = (2, 4, 8)
REFERENCE_SUBSTEPS = 256

#: Smallest median order that passes (RK4's is 4).
MIN_ORDER = 3.5

#: Differences below this (relative to the state) are rounding, not truncation error.
FLOOR = 1e-13


def integration_order_check(design: Design, quick: bool = False, seed: int = 0
                            ) -> CheckResult:
    """The observed order of the sample integration on the design's plant."""
    design = require_design(design)
    plant, T = design.plant, design.params.T
    rng = np.random.default_rng(seed)
    n = 8 if quick else 24
    X = np.repeat(np.asarray(plant.x0, dtype=float)[:, None], n, axis=1)
    if plant.heading_index is not None:
        i_psi, i_r = plant.heading_index
        X[i_psi] = rng.uniform(-math.pi, math.pi, n)
        X[i_r] = rng.choice([-1.0, 1.0], n) * rng.uniform(0.3, 1.0, n)
    limit = design.params.delta_max if math.isfinite(design.params.delta_max) else 0.5
    D = rng.uniform(-limit, limit, (1, n))
    x, d, t0 = ca.SX.sym("x", plant.n_states), ca.SX.sym("delta"), ca.SX.sym("t0")

    def flow(substeps: int) -> np.ndarray:
        f = ca.Function("hold", [x, d, t0], [rk4_hold(plant, x, d, t0, T, substeps, None)])
        return np.asarray(f.map(n)(X, D, np.zeros((1, n))), dtype=float)

    ref = flow(REFERENCE_SUBSTEPS)
    scale = 1 + np.max(np.abs(ref), axis=0)
    errors = [np.max(np.abs(flow(s) - ref), axis=0) / scale for s in SUBSTEPS]
    orders = []
    for e_coarse, e_fine in zip(errors[:-1], errors[1:], strict=True):
        ok = e_fine > FLOOR
        orders += list(np.log2(e_coarse[ok] / e_fine[ok]))
    finite = bool(np.all(np.isfinite(ref)) and all(np.all(np.isfinite(e)) for e in errors))
    order = float(np.median(orders)) if orders else math.nan
    exact = finite and not orders  # every difference at rounding: nothing to measure
    passed = exact or (finite and order >= MIN_ORDER)
    return CheckResult(
        name="plant integration of a sample converges at RK4's order",
        passed=passed, figure=None if exact else order,
        detail=(f"{n} states of the operating box over T = {T:g} s, {SUBSTEPS} substeps "
                f"against {REFERENCE_SUBSTEPS}: "
                + ("every difference at rounding level" if exact else
                   f"median observed order {order:.2f} (RK4: 4; must be >= {MIN_ORDER})"))
        + ("" if passed else ": the integration scheme is not what it claims"),
        source=source_of(integration_order_check),
        data={"largest_error": [float(np.max(e)) for e in errors], "points": n})


def integration_results(design: Design, quick: bool) -> list[CheckResult]:
    """:func:`integration_order_check` (the registry's check)."""
    return [integration_order_check(design, quick)]


__all__ = ["MIN_ORDER", "REFERENCE_SUBSTEPS", "SUBSTEPS", "integration_order_check",
           "integration_results"]
