"""Exercise the safety contract of a package's ``srwnn_step`` (a part of ``srwnn check-package``).

The contract (``srwnn_controller.h``): an input that is NaN, +-Inf or outside the input range
gives status 1 or 3; a result that is not finite gives 2, one outside the range (or a command
beyond the rudder limit) 4; and every refusal writes the safe output, ``delta = 0`` and the
state held. A status-0 command is finite and within the limit.

The output half cannot be reached from the inputs alone for most designs: with a finite rudder
limit CasADi's ``fmin``/``fmax`` turn even a NaN command into a finite one, and inside the
input range the paper's step overflows only through a near-zero dilation, which shows in
``A_next`` as well, so deleting the check of ``delta`` (issue 20, hole 3) changed nothing
any input could see. So the check is exercised in two ways:

1. **fault injection**: the package's own source, with the call of the CasADi step inside
   ``srwnn_step`` routed through a shim that overwrites one entry of one output (NaN, +-Inf,
   or a finite value beyond the limit) after the real computation, compiled in a scratch
   folder; finite, in-range inputs. Every output and both ends of every buffer;
2. **inputs**: NaN, +-Inf and outside-range entries in each input buffer (status 1 and 3),
   entries exactly at the range's edge (admitted), and a seeded set of in-range inputs built
   from the edges (0, the smallest subnormal, +-input_max) on which the step may overflow
   internally: each answer must be status 0 with a sane command, or 2/4 with the safe output.

Everything runs from the regenerated C and the manifest; no design is needed.
"""

from __future__ import annotations

import ctypes
import math
import tempfile
from pathlib import Path

import numpy as np

from srwnn.numeric.codegen.compile import compile_cached
from srwnn.numeric.codegen.sources import BASENAME, graph_sizes
from srwnn.numeric.codegen.spec import PackageSpec
from srwnn.numeric.codegen.status import (
    SRWNN_ERR_INPUT_RANGE,
    SRWNN_ERR_NONFINITE_INPUT,
    SRWNN_ERR_NONFINITE_OUTPUT,
    SRWNN_ERR_OUTPUT_RANGE,
    SRWNN_OK,
)

#: The call the shim intercepts (as the template writes it inside srwnn_step).
CASADI_CALL = "srwnn_casadi_step(arg, res, iw, w, 0)"
#: In-range inputs built from the range's edges.
N_EDGE_CASES = 256

_SHIM = """
/* ---- check-package fault injection (scratch copy only, never in a package) ---- */
static int srwnn_fault_output = -1, srwnn_fault_entry = 0;
static double srwnn_fault_value = 0;
void srwnn_fault_set(int output, int entry, double value) {
  srwnn_fault_output = output;
  srwnn_fault_entry = entry;
  srwnn_fault_value = value;
}
static int srwnn_fault_step(const casadi_real** arg, casadi_real** res, casadi_int* iw,
    casadi_real* w, int mem) {
  int flag = srwnn_casadi_step(arg, res, iw, w, mem);
  if (srwnn_fault_output >= 0) res[srwnn_fault_output][srwnn_fault_entry] =
      (casadi_real)srwnn_fault_value;
  return flag;
}

"""


def instrument(source: str) -> str:
    """``source`` with the CasADi call inside ``srwnn_step`` routed through the shim.

    Raises
    ------
    ValueError
        If ``srwnn_step`` or its CasADi call is not where the template puts them.
    """
    start = source.find("\nint srwnn_step(")
    call = source.find(CASADI_CALL, start)
    end = source.find("\n}\n", start)
    if start < 0 or not start < call < end:
        raise ValueError(f"srwnn_step does not call {CASADI_CALL} where the template does")
    routed = source[:call] + CASADI_CALL.replace("srwnn_casadi_step", "srwnn_fault_step") \
        + source[call + len(CASADI_CALL):]
    return routed[:start + 1] + _SHIM + routed[start + 1:]


class _Harness:
    """The instrumented library and the buffers of one call."""

    def __init__(self, library: Path, spec: PackageSpec) -> None:
        self.sizes = graph_sizes(spec.step, spec.sample)
        self.dtype = np.float32 if spec.precision == "single" else np.float64
        self.lib = ctypes.CDLL(str(library))
        s = self.sizes
        # srwnn_step's buffers in the header's order: the recurrent gradient's sensitivity
        # and the controller's own states (a law structure's, a kept rudder command) are
        # there only when the design has them (a call with fewer pointers reads garbage)
        optional = [(k, n) for k, n in (("dmem_dA", s["N_SENS"]), ("aux", s["N_AUX"])) if n]
        self.in_names = ["x", "ref", "A", "mem", "theta_u"] + [k for k, _ in optional]
        self.in_sizes = [s["N_X"], s["N_REF"], s["N_A"], s["N_MEM"], s["N_THETA_U"]] + [
            n for _, n in optional]
        self.out_names = ["delta", "A_next", "mem_next", "theta_u_next"] + [
            f"{k}_next" for k, _ in optional]
        self.out_sizes = [1, *self.in_sizes[2:]]
        self.lib.srwnn_step.restype = ctypes.c_int
        self.lib.srwnn_step.argtypes = [ctypes.c_void_p] * (len(self.in_names) * 2 - 1)
        self.lib.srwnn_fault_set.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_double]

    def call(self, ins: list[np.ndarray], fault: tuple[int, int, float] | None = None
             ) -> tuple[int, list[np.ndarray]]:
        # one entry at least: an empty buffer (a memoryless network's mem) is not NULL
        arrs = [np.concatenate([np.asarray(a, dtype=self.dtype).ravel(),
                                np.zeros(1, self.dtype)]) for a in ins]
        outs = [np.full(max(n, 1), 7, dtype=self.dtype) for n in self.out_sizes]
        self.lib.srwnn_fault_set(*(fault or (-1, 0, 0.0)))
        status = self.lib.srwnn_step(*[a.ctypes.data for a in arrs + outs])
        self.lib.srwnn_fault_set(-1, 0, 0.0)
        return status, [o[:n] for o, n in zip(outs, self.out_sizes, strict=True)]


def _safe(ins: list[np.ndarray], outs: list[np.ndarray]) -> bool:
    """The documented safe output: delta = +0 and every state output a copy of its input."""
    delta = float(outs[0][0])
    held = all(np.array_equal(o, i.astype(o.dtype), equal_nan=True)
               for o, i in zip(outs[1:], ins[2:], strict=True))
    return delta == 0.0 and math.copysign(1.0, delta) > 0 and held


def _baseline(spec: PackageSpec, h: _Harness) -> list[np.ndarray]:
    """Finite, in-range inputs the step answers with status 0: the package's initial state
    (example_main's weights), at rest on a zero reference."""
    s, z0 = h.sizes, np.asarray(spec.z0, dtype=float)
    i = s["N_PLANT"]
    state = []
    for n in h.in_sizes[2:]:
        state.append(z0[i:i + n])
        i += n
    return [np.zeros(s["N_X"]), np.zeros(s["N_REF"]), *state]


def check_step_contract(source: str, header: str, spec: PackageSpec, failures: list[str],
                        passed: list[str]) -> None:
    """Run the exercises of the module docstring on ``source``; append what held or failed."""
    try:
        instrumented = instrument(source)
    except ValueError as exc:
        failures.append(f"C step contract: cannot instrument the step ({exc})")
        return
    with tempfile.TemporaryDirectory(prefix="srwnn-contract-") as tmp:
        (Path(tmp) / f"{BASENAME}.c").write_text(instrumented)
        (Path(tmp) / f"{BASENAME}.h").write_text(header)
        lib = compile_cached([Path(tmp) / f"{BASENAME}.c", Path(tmp) / f"{BASENAME}.h"],
                             name=f"{BASENAME}-contract-{spec.precision}")
    h = _Harness(lib, spec)
    base = _baseline(spec, h)
    status, outs = h.call(base)
    if status != SRWNN_OK:
        failures.append(f"C step contract: the step refuses the package's own initial state "
                        f"at rest (status {status}); nothing else was exercised")
        return
    # as the C has it: the rudder limit (or the range) in the package's precision
    limit = float(np.asarray(min(spec.info.delta_max, spec.input_max), dtype=h.dtype))
    bad = _faults(h, base, limit, spec.input_max) + _inputs(h, base, spec.input_max)
    edges, counts = _edges(h, base, limit, spec.input_max)
    bad += edges
    for line in bad[:8]:
        failures.append(f"C step contract: {line}")
    if len(bad) > 8:
        failures.append(f"C step contract: {len(bad) - 8} more violations")
    if not bad:
        passed.append(
            "C step contract: NaN, +-Inf and out-of-range values injected into every output "
            "of the CasADi step give status 2/4 and the safe output; the same in every input "
            "give status 1/3; " + f"{N_EDGE_CASES} in-range edge inputs: "
            + ", ".join(f"{n} x status {k}" for k, n in sorted(counts.items()))
            + " (every status-0 command finite and within the limit)")


def _faults(h: _Harness, base: list[np.ndarray], limit: float, input_max: float) -> list[str]:
    bad = []
    for k, (name, n) in enumerate(zip(h.out_names, h.out_sizes, strict=True)):
        big = 2 * (limit if k == 0 else input_max)
        for entry in sorted({0, n - 1}) if n else ():
            for value, want in ((math.nan, SRWNN_ERR_NONFINITE_OUTPUT),
                                (math.inf, SRWNN_ERR_NONFINITE_OUTPUT),
                                (-math.inf, SRWNN_ERR_NONFINITE_OUTPUT),
                                (big, SRWNN_ERR_OUTPUT_RANGE)):
                status, outs = h.call(base, (k, entry, value))
                if status != want or not _safe(base, outs):
                    bad.append(f"{name}[{entry}] = {value:g} injected after the CasADi step: "
                               f"status {status} (want {want}), delta = "
                               f"{float(outs[0][0])!r}"
                               + ("" if _safe(base, outs) else ", not the safe output"))
    return bad


def _inputs(h: _Harness, base: list[np.ndarray], input_max: float) -> list[str]:
    bad = []
    for k, (name, n) in enumerate(zip(h.in_names, h.in_sizes, strict=True)):
        for entry in sorted({0, n - 1}) if n else ():
            for value, want in ((math.nan, SRWNN_ERR_NONFINITE_INPUT),
                                (math.inf, SRWNN_ERR_NONFINITE_INPUT),
                                (-math.inf, SRWNN_ERR_NONFINITE_INPUT),
                                (2 * input_max, SRWNN_ERR_INPUT_RANGE),
                                (-2 * input_max, SRWNN_ERR_INPUT_RANGE),
                                (input_max, None), (-input_max, None)):
                ins = [b.copy() for b in base]
                ins[k][entry] = value
                status, outs = h.call(ins)
                if want is None:
                    ok = status not in (SRWNN_ERR_NONFINITE_INPUT, SRWNN_ERR_INPUT_RANGE)
                else:
                    ok = status == want and _safe(ins, outs)
                if not ok:
                    bad.append(f"{name}[{entry}] = {value:g}: status {status} "
                               f"(want {'not 1 or 3' if want is None else want}), delta = "
                               f"{float(outs[0][0])!r}")
    return bad


def _edges(h: _Harness, base: list[np.ndarray], limit: float, input_max: float
           ) -> tuple[list[str], dict[int, int]]:
    rng = np.random.default_rng(20)
    tiny = float(np.finfo(h.dtype).smallest_subnormal)
    choices = np.array([0.0, tiny, -tiny, input_max, -input_max])
    bad, counts = [], {}
    for _ in range(N_EDGE_CASES):
        ins = []
        for b in base:
            v = b.astype(float).copy()
            hit = rng.uniform(size=v.size) < 0.3
            v[hit] = rng.choice(choices, size=int(hit.sum()))
            ins.append(v)
        status, outs = h.call(ins)
        counts[status] = counts.get(status, 0) + 1
        if status == SRWNN_OK:
            ok = abs(float(outs[0][0])) <= limit and all(
                np.all(np.abs(o) <= input_max) for o in outs[1:])
        else:
            ok = status in (SRWNN_ERR_NONFINITE_OUTPUT, SRWNN_ERR_OUTPUT_RANGE) \
                and _safe(ins, outs)
        if not ok and len(bad) < 3:
            bad.append(f"an in-range input gave status {status} with delta = "
                       f"{float(outs[0][0])!r}" + ("" if status else " (a status-0 command "
                                                   "or state outside the contract)"))
    return bad, counts
