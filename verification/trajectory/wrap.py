"""The heading wrap across +-pi, along real trajectories of a wrapping plant (issue 20).

A plant that wraps the heading error (``PlantModel.wrap_heading``: a compass, the sway-yaw
and 6-DOF REMUS models) must turn the short way: from 170 deg to a reference of -170 deg is
a 20 deg turn through 180 deg, not a 340 deg one. The symbolic proofs are made on the chart
|E1| < pi (:func:`srwnn.verification.proofs.sympy_loop.proof_chart`), where a law that
forgets the wrap is indistinguishable from one that does not; these checks close that gap
on the design's own closed loop, simulated on its own plant:

- :func:`short_turn_check`: the reference steps across +-pi in both directions (from
  +-170 deg to -+170 deg); the vehicle's heading must never move by pi or more from where it
  started (the long turn moves it by about 2 pi - 20 deg);
- :func:`wrap_invariance_check`: at every sample of those runs the heading error the law
  uses is the wrapped one (the logged E1 against ``atan2(sin, cos)`` computed here, and for
  eq. (24) E2 too; another law structure's E2 is its own, checked by the shift), and
  every output of the controller (the command and both adaptation rates, so the robust
  modification's own E2 too) is unchanged when the reference is moved by +-2 pi, at the
  samples and at the samples with E2 moved to small values (where a dead zone acts): a law
  or a modification that forms an unwrapped error sees a 2 pi jump there. The controller's
  own states (``aux``) are read at the law's start for each sample's measurement, the kept
  rudder command at the previous sample's, and measured extras (the (v, r) map's sway
  velocity, not logged) at 0: the invariance holds at every point, so these are points of
  it.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from srwnn.numeric.simulate.results import SimulationResult
from srwnn.numeric.simulate.run import simulate
from srwnn.symbolic.controller import controller_rates_function
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.law import DELTA_PREV
from srwnn.symbolic.laws.signals import aux_names, network_input
from srwnn.symbolic.laws.structures import DEFAULT_LAW
from srwnn.symbolic.scenarios.catalog import Scenario
from srwnn.symbolic.scenarios.reference import StepSequence, reference_function
from srwnn.verification.result import CheckResult, source_of

#: Where the runs start (deg); the reference is the same angle on the other side of 180 deg.
START_DEG = 170.0

#: Horizon of each run, s (the long turn moves the heading past pi well within it).
HORIZON = 40.0

#: Largest relative difference of the controller's outputs under a 2 pi shift of psi_d.
SHIFT_TOL = 1e-9


def wraps(design: Design) -> str:
    """The registry's need: ``""`` for a plant that wraps the heading error, else why not."""
    return ("" if design.plant.wrap_heading else
            "the plant does not wrap the heading error (the paper's unwrapped eq. 12)")


def crossing_scenario(direction: int, horizon: float = HORIZON) -> Scenario:
    """From ``direction * 170 deg`` at rest to a constant reference on the other side of
    180 deg (a 20 deg turn the short way), calm water."""
    psi0 = direction * math.radians(START_DEG)
    return Scenario(name=f"step across +-pi ({'+' if direction > 0 else '-'})",
                    disturbance=False, horizon=horizon, psi0=psi0, r0=0.0,
                    heading=StepSequence(-psi0, ()))


def crossing_runs(design: Design, horizon: float = HORIZON) -> list[SimulationResult]:
    """The design on its own plant from +170 and from -170 deg (network draw of seed 0, or
    zero weights for a network without a draw)."""
    design = require_design(design)
    net = design.approximator
    A0 = None if net.init is not None else np.zeros(net.n_A)
    return [simulate(design, crossing_scenario(d, horizon), seed=0, A0=A0) for d in (1, -1)]


def short_turn_check(design: Design, runs: list[SimulationResult]) -> CheckResult:
    """The vehicle turns less than pi from where it started, in both directions."""
    turns, ends = [], []
    for run in runs:
        psi = np.unwrap(run.psi)
        turns.append(float(np.max(np.abs(psi - psi[0]))))
        err = psi[-1] - run.psi_d[-1]
        ends.append(math.degrees(math.atan2(math.sin(err), math.cos(err))))
    worst = max(turns)
    passed = bool(np.isfinite(worst) and worst < math.pi)
    return CheckResult(
        name="short turn across +-pi (reference step 170 -> -170 deg and back)",
        passed=passed, figure=worst,
        detail=f"largest heading change {math.degrees(worst):.1f} deg (the short way is 20 "
        f"deg, the long way 340 deg; must stay below 180 deg) over {HORIZON:g} s; wrapped "
        f"error at the end {ends[0]:.1f} and {ends[1]:.1f} deg"
        + ("" if passed else ": the vehicle took the long turn"),
        source=source_of(short_turn_check),
        data={"largest_turn": worst, "turns": turns, "final_error_deg": ends})


def _aux_points(design: Design, run: SimulationResult) -> np.ndarray | None:
    """The controller's own states at each sample (module docstring), or None."""
    names = aux_names(design)
    if not names:
        return None
    law, n_law = design.law, len(design.law.states)
    cols = [np.concatenate([law.start(np.array([p, r])), np.zeros(len(names) - n_law)])
            for p, r in zip(run.psi, run.r, strict=True)]
    aux = np.stack(cols, axis=1) if cols else np.zeros((len(names), 0))
    previous = np.concatenate([[0.0], run.delta[:-1]])
    for i, name in enumerate(names):
        if name in ("delta", DELTA_PREV):  # a held command: the previous sample's
            aux[i] = previous
    return aux


def wrap_invariance_check(design: Design, runs: list[SimulationResult]) -> CheckResult:
    """The law's error is the wrapped one, and its outputs ignore a 2 pi shift of psi_d."""
    design = require_design(design)
    net, k1, law = design.approximator, design.params.k1, design.law
    f = controller_rates_function(design)
    n_meas = law.n_measured(design)
    h, r_sym = ca.SX.sym("h", n_meas), ca.SX.sym("ref", 3)
    n_aux = len(aux_names(design))
    a_sym = ca.SX.sym("aux", n_aux) if n_aux else None
    reads_psi_d = bool(ca.depends_on(ca.SX(network_input(design, h, r_sym, a_sym)),
                                     r_sym[0]))
    eq24 = law.name == DEFAULT_LAW  # E2 = r + K1 E1 - psi_d_dot is eq. (14)'s
    worst_error, worst_shift, n = 0.0, 0.0, 0
    rng = np.random.default_rng(0)
    for run in runs:
        ref = np.asarray(reference_function(run.scenario.heading).map(run.t.size)(
            run.t[None, :]), dtype=float)
        E1 = np.arctan2(np.sin(run.psi - ref[0]), np.cos(run.psi - ref[0]))
        E2 = run.r - (-k1 * E1 + ref[1])
        worst_error = max(worst_error, float(np.max(np.abs(run.E1 - E1))),
                          float(np.max(np.abs(run.E2 - E2))) if eq24 else 0.0)
        if reads_psi_d:
            continue  # the network reads psi_d itself: a 2 pi shift may change its output
        # the samples as visited, and again with E2 moved to +-[1e-4, 1] rad/s, where a
        # dead zone acts (a run rarely settles inside one)
        m = run.t.size
        small = rng.choice([-1.0, 1.0], m) * 10 ** rng.uniform(-4, 0, m)
        extras = np.zeros((n_meas - 2, m))
        X = np.hstack([np.vstack([run.psi, run.r, extras]),
                       np.vstack([run.psi, run.r - (E2 if eq24 else run.E2) + small,
                                  extras])])
        refs = np.hstack([ref, ref])
        A, th = np.hstack([run.A_hat.T] * 2), np.hstack([run.theta_u_hat.T] * 2)
        mem = np.zeros((net.n_mem, 2 * m))
        extra = [np.zeros((net.n_mem, net.n_A * 2 * m))] if net.recurrent else []
        aux = _aux_points(design, run)
        if aux is not None:
            extra.append(np.hstack([aux, aux]))
        fm = f.map(2 * m)
        base = [np.asarray(v, dtype=float) for v in fm(X, refs, A, mem, th, *extra)[:3]]
        for shift in (2 * math.pi, -2 * math.pi):
            moved = refs + np.array([[shift], [0.0], [0.0]])
            out = [np.asarray(v, dtype=float) for v in fm(X, moved, A, mem, th, *extra)[:3]]
            for a, b in zip(base, out, strict=True):
                diff = np.abs(a - b) / (1 + np.abs(a))
                worst_shift = max(worst_shift, float(np.max(diff)) if np.all(
                    np.isfinite(diff)) else math.inf)
        n += 2 * m
    worst = max(worst_error, worst_shift)
    passed = bool(worst <= SHIFT_TOL)
    return CheckResult(
        name="wrapped heading error in the law and the adaptation (psi_d + 2 pi k)",
        passed=passed, figure=worst,
        detail=f"along both runs across +-pi: {'E1, E2' if eq24 else 'E1'} of the law "
        f"against atan2(sin, cos) of the error, largest difference {worst_error:.2g}; "
        + (f"delta, A_hat_dot and theta_u_hat_dot with psi_d moved by +-2 pi at {n} points "
           f"(the samples, and the samples with E2 moved into [1e-4, 1] rad/s), largest "
           f"relative difference {worst_shift:.2g}" if not reads_psi_d else
           "the shift test is not made: the network reads psi_d")
        + ("" if passed else ": a heading error is formed without the wrap"),
        source=source_of(wrap_invariance_check),
        data={"error_difference": worst_error, "shift_difference": worst_shift,
              "samples": n, "network_reads_psi_d": reads_psi_d})


def wrap_results(design: Design, quick: bool) -> list[CheckResult]:
    """Both checks on the two runs across +-pi (the registry's check)."""
    runs = crossing_runs(design)
    return [short_turn_check(design, runs), wrap_invariance_check(design, runs)]


__all__ = ["HORIZON", "SHIFT_TOL", "START_DEG", "crossing_runs", "crossing_scenario",
           "short_turn_check", "wrap_invariance_check", "wrap_results", "wraps"]
