"""Boundedness over a long horizon: the check every tuned design passes before it is written."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from srwnn.numeric.codegen.load import build_controller
from srwnn.numeric.simulate.run import initial_state
from srwnn.numeric.state import state_layout
from srwnn.symbolic.design import Design
from srwnn.symbolic.scenarios.catalog import Scenario


def long_horizon_check(design: Design, scenario: Scenario, horizon: float = 600.0,
                       seed: int = 0, tolerance: float = 0.05,
                       bound_theta_u: bool = False) -> dict[str, object]:
    """Boundedness over a long horizon: no divergence, network weights not growing.

    The compiled rollout of ``scenario`` stretched to ``horizon`` s passes when it stays
    finite and ``max |A_hat|`` over the second half exceeds that of the first half by at
    most ``tolerance`` (relative). The error-bound estimate ``theta_u_hat`` is measured the
    same way; it joins the verdict only with ``bound_theta_u`` (a robust modification): the
    paper's eq. (26) is monotone (``theta_u_hat_dot >= 0``, proved in
    :mod:`srwnn.verification.proofs.attribution`), so under any persistent error it grows about
    linearly whatever the gains, which no search over them can cure.

    Returns
    -------
    dict
        ``passed``, ``detail`` and the figures.
    """
    sc = dataclasses.replace(scenario, horizon=float(horizon))
    n = sc.n_samples(design.params.T)
    ctrl = build_controller(design, sc)
    z0 = initial_state(design, sc, seed)[0]
    batch = ctrl.rollout_batch(z0[None, :], np.arange(n) * design.params.T, full=True,
                               threads=1)
    sl = state_layout(design).slices
    Z = batch.Z[0]
    out: dict[str, object] = {"horizon_s": float(horizon), "seed": seed,
                              "tolerance": tolerance, "bound_theta_u": bound_theta_u}
    if int(batch.n_finite[0]) < n or not np.all(np.abs(Z) < 1e8):
        out.update(passed=False, detail=f"diverged after {int(batch.n_finite[0])} of {n} "
                   "samples")
        return out
    half = n // 2
    growth = {}
    for key in ("A", "theta_u"):
        first = float(np.max(np.abs(Z[sl[key], :half])))
        second = float(np.max(np.abs(Z[sl[key], half:])))
        growth[key] = second / first - 1.0 if first > 0 else (0.0 if second == 0 else math.inf)
        out[f"max_abs_{key}_first_half"] = first
        out[f"max_abs_{key}_second_half"] = second
        out[f"growth_{key}"] = growth[key]
    judged = ("A", "theta_u") if bound_theta_u else ("A",)
    ok = all(growth[k] <= tolerance for k in judged)
    out["passed"] = bool(ok)
    detail = (f"finite over {horizon:g} s; max |A_hat| grew {100 * growth['A']:.2g} % from "
              f"the first half to the second (limit {100 * tolerance:g} %)")
    detail += (f"; theta_u_hat grew {100 * growth['theta_u']:.3g} %"
               + ("" if bound_theta_u else " (eq. 26 has no leakage: reported, not judged)"))
    out["detail"] = detail if ok else "NOT bounded: " + detail
    return out


__all__ = ["long_horizon_check"]
