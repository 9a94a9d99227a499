"""Build the compiled C controller: generate, compile once per source hash, load.

:func:`build_controller` generates the package sources (:mod:`srwnn.numeric.codegen.sources`),
compiles them once per source hash (:mod:`srwnn.numeric.codegen.compile`) and loads the shared
library through the ctypes binding (:class:`srwnn.numeric.codegen.binding.CompiledController`).
:func:`compiled_rollout` is the drop-in replacement of
``rollout_function(design, scenario, n_steps)(z0, t)`` that ``simulate(..., backend="c")``
uses; :func:`compiled_rollout_batch` runs many initial states (a Monte Carlo) on several
threads.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from srwnn.numeric.codegen.binding import BatchRollout, CompiledController
from srwnn.numeric.codegen.compile import OPT_FLAGS, cache_dir, compile_cached
from srwnn.numeric.codegen.input_range import INPUT_MAX, check_input_max
from srwnn.numeric.codegen.precision import check_precision
from srwnn.numeric.codegen.sources import (
    BASENAME,
    generate_sources,
    n_wavelets_of,
    source_hash,
)
from srwnn.numeric.simulate.measurement import Measurement, as_measurement
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.scenarios.catalog import Scenario, as_scenario
from srwnn.symbolic.validate import require_count


def write_sources(design: Design, scenario: Scenario,
                  precision: str = "double", input_max: float = INPUT_MAX,
                  measurement: Measurement | None = None) -> tuple[Path, dict, str]:
    """Write the controller source and header under the cache, keyed by their hash.

    Returns
    -------
    (directory, sizes, digest)
    """
    source, header, sizes, _ = generate_sources(design, scenario, precision, input_max,
                                                measurement)
    digest = source_hash(source, header)
    src_dir = cache_dir() / f"src-{digest[:16]}"
    src_dir.mkdir(parents=True, exist_ok=True)
    for name, text in ((f"{BASENAME}.c", source), (f"{BASENAME}.h", header)):
        path = src_dir / name
        if not path.is_file() or path.read_text() != text:
            tmp = path.with_suffix(path.suffix + f".{os.getpid()}.tmp")
            tmp.write_text(text)
            os.replace(tmp, path)
    return src_dir, sizes, digest


#: Loaded controllers per (design content, scenario, heading, flags); the design and the
#: heading live in the value so the ids in the key stay theirs.
_BUILT: dict[tuple, tuple[CompiledController, Design, object]] = {}


def _build_cached(design: Design, scenario: Scenario, opt: tuple[str, ...],
                  precision: str = "double", input_max: float = INPUT_MAX,
                  measurement: Measurement | None = None) -> CompiledController:
    key = (design.key(), scenario, id(scenario.heading), opt, precision, input_max,
           measurement)
    if key not in _BUILT:
        src_dir, sizes, digest = write_sources(design, scenario, precision, input_max,
                                               measurement)
        lib = compile_cached(
            [src_dir / f"{BASENAME}.c", src_dir / f"{BASENAME}.h"], opt=opt,
            name=f"{BASENAME}-nw{n_wavelets_of(design)}-{precision}",
        )
        if len(_BUILT) >= 32:
            _BUILT.pop(next(iter(_BUILT)))
        _BUILT[key] = (CompiledController(lib, sizes, design, scenario, digest,
                                          precision=precision, input_max=input_max),
                       design, scenario.heading)
    return _BUILT[key][0]


def build_controller(design: Design, scenario: Scenario | None = None,
                     *, opt: Sequence[str] = OPT_FLAGS,
                     precision: str = "double", input_max: float = INPUT_MAX,
                     measurement: Measurement | None = None) -> CompiledController:
    """Generate, compile (cached) and load the C controller of ``design`` and ``scenario``.

    Parameters
    ----------
    design : Design
    scenario : Scenario, optional
        The closed loop of the sample and rollout; the paper scenario by default.
    opt : sequence of str
        Optimisation flags (:data:`srwnn.numeric.codegen.compile.OPT_FLAGS` by default).
    precision : {"double", "single"}
        Arithmetic of the C; buffers are ``float32`` in single precision.
    input_max : float
        The input range of the step (:data:`srwnn.numeric.codegen.input_range.INPUT_MAX`).
    measurement : Measurement, optional
        The sensor effects of the sample's closed loop (none by default).

    Returns
    -------
    CompiledController

    Raises
    ------
    ValueError
        Not a Design, a scenario that is not a Scenario, or a bad ``input_max``.
    srwnn.symbolic.errors.CompilationError
        If the compiler is missing or fails.
    """
    precision = check_precision(precision)
    return _build_cached(require_design(design), as_scenario(scenario), tuple(opt), precision,
                         check_input_max(input_max, precision), as_measurement(measurement))


def compiled_rollout(
    design: Design, scenario: Scenario, n_steps: int, measurement: Measurement | None = None
) -> Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """The compiled counterpart of ``rollout_function(design, scenario, n_steps)``.

    Returns
    -------
    callable
        ``(z0[n_z], t[n_steps]) -> (Z[n_z, n_steps], LOG[len(LOG_FIELDS), n_steps])``;
        ``t`` may also be ``1 x n_steps``.
    """
    n_steps = require_count("n_steps", n_steps)
    ctrl = build_controller(design, scenario, measurement=measurement)

    def rollout(z0: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        tv = np.asarray(t, dtype=float).reshape(-1)
        if tv.size != n_steps:
            raise ValueError(f"t must have {n_steps} entries, got {tv.size}")
        return ctrl.rollout(z0, tv)

    return rollout


def compiled_rollout_batch(
    design: Design, scenario: Scenario, n_steps: int, measurement: Measurement | None = None
) -> Callable[..., BatchRollout]:
    """Batched compiled rollouts for a Monte Carlo over initial states.

    Returns
    -------
    callable
        ``(z0[n_batch, n_z], t[n_steps], *, full=False, threads=None) -> BatchRollout``.
    """
    n_steps = require_count("n_steps", n_steps)
    ctrl = build_controller(design, scenario, measurement=measurement)

    def rollout_batch(z0: np.ndarray, t: np.ndarray, *, full: bool = False,
                      threads: int | None = None) -> BatchRollout:
        tv = np.asarray(t, dtype=float).reshape(-1)
        if tv.size != n_steps:
            raise ValueError(f"t must have {n_steps} entries, got {tv.size}")
        return ctrl.rollout_batch(z0, tv, full=full, threads=threads)

    return rollout_batch
