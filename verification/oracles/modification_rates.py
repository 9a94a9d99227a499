"""The rates the controller runs against the modification's operator typed here (an oracle).

For the projection (Lavretsky & Gibson's operator with its two branches) and the dead zone
(``kappa(E2) = min(max(|E2|/e0 - 1, 0), 1)``), the modified rates of
``controller_rates_function`` at random points (weights partly in the boundary layers, errors
across the dead zone) are compared with the operator applied, in NumPy, to the rates of the
same design without the modification: what the ultimate-bound lemmas are about is what runs.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from srwnn.symbolic.controller import controller_rates_function
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.modifications.projection import PROJECTION_D_MIN, PROJECTION_EPS
from srwnn.verification.result import CheckResult, source_of

#: The modifications with an operator typed here.
TYPED_OPERATORS = ("projection", "deadzone")


def typed_projection(theta: np.ndarray, y: np.ndarray, center: float, h: float
                     ) -> np.ndarray:
    """Lavretsky & Gibson's operator on the ball ``||theta - c|| <= h``, both branches."""
    u = theta - center
    f = ((1 + PROJECTION_EPS) * u @ u - h**2) / (PROJECTION_EPS * h**2)
    grad = 2 * (1 + PROJECTION_EPS) * u / (PROJECTION_EPS * h**2)
    if f > 0 and y @ grad > 0:
        return y - grad * (grad @ y) * f / (grad @ grad)
    return y


def _tracking_error(design: Design, x: np.ndarray, ref: np.ndarray) -> float:
    """E2 of eq. (14), with the heading error wrapped where the plant wraps it."""
    E1 = x[0] - ref[0]
    if design.plant.wrap_heading:
        E1 = math.atan2(math.sin(E1), math.cos(E1))
    return float(x[1] - (-design.params.k1 * E1 + ref[1]))


@functools.lru_cache(maxsize=16)
def rate_operator_check(design: Design, n: int = 30, seed: int = 0) -> CheckResult:
    """The graph's projection / dead-zone rates = the typed operator on the derived rates.

    At ``n`` random points the modified rates of ``controller_rates_function(design)`` are
    compared with the operator applied to those of the design without the modification.
    Cached per design object (the ultimate bound of the projection runs it as a step, and
    the registry as a check of its own).

    Raises
    ------
    ValueError
        For a modification without a typed operator (:data:`TYPED_OPERATORS`).
    """
    design = require_design(design)
    mod = design.modification
    if mod.name not in TYPED_OPERATORS:
        raise ValueError(f"modification must be one of {TYPED_OPERATORS} for the typed "
                         f"operator, got {mod.name!r}")
    f_mod = controller_rates_function(design)
    f_none = controller_rates_function(design.replace(modification="none"))
    names = f_mod.name_in()
    net = design.approximator
    n_A, n_mem = net.n_A, net.n_mem
    pos = list(net.positive)
    rest = [i for i in range(n_A) if i not in pos]
    rng = np.random.default_rng(seed)
    # a wrapping plant: headings across +-pi, where only the wrapped E2 is right
    psi = 4.0 if design.plant.wrap_heading else 1.0
    worst, active = 0.0, 0
    for _ in range(n):
        x, ref = np.array([rng.uniform(-psi, psi), rng.uniform(-1, 1)]), rng.uniform(-1, 1, 3)
        A = rng.normal(size=n_A)
        th = rng.uniform(-1, 1, 3)
        if mod.name == "projection":  # weights in the boundary layers, where it acts
            if rest:
                A[rest] *= (rng.uniform(0.9, 1.0) * mod.weight_bound
                            / max(np.linalg.norm(A[rest]), 1e-12))
            A[pos] = rng.choice([PROJECTION_D_MIN * 1.01, mod.weight_bound * 0.99,
                                 rng.uniform(PROJECTION_D_MIN, mod.weight_bound)], len(pos))
            th = rng.choice([-1, 1], 3) * rng.uniform(0.9, 1.0, 3) * mod.theta_u_max
        elif rng.random() < 0.7:  # E2 inside / across the dead zone
            x[1] += rng.uniform(-2.5, 2.5) * mod.deadzone - _tracking_error(design, x, ref)
        mem = rng.uniform(-0.5, 0.5, n_mem)
        extra = [rng.normal(size=(n_mem, n_A))] if "dmem_dA" in names else []
        if "aux" in names:  # the controller's own states (a kept rudder command)
            extra.append(rng.uniform(-0.5, 0.5, f_mod.nnz_in(names.index("aux"))))
        # measured extras (the (v, r) map's sway velocity) after [psi, r]
        xm = np.concatenate([x, rng.uniform(-1, 1, f_mod.nnz_in(0) - x.size)])
        got = [np.asarray(v).ravel() for v in f_mod(xm, ref, A, mem, th, *extra)[1:3]]
        yA, yt = (np.asarray(v).ravel() for v in f_none(xm, ref, A, mem, th, *extra)[1:3])
        if mod.name == "projection":
            wA = yA.copy()
            if rest:
                wA[rest] = typed_projection(A[rest], yA[rest], 0.0, mod.weight_bound)
            lo, hi = PROJECTION_D_MIN, mod.weight_bound
            for i in pos:
                wA[i] = typed_projection(A[i:i + 1], yA[i:i + 1], (lo + hi) / 2,
                                         (hi - lo) / 2)[0]
            wt = np.array([typed_projection(th[i:i + 1], yt[i:i + 1], 0.0,
                                            mod.theta_u_max)[0] for i in range(3)])
        else:
            E2 = _tracking_error(design, x, ref)
            kappa = min(max(abs(E2) / mod.deadzone - 1, 0), 1)
            wA, wt = kappa * yA, kappa * yt
        active += not np.allclose(np.concatenate([wA, wt]), np.concatenate([yA, yt]))
        scale = 1 + np.abs(np.concatenate([wA, wt])).max()
        worst = max(worst, float(np.abs(np.concatenate([got[0] - wA, got[1] - wt])).max())
                    / scale)
    ok = worst < 1e-9 and active > 0
    return CheckResult(
        name=f"{mod.name} rates = the typed operator", passed=bool(ok), figure=worst,
        detail=f"{n} random points ({active} where the {mod.name} acts), largest relative "
        f"difference {worst:.2g}"
        + ("" if ok else ": the graph does not run the operator the proof is about"),
        source=source_of(rate_operator_check), data={"points": n, "active": active})


def operator_results(design: Design, quick: bool) -> list[CheckResult]:
    """:func:`rate_operator_check` of the design (the registry's check)."""
    return [rate_operator_check(design)]


__all__ = ["TYPED_OPERATORS", "operator_results", "rate_operator_check", "typed_projection"]
