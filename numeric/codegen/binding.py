"""The ctypes binding of the compiled C controller: typed, checked calls of every function.

:class:`CompiledController` wraps a shared library built from the package sources
(:mod:`srwnn.numeric.codegen.sources`): ``srwnn_step``, ``srwnn_sample``, ``srwnn_rollout`` and
the threaded ``srwnn_rollout_batch`` (ctypes releases the GIL during the call and the C
functions are reentrant). Every call reads the C status code; :mod:`srwnn.numeric.codegen.load`
builds and caches the libraries.
"""

from __future__ import annotations

import ctypes
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from srwnn.numeric.codegen.input_range import INPUT_MAX
from srwnn.numeric.codegen.precision import check_precision
from srwnn.numeric.codegen.status import SRWNN_ERR_NONFINITE_OUTPUT, check_status
from srwnn.numeric.simulate.rollout import LOG_FIELDS
from srwnn.numeric.state import state_names
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import Scenario
from srwnn.symbolic.validate import require_count

# Buffers travel as plain addresses: ``c_void_p`` from ``ndarray.ctypes.data`` costs a
# fraction of ``data_as(POINTER(c_double))``, which matters for the per-call overhead.
_DP = ctypes.c_void_p
_IP = ctypes.c_void_p


def _ptr(arr: np.ndarray | None) -> int | None:
    return None if arr is None else arr.ctypes.data


def _vector(name: str, value: object, size: int, dtype: type = np.float64) -> np.ndarray:
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.size != size:
        raise ValueError(f"{name} must have {size} entries, got {arr.size}")
    return np.ascontiguousarray(arr, dtype=dtype)


@dataclass(frozen=True)
class BatchRollout:
    """Result of :meth:`CompiledController.rollout_batch` for ``n_batch`` initial states.

    Attributes
    ----------
    z_final : numpy.ndarray
        ``n_batch x n_z`` state after the last sample.
    log_ms : numpy.ndarray
        ``n_batch x len(LOG_FIELDS)`` mean over the samples of each log row squared;
        ``log_ms[:, LOG_FIELDS.index("E1")]`` is each run's MSE(E1).
    n_finite : numpy.ndarray of int
        Samples before the first non-finite state (``n_steps`` for a run that stayed finite).
    Z, LOG : numpy.ndarray or None
        ``n_batch x n_z x n_steps`` and ``n_batch x len(LOG_FIELDS) x n_steps`` when asked
        for (``full=True``).
    """

    z_final: np.ndarray
    log_ms: np.ndarray
    n_finite: np.ndarray
    Z: np.ndarray | None = None
    LOG: np.ndarray | None = None

    @property
    def mse(self) -> np.ndarray:
        """Per-run mean squared tracking error ``mean(E1^2)``."""
        return self.log_ms[:, LOG_FIELDS.index("E1")]


class CompiledController:
    """The compiled controller package, loaded with ctypes.

    Every call reads the C status code: a non-finite input raises ``ValueError`` naming the
    entry, a non-finite result :class:`ControllerFaultError`, a diverged rollout
    :class:`~srwnn.symbolic.errors.DivergenceError`; a command with a non-zero status is never
    returned.

    Parameters
    ----------
    library : pathlib.Path
        Shared library built from :func:`srwnn.numeric.codegen.sources.generate_sources` output.
    sizes : dict
        The array sizes of its header (``N_A``, ``N_Z``, ...).
    design : Design
        The design the library was generated from (``params`` is ``design.params``).
    scenario : Scenario
    digest : str
        Source hash the library was built from.
    precision : {"double", "single"}
    input_max : float
        The input range the library was generated with (``SRWNN_INPUT_MAX``).
    """

    def __init__(self, library: Path, sizes: dict[str, int], design: Design,
                 scenario: Scenario, digest: str, precision: str = "double",
                 input_max: float = INPUT_MAX) -> None:
        self.library = Path(library)
        self.input_max = float(input_max)
        self.precision = check_precision(precision)
        #: NumPy type of every buffer the C reads and writes.
        self.dtype = np.float32 if precision == "single" else np.float64
        real = ctypes.c_float if precision == "single" else ctypes.c_double
        self.sizes = dict(sizes)
        self.design = require_design(design)
        self.scenario = scenario
        self.digest = digest
        self.recurrent = sizes["N_SENS"] > 0
        self.n_aux = int(sizes.get("N_AUX", 0))
        lib = ctypes.CDLL(str(self.library))
        self._lib = lib
        n_step_args = 9 + (2 if self.recurrent else 0) + (2 if self.n_aux else 0)
        lib.srwnn_step.argtypes = [_DP] * n_step_args
        lib.srwnn_step.restype = ctypes.c_int
        lib.srwnn_sample.argtypes = [_DP, real, _DP, _DP]
        lib.srwnn_sample.restype = ctypes.c_int
        lib.srwnn_rollout.argtypes = [_DP, _DP, ctypes.c_int, _DP, _DP]
        lib.srwnn_rollout.restype = ctypes.c_int
        lib.srwnn_rollout_batch.argtypes = [
            ctypes.c_int, _DP, _DP, ctypes.c_int, _DP, _DP, _DP, _DP, _IP,
        ]
        lib.srwnn_rollout_batch.restype = ctypes.c_int

    @property
    def params(self) -> ControllerParams:
        """The gains of the design the library was generated from."""
        return self.design.params

    @property
    def n_z(self) -> int:
        """Length of the closed-loop state."""
        return self.sizes["N_Z"]

    def step(self, x: object, ref: object, A: object, mem: object, theta_u: object,
             dmem_dA: object | None = None, aux: object | None = None) -> tuple[object, ...]:
        """One controller sample, as ``controller_step_function(design)``.

        Returns
        -------
        tuple
            ``(delta, A_next, mem_next, theta_u_next)`` (floats / 1-D arrays); the recurrent
            mode takes ``dmem_dA`` (``N_mem x N_A``) and adds ``dmem_dA_next``; a controller
            with states of its own takes ``aux`` and adds ``aux_next`` last.
        """
        s, dt = self.sizes, self.dtype
        names = ("x", "ref", "A", "mem", "theta_u")
        ins = [_vector(n, v, s[k], dt) for n, v, k in zip(
            names, (x, ref, A, mem, theta_u), ("N_X", "N_REF", "N_A", "N_MEM", "N_THETA_U"),
            strict=True)]
        if self.recurrent:
            if dmem_dA is None:
                raise ValueError("dmem_dA is required in the recurrent gradient mode")
            sens = np.asarray(dmem_dA, dtype=float)
            # CasADi's column-major vec of the N_mem x N_A matrix.
            ins.append(_vector("dmem_dA", sens.reshape(s["N_MEM"], s["N_A"]).T, s["N_SENS"], dt)
                       if sens.ndim == 2 else _vector("dmem_dA", sens, s["N_SENS"], dt))
            names = (*names, "dmem_dA")
        if self.n_aux:
            if aux is None:
                raise ValueError(f"aux is required: this controller keeps {self.n_aux} "
                                 "states of its own")
            ins.append(_vector("aux", aux, self.n_aux, dt))
            names = (*names, "aux")
        outs = [np.zeros(1, dt), np.zeros(s["N_A"], dt), np.zeros(s["N_MEM"], dt),
                np.zeros(s["N_THETA_U"], dt)]
        if self.recurrent:
            outs.append(np.zeros(s["N_SENS"], dt))
        if self.n_aux:
            outs.append(np.zeros(self.n_aux, dt))
        status = self._lib.srwnn_step(*map(_ptr, ins), *map(_ptr, outs))
        check_status(status, "srwnn_step", list(zip(names, ins, strict=True)), self.input_max)
        result: list[object] = [float(outs[0][0]), *outs[1:4]]
        if self.recurrent:
            result.append(outs[4].reshape(s["N_A"], s["N_MEM"]).T.copy())
        if self.n_aux:
            result.append(outs[-1])
        return tuple(result)

    def sample(self, z: object, t: float) -> tuple[np.ndarray, np.ndarray]:
        """One closed-loop sample, as ``sampled_step_function(design, scenario)``."""
        zv = _vector("z", z, self.n_z, self.dtype)
        tv = np.asarray([t], dtype=self.dtype)
        z_next = np.zeros(self.n_z, self.dtype)
        log = np.zeros(self.sizes["N_LOG"], self.dtype)
        status = self._lib.srwnn_sample(_ptr(zv), tv[0], _ptr(z_next), _ptr(log))
        check_status(status, "srwnn_sample", [("z", zv), ("t", tv)])
        return z_next, log

    def _times(self, t: object) -> np.ndarray:
        tv = np.ascontiguousarray(np.asarray(t, dtype=float).reshape(-1), dtype=self.dtype)
        if not np.isfinite(tv).all():
            raise ValueError(f"t must be finite, got {tv[~np.isfinite(tv)][:3].tolist()!r}")
        return tv

    def rollout(self, z0: object, t: object) -> tuple[np.ndarray, np.ndarray]:
        """``len(t)`` samples from ``z0``; returns ``(Z, LOG)`` as ``rollout_function``."""
        zv = _vector("z0", z0, self.n_z, self.dtype)
        tv = self._times(t)
        n = tv.size
        Z = np.zeros((n, self.n_z), self.dtype)
        LOG = np.zeros((n, self.sizes["N_LOG"]), self.dtype)
        status = self._lib.srwnn_rollout(_ptr(zv), _ptr(tv), n, _ptr(Z), _ptr(LOG))
        if status == SRWNN_ERR_NONFINITE_OUTPUT:
            # The state went non-finite at sample k: name the first offending entry.
            k = int(np.flatnonzero(~np.isfinite(Z).all(axis=1))[0])
            i = int(np.flatnonzero(~np.isfinite(Z[k]))[0])
            names = state_names(self.design)
            name = names[i] if i < len(names) else f"z[{i}]"
            raise DivergenceError(name, float(tv[k]) + self.params.T, float(Z[k, i]),
                                  "compiled rollout: SRWNN_ERR_NONFINITE_OUTPUT")
        check_status(status, "srwnn_rollout", [("z0", zv), ("t", tv)])
        # C writes column n contiguously; the transposes are views (Fortran-ordered).
        return Z.T, LOG.T

    def rollout_batch(self, z0: object, t: object, *, full: bool = False,
                      threads: int | None = None) -> BatchRollout:
        """Roll out every row of ``z0`` (``n_batch x n_z``) over the times ``t``.

        Parameters
        ----------
        z0 : array_like
            Initial states, one per row.
        t : array_like
            Sample times (shared by all runs).
        full : bool
            Also return every trajectory and log (memory: ``8 n_batch n_steps (n_z + 10)``
            bytes).
        threads : int, optional
            Worker threads; ``os.cpu_count()`` by default.

        Returns
        -------
        BatchRollout
        """
        Z0 = np.ascontiguousarray(np.asarray(z0, dtype=float), dtype=self.dtype)
        if Z0.ndim != 2 or Z0.shape[1] != self.n_z:
            raise ValueError(f"z0 must be n_batch x {self.n_z}, got shape {Z0.shape}")
        tv = self._times(t)
        n, b, n_log = tv.size, Z0.shape[0], self.sizes["N_LOG"]
        threads = (os.cpu_count() or 1) if threads is None else require_count("threads", threads)
        dt = self.dtype
        z_final = np.zeros((b, self.n_z), dt)
        sumsq = np.zeros((b, n_log), dt)
        n_fin = np.zeros(b, dtype=np.intc)
        Z = np.zeros((b, n, self.n_z), dt) if full else None
        LOG = np.zeros((b, n, n_log), dt) if full else None

        def run(lo: int, hi: int) -> int:
            return self._lib.srwnn_rollout_batch(
                hi - lo, _ptr(Z0[lo:hi]), _ptr(tv), n,
                None if Z is None else _ptr(Z[lo:hi]),
                None if LOG is None else _ptr(LOG[lo:hi]),
                _ptr(z_final[lo:hi]), _ptr(sumsq[lo:hi]), _ptr(n_fin[lo:hi]),
            )

        bounds = np.linspace(0, b, min(threads, max(b, 1)) + 1).astype(int)
        chunks = [(int(lo), int(hi)) for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)
                  if hi > lo]
        if len(chunks) <= 1:
            statuses = [run(lo, hi) for lo, hi in chunks]
        else:
            with ThreadPoolExecutor(len(chunks)) as pool:
                statuses = list(pool.map(lambda c: run(*c), chunks))
        for status in statuses:
            check_status(status, "srwnn_rollout_batch", [("z0", Z0), ("t", tv)])
        return BatchRollout(
            z_final=z_final, log_ms=sumsq / max(n, 1), n_finite=n_fin.astype(int),
            Z=None if Z is None else Z.transpose(0, 2, 1).copy(),
            LOG=None if LOG is None else LOG.transpose(0, 2, 1).copy(),
        )

    def external(self, name: str = "srwnn_casadi_step") -> ca.Function:
        """The generated CasADi function ``name`` loaded back with ``casadi.external``."""
        if name not in ("srwnn_casadi_step", "srwnn_casadi_sample"):
            raise ValueError(
                f"name must be 'srwnn_casadi_step' or 'srwnn_casadi_sample', got {name!r}"
            )
        return ca.external(name, str(self.library))
