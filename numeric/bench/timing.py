"""Timers of ``srwnn bench``: medians, power-law fits, the compiled step and the CasADi call.

Speeds are measured, never asserted: tests do not time anything. Each figure is the median of
``repeats`` independent timings. The compiled step is timed by a C loop
(``numeric/codegen/csrc/srwnn_bench.c``), so the figure excludes Python; the CasADi figures
include the Python call, which is their point. The hand-fused floor
(``numeric/codegen/csrc/floor_step_nw1.c``) ships with the package and is read through
:mod:`importlib.resources`, so an installed copy has it. Every timer takes a
:class:`srwnn.symbolic.design.Design`; the report that combines them is
:mod:`srwnn.numeric.bench.measure`.
"""

from __future__ import annotations

import contextlib
import ctypes
import statistics
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from importlib import resources
from pathlib import Path

import numpy as np

from srwnn.numeric.codegen.compile import build_flags, compile_cached, run_compiler
from srwnn.numeric.codegen.sources import BASENAME, generate_sources, n_wavelets_of
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design, paper_design, require_design
from srwnn.symbolic.errors import SrwnnError
from srwnn.symbolic.networks.approximator import srwnn_parameter_layout
from srwnn.symbolic.scenarios.catalog import Scenario, as_scenario
from srwnn.symbolic.validate import require_count

#: File name of the hand-fused floor in the package's ``numeric/codegen/csrc/``.
FLOOR_NAME = "floor_step_nw1.c"

_DP = ctypes.POINTER(ctypes.c_double)


@contextlib.contextmanager
def csrc_file(name: str) -> Iterator[Path]:
    """A file path of the packaged C source ``name`` (``numeric/codegen/csrc/``)."""
    ref = resources.files("srwnn.numeric.codegen").joinpath("csrc", name)
    with resources.as_file(ref) as path:
        yield Path(path)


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


def initial_draw(design: Design, rng: np.random.Generator | int) -> np.ndarray:
    """The network's initial weights for ``rng`` (a Generator or a seed).

    Raises
    ------
    ValueError
        If the network has no initial draw (``Approximator.init``).
    """
    net = require_design(design).approximator
    if net.init is None:
        raise ValueError(f"approximator {net.name!r} has no initial weight draw (init): "
                         "benchmarks need one")
    rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    return net.draw(rng)


def typical_inputs(design: Design, seed: int = 0) -> list[np.ndarray]:
    """A representative step input: the network's draw for ``seed``, the reference at 1 s.

    ``[x, ref, A, mem, theta_u]`` (plus a zero ``dmem_dA`` in the recurrent mode), the
    arguments of ``controller_step_function(design)``.
    """
    net = require_design(design).approximator
    ins = [np.array([1.9, 0.2]), np.array([2.0, 0.6, -0.4]), initial_draw(design, seed),
           np.full(net.n_mem, 0.1), np.array([0.05, 0.01, 0.02])]
    if net.recurrent:
        ins.append(np.zeros((net.n_mem, net.n_A)))
    return ins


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
        """Call ``srwnn_step`` once; ``[delta, A_next, mem_next, theta_u_next]``.

        Raises
        ------
        SrwnnError
            If ``srwnn_step`` returns a non-zero status.
        """
        arrs = [np.ascontiguousarray(a, dtype=float) for a in inputs]
        outs = [np.zeros(1), np.zeros(n_a), np.zeros(n_mem), np.zeros(3)]
        status = self._lib.srwnn_step(*[a.ctypes.data_as(_DP) for a in arrs + outs])
        if status != 0:
            raise SrwnnError(f"srwnn_step returned status {status} ({self.library.name})")
        return outs


def _write_sources(design: Design, scenario: Scenario, directory: Path) -> Path:
    source, header, _, _ = generate_sources(design, scenario)
    (directory / f"{BASENAME}.c").write_text(source)
    (directory / f"{BASENAME}.h").write_text(header)
    return directory / f"{BASENAME}.c"


def step_timer(design: Design, scenario: Scenario | None = None) -> StepTimer:
    """Compile (cached) the generated step of ``design`` with the C timing loop.

    Raises
    ------
    ValueError
        For a recurrent-gradient design (the C loop times the truncated step's signature).
    """
    design = require_design(design)
    net = design.approximator
    if net.recurrent:
        raise ValueError("design: the step benchmark times the truncated-gradient step, got "
                         f"gradient = {net.gradient!r}")
    scenario = as_scenario(scenario)
    # the compile cache keys on the sources; the name only labels the library
    label = f"srwnn_bench-nw{n_wavelets_of(design)}"
    with tempfile.TemporaryDirectory(prefix="srwnn-bench-") as name, \
            csrc_file("srwnn_bench.c") as bench:
        tmp = Path(name)
        src = _write_sources(design, scenario, tmp)
        lib = compile_cached([src, bench, tmp / f"{BASENAME}.h"], include_dirs=[tmp],
                             name=label)
    return StepTimer(lib)


def floor_timer(floor_source: Path | None = None) -> StepTimer:
    """Compile (cached) the hand-fused N_w = 1 step with the same loop.

    Parameters
    ----------
    floor_source : pathlib.Path, optional
        Another floor (a test passes a wrong one); the packaged :data:`FLOOR_NAME` by default.
        The floor is Table 1's N_w = 1 step, compiled against that design's header.
    """
    with contextlib.ExitStack() as stack:
        tmp = Path(stack.enter_context(tempfile.TemporaryDirectory(prefix="srwnn-floor-")))
        src = (Path(floor_source) if floor_source is not None
               else stack.enter_context(csrc_file(FLOOR_NAME)))
        bench = stack.enter_context(csrc_file("srwnn_bench.c"))
        _write_sources(paper_design(n_wavelets=1), as_scenario(None), tmp)
        lib = compile_cached([src, bench, tmp / f"{BASENAME}.h"], include_dirs=[tmp],
                             name="srwnn_floor")
    return StepTimer(lib)


def compile_seconds(design: Design, scenario: Scenario | None = None) -> tuple[float, float]:
    """Uncached cost of one controller: ``(codegen_s, compile_s)`` with the product flags."""
    design = require_design(design)
    scenario = as_scenario(scenario)
    with tempfile.TemporaryDirectory(prefix="srwnn-ct-") as tmp:
        t0 = time.perf_counter()
        src = _write_sources(design, scenario, Path(tmp))
        t1 = time.perf_counter()
        run_compiler([src], Path(tmp) / "lib.so", build_flags(shared=True))
        t2 = time.perf_counter()
    return t1 - t0, t2 - t1


def casadi_call_seconds(design: Design, repeats: int = 5) -> tuple[float, float]:
    """``(call_s, buffer_s)``: the CasADi step Function called from Python, and through
    ``Function.buffer()`` (CasADi's VM with preset argument buffers)."""
    f = controller_step_function(require_design(design))
    inputs = typical_inputs(design)
    n_call = autorange(lambda: f(*inputs))
    call_s = median_seconds(lambda: f(*inputs), number=n_call, repeats=repeats)
    buf, f_eval = f.buffer()
    ins = [np.asfortranarray(a, dtype=float).ravel(order="F") for a in inputs]
    outs = [np.zeros(f.nnz_out(i)) for i in range(f.n_out())]
    for i, a in enumerate(ins):
        buf.set_arg(i, memoryview(a))
    for i, a in enumerate(outs):
        buf.set_res(i, memoryview(a))
    n_buf = autorange(f_eval)
    buffer_s = median_seconds(f_eval, number=n_buf, repeats=repeats)
    return call_s, buffer_s


def floor_agreement(timer: StepTimer, design: Design, n: int = 200) -> float:
    """Largest relative difference of a timer's step from CasADi's VM on random inputs.

    Inputs: the SRWNN's draw with random self-feedback, and random measurements, reference,
    memory and bound estimates.

    Raises
    ------
    ValueError
        If the design's network is not the SRWNN (the floor is an SRWNN step).
    """
    net = require_design(design).approximator
    lay = srwnn_parameter_layout(net)
    f = controller_step_function(design)
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(n):
        A = initial_draw(design, rng)
        A[lay.slices["theta"]] = rng.uniform(-1, 1, lay.n_pairs)
        inputs = [rng.uniform(-3, 3, 2), rng.uniform(-3, 3, 3), A,
                  rng.uniform(-0.6, 0.6, net.n_mem), rng.uniform(0, 1, 3)]
        got = np.concatenate(timer.step(inputs, net.n_A, net.n_mem))
        want = np.concatenate([np.asarray(v, dtype=float).ravel() for v in f(*inputs)])
        worst = max(worst, float(np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-300))))
    return worst


__all__ = [
    "FLOOR_NAME", "StepTimer", "autorange", "casadi_call_seconds", "compile_seconds",
    "csrc_file", "fit_exponent", "floor_agreement", "floor_timer", "initial_draw",
    "median_seconds", "step_timer", "typical_inputs",
]
