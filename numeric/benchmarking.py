"""Benchmark machinery: timers, medians, power-law fits, and the measurements of ``srwnn bench``.

Speeds are reported, never asserted: tests do not time anything. Each figure is the median of
``repeats`` independent timings; ratios are only meaningful within one run (one machine, one
load). The compiled step is timed by a C loop (``numeric/c/srwnn_bench.c``), so the figure
excludes Python; the CasADi figures include the Python call, which is their point.
"""

from __future__ import annotations

import ctypes
import math
import os
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from importlib import resources
from pathlib import Path

import numpy as np

from srwnn.numeric.codegen import BASENAME, generate_sources
from srwnn.numeric.compile import build_flags, compile_cached, run_compiler
from srwnn.numeric.initial import initial_weights
from srwnn.symbolic.controller import controller_layout, controller_step_function
from srwnn.symbolic.params import ControllerParams, require_count
from srwnn.symbolic.scenarios import Scenario, paper_scenario

#: N_w values of the step benchmark (the issue's).
WAVELETS = (1, 2, 4, 8, 16, 32, 64)

#: Largest relative difference of the floor from CasADi's VM for it to count as the same step.
FLOOR_RTOL = 1e-12

#: Threads of the Monte Carlo timing: the issue's target is stated for 2 cores.
MC_THREADS = 2

#: File name of the hand-fused floor, kept in the checkout's ``benchmarks/``.
FLOOR_NAME = "floor_step_nw1.c"

#: Where the hand-fused floor lives in a source checkout (an editable install).
FLOOR_SOURCE = Path(__file__).resolve().parents[1] / "benchmarks" / FLOOR_NAME


def find_floor_source() -> Path | None:
    """Locate the hand-fused floor: ``$SRWNN_FLOOR_SOURCE``, ``./benchmarks/``, the checkout.

    The floor is benchmark material, not part of the installed package, so a wheel install
    finds it only when run from a checkout (or pointed at it).
    """
    env = os.environ.get("SRWNN_FLOOR_SOURCE")
    for cand in ([Path(env)] if env else []) + [Path.cwd() / "benchmarks" / FLOOR_NAME,
                                                  FLOOR_SOURCE]:
        if cand.is_file():
            return cand
    return None

_DP = ctypes.POINTER(ctypes.c_double)


def median_seconds(fn: Callable[[], object], *, number: int, repeats: int = 5) -> float:
    """Median over ``repeats`` timings of ``number`` calls of ``fn``; seconds per call."""
    number = require_count("number", number)
    repeats = require_count("repeats", repeats)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return statistics.median(times)


def autorange(fn: Callable[[], object], *, target_s: float = 0.05) -> int:
    """A call count whose total run time is about ``target_s`` (at least 1)."""
    n = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        dt = time.perf_counter() - t0
        if dt >= target_s / 4 or n >= 1 << 24:
            return max(1, int(n * target_s / max(dt, 1e-9)))
        n *= 4


def fit_exponent(sizes: Sequence[float], costs: Sequence[float]) -> float:
    """Least-squares slope of ``log(cost)`` against ``log(size)``: cost ~ size^exponent.

    Raises
    ------
    ValueError
        Fewer than two points, or a non-positive value.
    """
    x = np.asarray(sizes, dtype=float)
    y = np.asarray(costs, dtype=float)
    if x.size < 2 or x.size != y.size:
        raise ValueError(f"sizes and costs need >= 2 matching points, got {x.size}, {y.size}")
    if np.any(x <= 0) or np.any(y <= 0):
        raise ValueError("sizes and costs must be positive for a log-log fit")
    slope, _ = np.polyfit(np.log(x), np.log(y), 1)
    return float(slope)


def typical_inputs(params: ControllerParams, seed: int = 0) -> list[np.ndarray]:
    """A representative step input: Section IV weights, the paper reference at t = 1 s."""
    A = initial_weights(controller_layout(params), seed)
    n_mem = controller_layout(params).n_pairs
    return [np.array([1.9, 0.2]), np.array([2.0, 0.6, -0.4]), A,
            np.full(n_mem, 0.1), np.array([0.05, 0.01, 0.02])]


def _bench_source() -> Path:
    return Path(str(resources.files("srwnn.numeric").joinpath("c", "srwnn_bench.c")))


class StepTimer:
    """A shared library exporting ``srwnn_bench_step`` around some ``srwnn_step``."""

    def __init__(self, library: Path) -> None:
        self.library = library
        self._lib = ctypes.CDLL(str(library))
        self._lib.srwnn_bench_step.restype = ctypes.c_double
        self._lib.srwnn_bench_step.argtypes = [ctypes.c_long, *[_DP] * 6]
        self._lib.srwnn_step.restype = ctypes.c_int

    def ns_per_step(self, inputs: Sequence[np.ndarray], n_iter: int) -> float:
        """One timing of ``n_iter`` steps by the C loop; nanoseconds per step."""
        arrs = [np.ascontiguousarray(a, dtype=float) for a in inputs]
        chk = ctypes.c_double()
        return float(self._lib.srwnn_bench_step(
            int(n_iter), *[a.ctypes.data_as(_DP) for a in arrs], ctypes.byref(chk)))

    def step(self, inputs: Sequence[np.ndarray], n_a: int, n_mem: int) -> list[np.ndarray]:
        """Call ``srwnn_step`` once; ``[delta, A_next, mem_next, theta_u_next]``."""
        arrs = [np.ascontiguousarray(a, dtype=float) for a in inputs]
        outs = [np.zeros(1), np.zeros(n_a), np.zeros(n_mem), np.zeros(3)]
        self._lib.srwnn_step(*[a.ctypes.data_as(_DP) for a in arrs + outs])
        return outs


def _write_sources(params: ControllerParams, scenario: Scenario, directory: Path) -> Path:
    source, header, _, _ = generate_sources(params, scenario)
    (directory / f"{BASENAME}.c").write_text(source)
    (directory / f"{BASENAME}.h").write_text(header)
    return directory / f"{BASENAME}.c"


def step_timer(params: ControllerParams, scenario: Scenario | None = None) -> StepTimer:
    """Compile (cached) the generated step with the C timing loop."""
    scenario = paper_scenario() if scenario is None else scenario
    with tempfile.TemporaryDirectory(prefix="srwnn-bench-") as name:
        tmp = Path(name)
        src = _write_sources(params, scenario, tmp)
        lib = compile_cached([src, _bench_source(), tmp / f"{BASENAME}.h"],
                             include_dirs=[tmp], name=f"srwnn_bench-nw{params.n_wavelets}")
    return StepTimer(lib)


def floor_timer(floor_source: Path | None = None) -> StepTimer | None:
    """Compile (cached) the hand-fused N_w = 1 step with the same loop; None if absent."""
    floor_source = find_floor_source() if floor_source is None else floor_source
    if floor_source is None or not floor_source.is_file():
        return None
    with tempfile.TemporaryDirectory(prefix="srwnn-floor-") as name:
        tmp = Path(name)
        _write_sources(ControllerParams(n_wavelets=1), paper_scenario(), tmp)
        lib = compile_cached([floor_source, _bench_source(), tmp / f"{BASENAME}.h"],
                             include_dirs=[tmp], name="srwnn_floor")
    return StepTimer(lib)


def compile_seconds(params: ControllerParams, scenario: Scenario | None = None
                    ) -> tuple[float, float]:
    """Uncached cost of one controller: ``(codegen_s, compile_s)`` with the product flags."""
    scenario = paper_scenario() if scenario is None else scenario
    with tempfile.TemporaryDirectory(prefix="srwnn-ct-") as tmp:
        t0 = time.perf_counter()
        src = _write_sources(params, scenario, Path(tmp))
        t1 = time.perf_counter()
        run_compiler([src], Path(tmp) / "lib.so", build_flags(shared=True))
        t2 = time.perf_counter()
    return t1 - t0, t2 - t1


def casadi_call_seconds(params: ControllerParams, repeats: int = 5) -> tuple[float, float]:
    """``(call_s, buffer_s)``: the CasADi step Function called from Python, and through
    ``Function.buffer()`` (CasADi's VM with preset argument buffers)."""
    f = controller_step_function(params)
    inputs = typical_inputs(params)
    n_call = autorange(lambda: f(*inputs))
    call_s = median_seconds(lambda: f(*inputs), number=n_call, repeats=repeats)
    buf, f_eval = f.buffer()
    ins = [np.ascontiguousarray(a, dtype=float) for a in inputs]
    outs = [np.zeros(f.nnz_out(i)) for i in range(f.n_out())]
    for i, a in enumerate(ins):
        buf.set_arg(i, memoryview(a))
    for i, a in enumerate(outs):
        buf.set_res(i, memoryview(a))
    n_buf = autorange(f_eval)
    buffer_s = median_seconds(f_eval, number=n_buf, repeats=repeats)
    return call_s, buffer_s


def floor_agreement(timer: StepTimer, params: ControllerParams, n: int = 200) -> float:
    """Largest relative difference of the floor's step from CasADi's VM on random inputs."""
    f = controller_step_function(params)
    rng = np.random.default_rng(7)
    lay = controller_layout(params)
    worst = 0.0
    for _ in range(n):
        A = initial_weights(lay, rng)
        A[lay.slices["theta"]] = rng.uniform(-1, 1, lay.n_pairs)
        inputs = [rng.uniform(-3, 3, 2), rng.uniform(-3, 3, 3), A,
                  rng.uniform(-0.6, 0.6, lay.n_pairs), rng.uniform(0, 1, 3)]
        got = np.concatenate(timer.step(inputs, lay.size, lay.n_pairs))
        want = np.concatenate([np.asarray(v, dtype=float).ravel() for v in f(*inputs)])
        worst = max(worst, float(np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-300))))
    return worst


def run_benchmarks(
    wavelets: Sequence[int] = WAVELETS,
    *,
    repeats: int = 5,
    step_iters: int = 200_000,
    monte_carlo: int = 10_000,
    python_control: bool = True,
    log: Callable[[str], None] | None = None,
    params: ControllerParams | None = None,
) -> dict[str, object]:
    """Measure everything ``srwnn bench`` reports, in one process.

    Parameters
    ----------
    wavelets : sequence of int
        N_w values of the compiled-step and compile-time series.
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
    params : ControllerParams, optional
        The design whose N_w is swept (Table 1 by default); the floor is Table 1's N_w = 1
        step, so other gains make it not comparable (``floor_rel_error`` says so).

    Returns
    -------
    dict
        ``step_ns`` and ``compile_s`` keyed by N_w (str), ``floor_ns``, ``casadi_call_ns``,
        ``casadi_buffer_ns``, ``rollout_s``, ``python_control_s``, plus ``codegen_s``,
        ``monte_carlo_s`` / ``monte_carlo_n`` / ``monte_carlo_threads``, ``step_exponent``
        (all N_w) and ``step_exponent_large`` (N_w >= 8), ``floor_rel_error``, ``ratios`` and
        ``targets`` (bool per target of issue 5, ``None`` when not measured; the floor ratio
        and its target only when ``floor_rel_error <= FLOOR_RTOL``).
    """
    from srwnn.numeric.compiled import build_controller
    from srwnn.numeric.rollout import state_layout

    say = log or (lambda _msg: None)
    repeats = require_count("repeats", repeats)
    step_iters = require_count("step_iters", step_iters)
    if isinstance(monte_carlo, bool) or not isinstance(monte_carlo, int) or monte_carlo < 0:
        raise ValueError(f"monte_carlo must be an integer >= 0, got {monte_carlo!r}")
    wavelets = [require_count("wavelets", int(n)) for n in wavelets]
    base = ControllerParams() if params is None else params
    out: dict[str, object] = {}
    step_ns: dict[str, float] = {}
    compile_s: dict[str, float] = {}
    codegen_s: dict[str, float] = {}
    # Build every timer first, then time in rounds over all of them (the floor included):
    # a burst of load from another process then hits one round of every series alike
    # instead of one N_w, and the medians over rounds discard it.
    timers: dict[str, tuple[StepTimer, list[np.ndarray], int]] = {}
    for nw in wavelets:
        params_nw = base.replace(n_wavelets=nw)
        say(f"compile N_w = {nw}")
        cg, cc = compile_seconds(params_nw)
        codegen_s[str(nw)], compile_s[str(nw)] = cg, cc
        timer = step_timer(params_nw)
        inputs = typical_inputs(params_nw)
        iters = max(1000, step_iters // nw)
        timer.ns_per_step(inputs, iters // 10)  # warm caches and clocks
        timers[str(nw)] = (timer, inputs, iters)
    p1 = base.replace(n_wavelets=1)
    floor = floor_timer()
    floor_ns = floor_err = None
    if floor is not None:
        floor_err = floor_agreement(floor, p1)
        timers["floor"] = (floor, typical_inputs(p1), step_iters)
        floor.ns_per_step(typical_inputs(p1), step_iters // 10)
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
    scenario = paper_scenario()
    n = scenario.n_samples(p1.T)
    t = np.arange(n) * p1.T
    ctrl = build_controller(p1, scenario)
    z0 = state_layout(p1).pack([scenario.psi0, scenario.r0],
                               initial_weights(controller_layout(p1), 0))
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
        Z0 = np.array([state_layout(p1).pack([scenario.psi0, scenario.r0],
                                             initial_weights(controller_layout(p1), rng))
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
    out.update(_targets(out))
    return out


def _exponent(step_ns: dict[str, float], n_min: int) -> float | None:
    keys = [k for k in step_ns if int(k) >= n_min]
    if len(keys) < 2:
        return None
    return fit_exponent([int(k) for k in keys], [step_ns[k] for k in keys])


def _python_control_runner(params: ControllerParams, scenario: Scenario, t: np.ndarray,
                           z0: np.ndarray) -> Callable[[], object]:
    """``control.input_output_response`` over ``t`` on the closed loop, as a thunk."""
    import control

    from srwnn.numeric.control_systems import closed_loop_nlsys

    sys = closed_loop_nlsys(params, scenario)
    return lambda: control.input_output_response(sys, t, 0, z0)


def _targets(res: dict[str, object]) -> dict[str, object]:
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
