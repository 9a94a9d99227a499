"""The measurements of ``srwnn bench`` in one run, and the targets they decide.

Ratios are only meaningful within one run (one machine, one load), so every figure is taken
here, interleaved in rounds. The timers themselves (medians, the C step loop, the CasADi call,
compile times, the floor check) are :mod:`srwnn.numeric.bench.timing`.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Callable, Sequence

import control
import numpy as np

from srwnn.numeric.bench.instructions import callgrind_available, instructions_per_step
from srwnn.numeric.bench.timing import (
    FLOOR_NAME,
    StepTimer,
    autorange,
    casadi_call_seconds,
    compile_seconds,
    csrc_file,
    fit_exponent,
    floor_agreement,
    floor_timer,
    initial_draw,
    median_seconds,
    step_timer,
    typical_inputs,
)
from srwnn.numeric.codegen.load import build_controller
from srwnn.numeric.memory import COMPILED_COPIES, check_memory, memory_estimate
from srwnn.numeric.simulate.control_systems import sampled_loop_nlsys
from srwnn.numeric.state import start_state, state_layout
from srwnn.symbolic.design import Design, paper_design, require_design
from srwnn.symbolic.networks.approximator import srwnn_approximator, srwnn_parameter_layout
from srwnn.symbolic.scenarios.catalog import Scenario, as_scenario
from srwnn.symbolic.validate import require_count

#: N_w values of the step benchmark (the issue's).
WAVELETS = (1, 2, 4, 8, 16, 32, 64)

#: Largest relative difference of the floor from CasADi's VM for it to count as the same step.
FLOOR_RTOL = 1e-12

#: Threads of the Monte Carlo timing: the issue's target is stated for 2 cores.
MC_THREADS = 2

#: Most timing rounds: a round times every series, so 1000 rounds of the default series
#: take hours, and the medians of a few rounds are already as stable as this machine allows.
MAX_REPEATS = 1000


def check_counts(design: Design, repeats: int, monte_carlo: int, n_series: int, *,
                 names: tuple[str, str] = ("repeats", "monte_carlo")) -> None:
    """Refuse ``repeats`` above :data:`MAX_REPEATS` and counts above the memory bound.

    The rounds keep one number per series a round; the Monte Carlo timing holds its
    ``monte_carlo`` start states (a NumPy row each, then one array) and the compiled batch
    (:mod:`srwnn.numeric.memory`).

    Raises
    ------
    ValueError
        Naming ``names[0]`` or ``names[1]``.
    """
    if repeats > MAX_REPEATS:
        raise ValueError(f"{names[0]} must be at most {MAX_REPEATS}, got {repeats!r}")
    check_memory(f"{names[0]} {repeats}", memory_estimate(numbers=repeats * (n_series + 2)))
    nz = state_layout(require_design(design)).size
    # a NumPy row per start state (about twice its floats), the stacked array, the batch
    check_memory(f"{names[1]} {monte_carlo}: the start states and rollouts", memory_estimate(
        floats=monte_carlo * nz, copies=COMPILED_COPIES + 2))


def _base_design(design: object) -> Design:
    """The design whose N_w series is timed: an SRWNN design, truncated gradient."""
    net = require_design(design).approximator
    try:
        srwnn_parameter_layout(net)
    except ValueError:
        raise ValueError(f"design: the benchmark's N_w series needs the SRWNN, got "
                         f"approximator {net.name!r}") from None
    if net.gradient != "truncated":
        raise ValueError("design: the step benchmark times the truncated-gradient step, got "
                         f"gradient = {net.gradient!r}")
    return design


def with_wavelets(design: Design, n_wavelets: int) -> Design:
    """``design`` with an SRWNN of ``n_wavelets`` (its gradient mode kept)."""
    return design.replace(approximator=srwnn_approximator(n_wavelets,
                                                          design.approximator.gradient))


def run_benchmarks(
    wavelets: Sequence[int] = WAVELETS,
    *,
    design: Design,
    scenario: Scenario | None = None,
    repeats: int = 5,
    step_iters: int = 200_000,
    monte_carlo: int = 10_000,
    python_control: bool = True,
    log: Callable[[str], None] | None = None,
) -> dict[str, object]:
    """Measure everything ``srwnn bench`` reports, in one process.

    Parameters
    ----------
    wavelets : sequence of int
        N_w values of the compiled-step and compile-time series.
    design : Design
        The design timed; each series point is the design with an SRWNN of that N_w
        (:func:`with_wavelets`), the rollout and Monte Carlo figures its N_w = 1 point. An
        SRWNN design with the truncated gradient (the C timing loop's signature).
    scenario : Scenario, optional
        The closed loop of the rollout timings; the paper scenario by default.
    repeats : int
        Independent timings per figure (the median is reported).
    step_iters : int
        Steps per C timing at N_w = 1 (scaled down as 1/N_w for larger networks).
    monte_carlo : int
        Rollouts of the Monte Carlo timing (0 skips it).
    python_control : bool
        Time ``control.input_output_response`` on the closed loop (the slow part).
    log : callable, optional
        Progress messages (e.g. to stderr).

    Returns
    -------
    dict
        ``design`` (the design's identity), ``step_ns`` and ``compile_s`` keyed by N_w (str),
        ``floor_ns``, ``casadi_call_ns``, ``casadi_buffer_ns``, ``rollout_s``,
        ``python_control_s``, plus ``codegen_s``, ``monte_carlo_s`` / ``monte_carlo_n`` /
        ``monte_carlo_threads``, ``step_exponent`` (all N_w) and ``step_exponent_large`` (N_w >=
        8), ``floor_rel_error``, ``ratios`` and ``targets`` (bool per target of issue 5, ``None``
        when not measured; the floor ratio and its target only when ``floor_rel_error <=
        FLOOR_RTOL``; the floor is Table 1's N_w = 1 step, so other gains make it not comparable),
        and ``step_instructions`` (callgrind's instructions per N_w = 1 step and per floor
        step, :mod:`srwnn.numeric.bench.instructions`; ``not_measured`` without valgrind).
    """
    say = log or (lambda _msg: None)
    base = _base_design(design)
    scenario = as_scenario(scenario)
    repeats = require_count("repeats", repeats)
    step_iters = require_count("step_iters", step_iters)
    if isinstance(monte_carlo, bool) or not isinstance(monte_carlo, int) or monte_carlo < 0:
        raise ValueError(f"monte_carlo must be an integer >= 0, got {monte_carlo!r}")
    wavelets = [require_count("wavelets", int(n)) for n in wavelets]
    check_counts(base, repeats, monte_carlo, len(wavelets))
    out: dict[str, object] = {"design": base.identity()}
    step_ns: dict[str, float] = {}
    compile_s: dict[str, float] = {}
    codegen_s: dict[str, float] = {}
    # Build every timer first, then time in rounds over all of them (the floor included):
    # a burst of load from another process then hits one round of every series alike
    # instead of one N_w, and the medians over rounds discard it.
    timers: dict[str, tuple[StepTimer, list[np.ndarray], int]] = {}
    for nw in wavelets:
        point = with_wavelets(base, nw)
        say(f"compile N_w = {nw}")
        cg, cc = compile_seconds(point, scenario)
        codegen_s[str(nw)], compile_s[str(nw)] = cg, cc
        timer = step_timer(point, scenario)
        inputs = typical_inputs(point)
        iters = max(1000, step_iters // nw)
        timer.ns_per_step(inputs, iters // 10)  # warm caches and clocks
        timers[str(nw)] = (timer, inputs, iters)
    p1 = with_wavelets(base, 1)
    floor = floor_timer()
    floor_err = floor_agreement(floor, p1)
    timers["floor"] = (floor, typical_inputs(p1), step_iters)
    floor.ns_per_step(typical_inputs(p1), step_iters // 10)
    floor_ns = None
    rounds: dict[str, list[float]] = {key: [] for key in timers}
    for r in range(repeats):
        say(f"step timings, round {r + 1} of {repeats}")
        for key, (timer, inputs, iters) in timers.items():
            rounds[key].append(timer.ns_per_step(inputs, iters))
    for key, values in rounds.items():
        if key == "floor":
            floor_ns = statistics.median(values)
        else:
            step_ns[key] = statistics.median(values)
    say("CasADi call and buffer")
    call_s, buffer_s = casadi_call_seconds(p1, repeats)
    T = p1.params.T
    n = scenario.n_samples(T)
    t = np.arange(n) * T
    ctrl = build_controller(p1, scenario)
    z0 = start_state(p1, scenario, initial_draw(p1, 0))
    say("compiled rollout")
    n_roll = autorange(lambda: ctrl.rollout(z0, t))
    python_control_s = None
    if python_control:
        say("python-control input_output_response")
        pc = _python_control_runner(p1, scenario, t, z0)
        # Interleaved, as the floor: one python-control run, then one batch of rollouts.
        pairs = [(median_seconds(pc, number=1, repeats=1),
                  median_seconds(lambda: ctrl.rollout(z0, t), number=n_roll, repeats=1))
                 for _ in range(repeats)]
        python_control_s = statistics.median(a for a, _ in pairs)
        rollout_s = statistics.median(b for _, b in pairs)
    else:
        rollout_s = median_seconds(lambda: ctrl.rollout(z0, t), number=n_roll, repeats=repeats)
    mc_s = None
    if monte_carlo:
        say(f"Monte Carlo of {monte_carlo} rollouts")
        rng = np.random.default_rng(0)
        Z0 = np.array([start_state(p1, scenario, initial_draw(p1, rng))
                       for _ in range(monte_carlo)])
        mc_s = median_seconds(lambda: ctrl.rollout_batch(Z0, t, threads=MC_THREADS),
                              number=1, repeats=max(1, repeats // 2))
    out["step_ns"] = step_ns
    out["floor_ns"] = floor_ns
    out["casadi_call_ns"] = call_s * 1e9
    out["casadi_buffer_ns"] = buffer_s * 1e9
    out["rollout_s"] = rollout_s
    out["python_control_s"] = python_control_s
    out["compile_s"] = compile_s
    out["codegen_s"] = codegen_s
    out["monte_carlo_s"] = mc_s
    out["monte_carlo_n"] = monte_carlo
    out["monte_carlo_threads"] = MC_THREADS
    out["step_exponent"] = _exponent(step_ns, 1)
    # Fixed per-call costs (argument set-up, the plant-free control law) flatten the small
    # end; the exponent over N_w >= 8 is the one the linearity target reads.
    out["step_exponent_large"] = _exponent(step_ns, 8)
    out["floor_rel_error"] = floor_err
    out["step_instructions"] = _instructions(p1, floor_err, say)
    out.update(decide_targets(out))
    return out


def _instructions(design: Design, floor_err: float | None,
                  say: Callable[[str], None]) -> dict[str, object]:
    """Callgrind's instructions per N_w = 1 step and per floor step (stable across runs).

    The ratio only when the floor computes the same step (``floor_err <= FLOOR_RTOL``).
    """
    ok, why = callgrind_available()
    if not ok:
        return {"not_measured": why}
    say("instruction counts (callgrind)")
    inputs = typical_inputs(design)
    step = instructions_per_step(design, inputs)
    with csrc_file(FLOOR_NAME) as floor:
        # the floor is Table 1's N_w = 1 step, built against that design's header
        floor_ir = instructions_per_step(paper_design(n_wavelets=1), inputs, floor)
    same = floor_err is not None and floor_err <= FLOOR_RTOL
    return {"step": step, "floor": floor_ir,
            "step_over_floor": step / floor_ir if same else None}


def _exponent(step_ns: dict[str, float], n_min: int) -> float | None:
    keys = [k for k in step_ns if int(k) >= n_min]
    if len(keys) < 2:
        return None
    return fit_exponent([int(k) for k in keys], [step_ns[k] for k in keys])


def _python_control_runner(design: Design, scenario: Scenario, t: np.ndarray,
                           z0: np.ndarray) -> Callable[[], object]:
    """``control.input_output_response`` over ``t`` on the sampled loop, as a thunk."""
    sys = sampled_loop_nlsys(design, scenario)
    return lambda: control.input_output_response(sys, t, 0, z0)


def decide_targets(res: dict[str, object]) -> dict[str, object]:
    """``ratios`` and ``targets`` (issue 5) from the figures of :func:`run_benchmarks`.

    A target is ``None`` when its figures were not measured; the floor's ratio and target
    only when ``floor_rel_error <= FLOOR_RTOL`` (a floor computing another step is no floor).
    """
    step = res["step_ns"]
    s1 = step.get("1") if isinstance(step, dict) else None
    # A floor that computes another step is no floor: its ratio is not reported.
    floor_ok = res.get("floor_rel_error") is not None and res["floor_rel_error"] <= FLOOR_RTOL
    ratios: dict[str, float | None] = {
        "step_over_floor": (s1 / res["floor_ns"]) if s1 and res["floor_ns"] and floor_ok
        else None,
        "casadi_call_over_step": (res["casadi_call_ns"] / s1) if s1 else None,
        "python_control_over_rollout": (res["python_control_s"] / res["rollout_s"])
        if res["python_control_s"] else None,
    }
    c64 = res["compile_s"].get("64") if isinstance(res["compile_s"], dict) else None
    mc = res["monte_carlo_s"]
    n_mc = res["monte_carlo_n"]
    expo = res["step_exponent_large"]

    def ok(cond: object) -> bool | None:
        return None if cond is None else bool(cond)

    targets = {
        "step_within_1.5x_floor": ok(None if ratios["step_over_floor"] is None
                                     else ratios["step_over_floor"] <= 1.5),
        # issue 16 item 6: the checked step within 1.3x the unchecked floor
        "step_within_1.3x_floor": ok(None if ratios["step_over_floor"] is None
                                     else ratios["step_over_floor"] <= 1.3),
        "step_1000x_casadi_call": ok(None if ratios["casadi_call_over_step"] is None
                                     else ratios["casadi_call_over_step"] >= 1000),
        "rollout_200x_python_control": ok(None if ratios["python_control_over_rollout"] is None
                                          else ratios["python_control_over_rollout"] >= 200),
        "monte_carlo_10k_within_10s": ok(None if not mc or not n_mc
                                         else mc * 10_000 / n_mc <= 10.0),
        "step_linear_in_nw": ok(None if expo is None or math.isnan(expo)
                                else 0.8 <= expo <= 1.2),
        "compile_nw64_within_10s": ok(None if c64 is None else c64 <= 10.0),
    }
    return {"ratios": ratios, "targets": targets}


__all__ = ["FLOOR_RTOL", "MAX_REPEATS", "MC_THREADS", "WAVELETS", "check_counts",
           "decide_targets", "run_benchmarks", "with_wavelets"]
