"""The sampled controller step against one Euler step of its continuous rates (an oracle).

``controller_step_function`` of a design with period ``T`` must give ``A_next = A + T A_dot``,
``theta_u_next = theta_u + T theta_u_dot`` and the same ``delta`` and ``mem_next`` as
``controller_rates_function``: the discrete controller is the Euler discretisation of the
laws the proofs are about, at every period, not only at the default 0.1 s.
"""

from __future__ import annotations

import numpy as np

from srwnn.symbolic.controller import controller_rates_function, controller_step_function
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.signals import aux_names
from srwnn.verification.result import CheckResult, source_of

#: Sampling periods at which the sampled update is checked (the default T is 0.1 s).
UPDATE_PERIODS = (0.05, 0.2)


def controller_points(design: Design, n: int, seed: int = 3) -> list[list[np.ndarray]]:
    """Random controller inputs ``(x, ref, A, mem, theta_u[, dmem_dA][, aux])`` of ``design``.

    The weights come from the network's own draw (``init``), or uniform in [-1, 1]; the
    measured vector has the design's size, the controller's own states (a law structure's,
    the previous command) are uniform in [-0.2, 0.2].
    """
    design = require_design(design)
    net, law = design.approximator, design.law
    rng = np.random.default_rng(seed)
    n_aux = len(aux_names(design))
    out = []
    for _ in range(n):
        A = net.draw(rng) if net.init is not None else rng.uniform(-1, 1, net.n_A)
        pt = [rng.uniform(-1, 1, law.n_measured(design)), rng.uniform(-1, 1, law.n_ref(design)),
              A, rng.uniform(-0.5, 0.5, net.n_mem),
              np.abs(rng.uniform(0, 0.5, law.n_theta(design)))]
        if net.recurrent:
            pt.append(rng.normal(size=(net.n_mem, net.n_A)))
        if n_aux:
            pt.append(rng.uniform(-0.2, 0.2, n_aux))
        out.append(pt)
    return out


def sampled_update_check(design: Design, T: float, n_points: int = 3) -> CheckResult:
    """The sampled step at period ``T`` against one Euler step of the continuous rates.

    Normwise relative error of ``A_next``, ``theta_u_next``, ``delta`` and ``mem_next``;
    passes at ``<= 1e-12``.
    """
    d = require_design(design).replace(T=T)
    step, rates = controller_step_function(d), controller_rates_function(d)
    worst = 0.0
    for pt in controller_points(d, n_points):
        s = dict(zip(step.name_out(), (np.asarray(v) for v in step(*pt)), strict=True))
        r = dict(zip(rates.name_out(), (np.asarray(v) for v in rates(*pt)), strict=True))
        A, th = pt[2], pt[4]
        pairs = [(s["A_next"].ravel(), A + T * r["A_dot"].ravel()),
                 (s["theta_u_next"].ravel(), th + T * r["theta_u_dot"].ravel()),
                 (s["delta"].ravel(), r["delta"].ravel()),
                 (s["mem_next"].ravel(), r["mem_next"].ravel())]
        for got, want in pairs:
            if want.size:
                scale = max(1.0, float(np.max(np.abs(want))))
                worst = max(worst, float(np.max(np.abs(got - want))) / scale)
    tol = 1e-12
    return CheckResult(
        name=f"sampled update = A + T A_dot (T = {T:g} s)", passed=worst <= tol,
        figure=worst,
        detail=f"controller_step_function at T = {T:g} s against T x controller_rates_function"
        f" at {n_points} random points: max relative error {worst:.1e} (tolerance {tol:g}) "
        "in A_next, theta_u_next, delta and mem_next",
        source=source_of(sampled_update_check), data={"T": T, "tolerance": tol})


def sampled_update_results(design: Design, quick: bool) -> list[CheckResult]:
    """:func:`sampled_update_check` at each of :data:`UPDATE_PERIODS` (the registry's check)."""
    return [sampled_update_check(design, T) for T in UPDATE_PERIODS]


__all__ = ["UPDATE_PERIODS", "controller_points", "sampled_update_check",
           "sampled_update_results"]
