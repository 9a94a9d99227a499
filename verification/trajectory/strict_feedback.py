"""V_n along trajectories of the order-n strict-feedback law: a check that can fail, any n.

The matched case of an order-n design (:func:`matched_sf_plant`): the plant's unknown part at
every approximated step i is the step's own network with teacher weights ``A*_i`` (zero
memory), the rest the law's nominal model. Along a continuous run (beta = 0, no saturation)
the lumped uncertainty ``Omega_i = (d z_i / d x) (x' - x'_nominal)`` is computed by AD at every
point, hence the residual ``eps_i = Omega_i - Omega_hat_i - A_tilde_i^T dOmega_hat_i/dA_i`` of
eq. (22), ``theta_i* = [max |eps_i|, 0, ...]`` (Assumption 4 holds on the run), ``V_n`` and the
derived ``V_n_dot``. The check passes when V_n never increases beyond the integrator's error
(step halving) and the central-difference ``dV_n/dt`` matches the derived ``V_n_dot``. A
controller with a wrong virtual-control derivative (``derivative=``) runs, the derived
expressions stay the right design's: that is how the check is made to fail.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import casadi as ca
import numpy as np

from srwnn.numeric.simulate.continuous import Trajectory, rollout
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import ControllerGraph, controller_graph
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.adaptation import sampled_update
from srwnn.symbolic.laws.strict_feedback.chain import DerivativeHook
from srwnn.symbolic.laws.strict_feedback.controller import controller_parts
from srwnn.symbolic.laws.strict_feedback.derivation import strict_feedback_closed_loop
from srwnn.symbolic.plants.strict_feedback import StrictFeedbackPlant
from srwnn.symbolic.scenarios.catalog import Scenario
from srwnn.verification.result import CheckResult, data_sentence, source_of


def sf_scenario(horizon: float = 5.0) -> Scenario:
    """A smooth reference ``y_d = 0.5 sin(0.5 t)`` (calm, the plant's x0 as the start)."""
    return Scenario(name="sf-sine", disturbance=False, horizon=horizon,
                    heading=lambda t: 0.5 * ca.sin(0.5 * t))


def teacher_weights_sf(design: Design, seed: int) -> np.ndarray:
    """``A*``: every step's network draw from ``seed`` (the stack's draw)."""
    return np.asarray(design.approximator.init(np.random.default_rng(seed)),
                      dtype=float).reshape(-1)


def matched_sf_plant(design: Design, A_star: np.ndarray) -> StrictFeedbackPlant:
    """The design's nominal plant with step i's network (weights ``A*_i``) added to f_i."""
    design = require_design(design)
    plant, law = design.plant, design.law
    n = law.order
    w = law.weight_slices()
    nets = dict(law.steps)
    ref0 = ca.DM.zeros(n + 1)

    def part(i: int) -> Callable[[ca.SX], ca.SX]:
        def f(x: ca.SX) -> ca.SX:
            base = plant.nominal_f(x)[i - 1]
            if i not in nets:
                return base
            net, sa = nets[i], w[i][0]
            y, _, _ = net.function(net.inputs(x, ref0), ca.DM.zeros(net.n_mem),
                                   ca.DM(list(A_star[sa])))
            return base + y
        return f

    def gain(i: int) -> Callable[[ca.SX], ca.SX]:
        return lambda x: plant.g(x)[i - 1]

    return StrictFeedbackPlant([part(i) for i in range(1, n + 1)],
                               [gain(i) for i in range(1, n + 1)],
                               nominal_f=[lambda x, i=i: plant.nominal_f(x)[i] for i in range(n)],
                               x0=plant.x0, name=f"matched teacher ({plant.name})")


def wrong_graph(design: Design, derivative: DerivativeHook) -> ControllerGraph:
    """The design's controller with a wrong virtual-control derivative (for the tests)."""
    g = controller_graph(design)
    parts = controller_parts(design, g.symbols, derivative=derivative)
    T = design.params.T
    return dataclasses.replace(
        g, **parts, A_next=sampled_update(g.symbols.A, parts["A_dot"], T),
        theta_u_next=sampled_update(g.symbols.theta_u, parts["theta_u_dot"], T))


def trace(design: Design, traj: Trajectory, A_star: np.ndarray,
          plant: StrictFeedbackPlant) -> dict[str, np.ndarray]:
    """``V_n``, the derived ``V_n_dot`` and the residuals along ``traj`` (module docstring)."""
    cl = strict_feedback_closed_loop(design)
    s = cl.symbols
    law = design.law
    # the lumped uncertainty: the plant's rate beyond the nominal, seen through z_i
    delta = plant.rhs(s.x, cl.delta, 0) - cl.chain.x_dot_nominal
    lumped = ca.mtimes(ca.jacobian(cl.E, s.x), delta)
    eps = [lumped[i - 1] - ca.substitute(cl.omega[i], s.residual, ca.DM.zeros(
        s.residual.shape)) for i, _ in law.steps]
    eps = ca.vertcat(*eps)
    syms, names = s.inputs()
    lay = state_layout(design).slices
    fe = ca.Function("eps", syms[:7], [eps])
    fv = ca.Function("v", syms, [cl.v, cl.vdot])
    t = ca.SX.sym("t")
    ref = ca.Function("ref", [t], [law.reference(t, traj.scenario.heading)]).map(traj.t.size)
    R = np.asarray(ref(traj.t[None, :]))
    Z = traj.Z
    args = [Z[lay["x"]], R, Z[lay["A"]], Z[lay["mem"]], Z[lay["theta_u"]],
            np.tile(A_star[:, None], traj.t.size)]
    th_star = np.zeros(law.n_theta(design))
    E = np.asarray(fe.map(traj.t.size)(*args, np.tile(th_star[:, None], traj.t.size)))
    E = E.reshape(len(law.steps), traj.t.size)
    th = law.theta_slices()
    for k, (i, _) in enumerate(law.steps):
        th_star[th[i].start] = float(np.max(np.abs(E[k])))
    V, Vdot = fv.map(traj.t.size)(*args, np.tile(th_star[:, None], traj.t.size), E)
    return {"V": np.asarray(V).ravel(), "Vdot": np.asarray(Vdot).ravel(), "eps": E,
            "theta_u_star": th_star}


def sf_check_decrease(design: Design, *, seed: int = 0, horizon: float = 5.0,
                      h: float = 2e-3, derivative: DerivativeHook | None = None,
                      safety: float = 10.0, vdot_rtol: float = 1e-3) -> CheckResult:
    """V_n never increases along the matched case (beta = 0, continuous), and the measured
    ``dV_n/dt`` matches the derived ``V_n_dot`` (module docstring)."""
    design = require_design(design).replace(beta=0.0, delta_max=math.inf)
    if design.plant.body is not None:  # the matched teacher is the chain itself
        design = design.replace(plant=design.plant.chain_only())
    A_star = teacher_weights_sf(design, seed + 1)
    plant = matched_sf_plant(design, A_star)
    sc = sf_scenario(horizon)
    graph = None if derivative is None else wrong_graph(design, derivative)
    runs = [rollout(design, sc, mode="continuous", seed=seed, plant=plant, graph=graph, h=hh)
            for hh in (h, h / 2)]
    tr, fine = (trace(design, r, A_star, plant) for r in runs)
    int_err = float(np.max(np.abs(fine["V"][::2] - tr["V"])))
    allowed = safety * int_err + 1e-12 * max(1.0, float(np.max(np.abs(tr["V"]))))
    inc = float(np.max(np.diff(tr["V"])))
    measured = (tr["V"][2:] - tr["V"][:-2]) / (2 * runs[0].dt)
    derived = tr["Vdot"][1:-1]
    mismatch = float(np.median(np.abs(measured - derived))
                     / (float(np.max(np.abs(derived))) or 1.0))
    passed = inc <= allowed and mismatch <= vdot_rtol
    data = {"order": design.law.order, "largest_increase": inc, "allowed": allowed,
            "integrator_error": int_err, "V_start": float(tr["V"][0]),
            "V_end": float(tr["V"][-1]), "vdot_mismatch_median": mismatch,
            "theta_u_star": [float(v) for v in tr["theta_u_star"]], "h": h,
            "horizon": horizon, "seed": seed}
    return CheckResult(
        name=f"V_n non-increasing along the matched case, n = {design.law.order}, beta = 0",
        passed=bool(passed), figure=inc, detail=data_sentence(data),
        source=source_of(sf_check_decrease), data=data)


def sf_trajectory_results(design: Design, quick: bool) -> list[CheckResult]:
    """The registry's trajectory check of a strict-feedback design (2 s quick, 5 s full)."""
    return [sf_check_decrease(design, horizon=2.0 if quick else 5.0)]


__all__ = ["matched_sf_plant", "sf_check_decrease", "sf_scenario", "sf_trajectory_results",
           "teacher_weights_sf", "trace", "wrong_graph"]
