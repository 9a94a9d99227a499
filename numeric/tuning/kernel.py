"""The compiled kernel of ``srwnn tune``: batched rollouts with the gains as run-time inputs.

The product C of :mod:`srwnn.numeric.codegen.sources` bakes the gains into the code, so every
candidate of a search would cost a code generation and a compile (0.5-0.9 s at N_w = 1,
measured) against about a millisecond of rollouts. This kernel is the same closed-loop sample
(:func:`srwnn.numeric.simulate.rollout.sampled_step_function`: controller, eq. (24), the derived
laws
(25)-(26), ``substeps`` RK4 plant steps) with the searched gains kept as CasADi symbols and
made an input ``p``; one library then serves every candidate, and a Dask worker builds it
once (:func:`load_kernel`, a per-process dict keyed by the source hash on top of the
on-disk compile cache). A test proves the kernel equal to the product sample at fixed gains.

The C source travels as text inside a :class:`KernelSpec` (about 40 kB at N_w = 1), so a
worker on another machine compiles it itself; a ``ctypes`` library cannot be pickled.
"""

from __future__ import annotations

import ctypes
import dataclasses
import hashlib
import os
import tempfile
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import casadi as ca
import numpy as np

from srwnn.numeric.codegen.compile import cache_dir, compile_cached
from srwnn.numeric.codegen.sources import (
    CODEGEN_OPTIONS,
    cse_function,
    silence_unused_parameters,
)
from srwnn.numeric.simulate.divergence import DIVERGENCE_BOUND
from srwnn.numeric.simulate.measurement import EXACT, Measurement, as_measurement
from srwnn.numeric.simulate.rollout import LOG_FIELDS, close_the_loop
from srwnn.numeric.state import RNG_STATE, state_layout, state_names
from srwnn.symbolic.controller import controller_graph
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.params import FIELDS
from srwnn.symbolic.scenarios.catalog import Scenario

#: Name of the generated parametric sample function.
SAMPLE_NAME = "srwnn_tune_sample"

#: Columns of the kernel's per-run output; the ``_settled`` ones count only the samples from
#: the run's settling sample on (the comparison's metrics, :mod:`srwnn.numeric.compare`).
OUT_FIELDS = ("sum_E1_sq", "rudder_tv", "n_finite", "max_abs_delta", "max_abs_A_first_half",
              "max_abs_A_second_half", "max_abs_theta_u_first_half",
              "max_abs_theta_u_second_half", "sum_E1_sq_settled", "max_abs_E1_settled",
              "rudder_tv_settled", "n_saturated_settled")


@dataclass(frozen=True)
class KernelSpec:
    """Everything a worker needs to build the kernel: picklable, no ctypes inside.

    Attributes
    ----------
    digest : str
        SHA-256 of ``source`` (the per-process and on-disk cache key).
    source : str
        The complete C file (CasADi's sample and the batch driver).
    names : tuple of str
        The gains in ``p``, in order.
    n_z : int
        Length of the closed-loop state.
    measurement : Measurement
        The runs' sensor effects (part of the graph).
    """

    digest: str
    source: str
    names: tuple[str, ...]
    n_z: int
    measurement: Measurement = EXACT

    @property
    def n_p(self) -> int:
        """Number of run-time gains."""
        return len(self.names)


def symbolic_params_design(design: Design, names: tuple[str, ...]) -> tuple[Design, ca.SX]:
    """``design`` with the gains ``names`` replaced by CasADi symbols; and those symbols.

    A name is a :class:`ControllerParams` field (K1, K2, lambda1, lambda2, beta, ...), a
    setting of the design's modification (sigma1, sigma2 of the sigma- and e-modification)
    or a setting of its law (the integral law's integral_gain).
    The controller graph, the law (eq. 24), the derivation of eqs. (25)-(26) and the
    modification's rates take symbolic values (the proofs use them); the params and the
    modification validate numbers, so the symbols are written into validated copies past
    their frozen guard. The object never leaves this module: it only builds a graph.

    Raises
    ------
    ValueError
        Naming a name that is neither a params field nor a setting of the modification.
    """
    design = require_design(design)
    params = dataclasses.replace(design.params)
    modification = dataclasses.replace(design.modification)
    law = dataclasses.replace(design.law)
    settings = modification.settings()
    syms = []
    for name in names:
        if name in FIELDS:
            owner = params
        elif name in settings:
            owner = modification
        elif name in law.settings():
            owner = law
        else:
            raise ValueError(f"names: {name!r} is neither a ControllerParams field nor a "
                             f"setting of the {modification.name!r} modification (settings: "
                             f"{', '.join(settings) or 'none'}) or of the {law.name!r} law")
        sym = ca.SX.sym(name)
        object.__setattr__(owner, name, sym)  # a graph-only copy (see the docstring)
        syms.append(sym)
    return (dataclasses.replace(design, params=params, modification=modification, law=law),
            ca.vertcat(*syms))


def parametric_sample_function(design: Design, scenario: Scenario,
                               names: tuple[str, ...],
                               measurement: Measurement | None = None) -> ca.Function:
    """``(z, t, p) -> (z_next, log)``: one closed-loop sample with the gains ``p`` as input.

    The same composition as :func:`srwnn.numeric.simulate.rollout.sampled_step_function` (which
    declares only ``z``, ``t`` as inputs and so cannot keep a gain free).
    """
    sym_design, p = symbolic_params_design(design, names)
    graph = controller_graph(sym_design)
    s, law = graph.symbols, graph.law
    sig = {"delta": law.delta, "delta_unsat": law.delta_unsat, "mem_next": graph.mem_next,
           "Omega_hat": graph.omega_hat, "E1": law.E1, "E2": law.E2,
           "delta_u_hat": law.delta_u_hat, "A_next": graph.A_next,
           "theta_u_next": graph.theta_u_next}
    ins = [s.x, s.ref, s.A, s.mem, s.theta_u] + ([s.dmem_dA] if s.dmem_dA is not None else [])
    if s.dmem_dA is not None:
        sig["dmem_dA_next"] = ca.vec(graph.dmem_dA_next)
    if s.aux is not None:
        ins.append(s.aux)
        sig["aux_next"] = graph.aux_next
    ctrl = ca.Function("tune_controller", [*ins, p], list(sig.values()),
                       [f"i{i}" for i in range(len(ins) + 1)], list(sig))
    z = ca.SX.sym("z", state_layout(design, measurement).size)
    t = ca.SX.sym("t")
    z_next, log = close_the_loop(
        design, scenario, design.plant, z, t,
        lambda y, ref, rest: dict(zip(ctrl.name_out(), ctrl(y, ref, *rest, p), strict=True)),
        measurement=measurement)
    f = ca.Function(SAMPLE_NAME, [z, t, p], [z_next, log], ["z", "t", "p"],
                    ["z_next", "log"])
    return cse_function(f)


def _work_defines(f: ca.Function) -> str:
    # C has no zero-length arrays: every work size is at least 1.
    sizes = {"SZ_ARG": f.sz_arg(), "SZ_RES": f.sz_res(), "SZ_IW": f.sz_iw(), "SZ_W": f.sz_w()}
    return "\n".join(f"#define TUNE_{k} {max(int(v), 1)}" for k, v in sizes.items())


def kernel_spec(design: Design, scenario: Scenario, names: tuple[str, ...],
                measurement: Measurement | None = None) -> KernelSpec:
    """Generate the kernel's C source for ``design`` and ``scenario`` (gains ``names`` free).

    Returns
    -------
    KernelSpec
    """
    names = tuple(names)
    meas = as_measurement(measurement)
    f = parametric_sample_function(design, scenario, names, meas)
    with tempfile.TemporaryDirectory(prefix="srwnn-tune-") as tmp:
        opts = dict(CODEGEN_OPTIONS, with_header=False)
        gen = ca.CodeGenerator("srwnn_tune.c", opts)
        gen.add(f)
        gen.generate(str(tmp) + "/")
        casadi_c = (Path(tmp) / "srwnn_tune.c").read_text()
    layout = state_layout(design, meas)
    n_z, sl = layout.size, layout.slices
    rng = state_names(design, meas).index(RNG_STATE) if meas.noise_r > 0 else -1
    defines = "\n".join([
        f"#define TUNE_N_OUT {len(OUT_FIELDS)}",
        f"#define TUNE_A_LO {sl['A'].start}", f"#define TUNE_A_HI {sl['A'].stop}",
        f"#define TUNE_TH_LO {sl['theta_u'].start}", f"#define TUNE_TH_HI {sl['theta_u'].stop}",
        f"#define TUNE_N_Z {n_z}", f"#define TUNE_N_LOG {len(LOG_FIELDS)}",
        f"#define TUNE_N_P {len(names)}",
        f"#define TUNE_LOG_E1 {LOG_FIELDS.index('E1')}",
        f"#define TUNE_LOG_DELTA {LOG_FIELDS.index('delta')}",
        f"#define TUNE_LOG_SAT {LOG_FIELDS.index('saturated')}",
        f"#define TUNE_RNG {rng}", _work_defines(f)])
    driver = resources.files("srwnn.numeric.codegen").joinpath(
        "csrc", "srwnn_tune_driver.c").read_text()
    source = "\n".join([silence_unused_parameters(casadi_c), defines, driver])
    digest = hashlib.sha256(source.encode()).hexdigest()
    return KernelSpec(digest=digest, source=source, names=names, n_z=n_z, measurement=meas)


class Kernel:
    """A loaded kernel library (one per process per digest: see :func:`load_kernel`)."""

    def __init__(self, spec: KernelSpec, library: Path) -> None:
        self.spec = spec
        self.library = library
        lib = ctypes.CDLL(str(library))
        vp = ctypes.c_void_p
        lib.srwnn_tune_batch.argtypes = [ctypes.c_int, vp, vp, vp, ctypes.c_int,
                                         ctypes.c_double, ctypes.c_int, vp]
        lib.srwnn_tune_batch.restype = ctypes.c_int
        self._lib = lib

    def run(self, z0: np.ndarray, p: np.ndarray, t: np.ndarray,
            bound: float = DIVERGENCE_BOUND, settle: int = 0) -> np.ndarray:
        """Roll out each row of ``z0`` with the gains of the same row of ``p``.

        ``settle`` is the first sample the ``_settled`` outputs count (the rudder's total
        variation between settled samples, as the comparison's metrics count it).

        Returns
        -------
        numpy.ndarray
            ``n_batch x len(OUT_FIELDS)``: the :data:`OUT_FIELDS` of each run.
        """
        Z0 = np.ascontiguousarray(z0, dtype=float)
        P = np.ascontiguousarray(p, dtype=float)
        tv = np.ascontiguousarray(t, dtype=float).reshape(-1)
        if Z0.ndim != 2 or Z0.shape[1] != self.spec.n_z:
            raise ValueError(f"z0 must be n_batch x {self.spec.n_z}, got shape {Z0.shape}")
        if P.shape != (Z0.shape[0], self.spec.n_p):
            raise ValueError(f"p must be {Z0.shape[0]} x {self.spec.n_p}, got {P.shape}")
        if not (np.isfinite(P).all() and np.isfinite(Z0).all()):
            raise ValueError("z0 and p must be finite")
        if isinstance(settle, bool) or not isinstance(settle, (int, np.integer)) or not (
                0 <= settle <= tv.size):
            raise ValueError(f"settle must be a sample index in [0, {tv.size}], got {settle!r}")
        out = np.zeros((Z0.shape[0], len(OUT_FIELDS)))
        rc = self._lib.srwnn_tune_batch(Z0.shape[0], Z0.ctypes.data, P.ctypes.data,
                                        tv.ctypes.data, tv.size, float(bound), int(settle),
                                        out.ctypes.data)
        if rc != 0:  # pragma: no cover - the arguments were checked above
            raise RuntimeError(f"srwnn_tune_batch returned {rc}")
        return out


#: Kernels loaded in this process, by source digest (a Dask worker keeps its own).
_LOADED: dict[str, Kernel] = {}

#: ``load_kernel`` calls and library loads in this process (a test reads them on workers).
_STATS = {"calls": 0, "loads": 0}


def load_kernel(spec: KernelSpec) -> Kernel:
    """The loaded kernel of ``spec``: compiled (disk-cached) and loaded once per process."""
    _STATS["calls"] += 1
    kern = _LOADED.get(spec.digest)
    if kern is not None:
        return kern
    src_dir = cache_dir() / f"tune-src-{spec.digest[:16]}"
    src_dir.mkdir(parents=True, exist_ok=True)
    path = src_dir / "srwnn_tune.c"
    if not path.is_file() or path.read_text() != spec.source:
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(spec.source)
        os.replace(tmp, path)
    library = compile_cached([path], name="srwnn_tune")
    kern = Kernel(spec, library)
    _STATS["loads"] += 1
    _LOADED[spec.digest] = kern
    return kern


def load_stats() -> dict[str, object]:
    """This process's kernels: digests loaded, ``load_kernel`` calls, library loads.

    How a test sees that a worker builds each kernel once however many tasks it runs.
    """
    return {"digests": sorted(_LOADED), **_STATS}
