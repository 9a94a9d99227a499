"""Generate the self-contained C controller package with CasADi's code generator.

The package (``srwnn_controller.c/.h``, ``example_main.c``, ``Makefile``, ``README.md``) holds

* the controller step of :func:`srwnn.symbolic.controller.controller_step_function`
  (eqs. (6)-(9), (24), one Euler step of (25)-(26)),
* one closed-loop sample of :func:`srwnn.numeric.simulate.rollout.sampled_step_function`
(controller
  plus ``substeps`` RK4 plant steps with the rudder held),
* typed wrappers around both, and an N-sample rollout (single and batched) that loops the
  sample in C with caller-provided buffers.

The CasADi part is generated from the same graphs the Python side evaluates (common
subexpressions eliminated, double precision); nothing here restates an equation. There is no
``malloc`` and no CasADi runtime: the work vectors are fixed-size locals whose sizes are known
at generation time.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
import tempfile
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from string import Template

import casadi as ca
import numpy as np

from srwnn.numeric.codegen.precision import C_TYPE, check_precision, to_single
from srwnn.numeric.simulate.rollout import LOG_FIELDS, sampled_step_function
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import N_INPUTS, controller_step_function
from srwnn.symbolic.design import Design, as_design
from srwnn.symbolic.errors import CompilationError
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.model import N_THETA_U
from srwnn.symbolic.scenarios.catalog import Scenario, paper_scenario

#: Base name of the generated controller source and header.
BASENAME = "srwnn_controller"

#: Marker written into every package directory; its presence means "srwnn wrote this".
MANIFEST = "srwnn_manifest.json"

#: Default input range of ``srwnn_step``: every input and state entry within +-1e6
#: (docs/c-controller.md, "Input range", says why this value).
INPUT_MAX = 1e6

#: Files of a package, in the order they are written.
PACKAGE_FILES = (f"{BASENAME}.c", f"{BASENAME}.h", "example_main.c", "Makefile", "README.md")

#: CasADi code-generator options: plain C99, double, no memory objects, no main, no mex.
CODEGEN_OPTIONS: dict[str, object] = {
    "with_header": True,
    "casadi_real": "double",
    "with_mem": False,
    "main": False,
    "mex": False,
    "cpp": False,
    "verbose": False,
    "indent": 2,
}

# A C function definition whose parameters may go unused (CasADi's checkout/release, the
# ``iw``/``w``/``mem`` arguments of SX bodies): -Wextra warns about those.
_DEF_RE = re.compile(
    r"^(?P<head>(?:static |CASADI_SYMBOL_EXPORT )?[A-Za-z_][\w \*]*?\b(?P<name>\w+))"
    r"\((?P<params>[^()]*)\)\s*\{\s*$"
)


def cse_function(f: ca.Function, name: str | None = None) -> ca.Function:
    """Rebuild an SX Function with CasADi's common-subexpression elimination switched on."""
    syms = f.sx_in()
    outs = f.call(syms)
    return ca.Function(
        name or f.name(), syms, outs, f.name_in(), f.name_out(), {"cse": True}
    )


def sample_function(design: Design, scenario: Scenario) -> tuple[ca.Function, str]:
    """The closed-loop sample the C is generated from (CSE on) and its graph kind (``"SX"``)."""
    # The sample inlines the controller once and the plant ``substeps`` times; as flat SX it
    # is about 340 kB of C at N_w = 64, which gcc -O3 compiles in ~4 s (measured).
    sample = cse_function(sampled_step_function(design, scenario), "srwnn_casadi_sample")
    return sample, "SX"


def silence_unused_parameters(source: str) -> str:
    """Reference every parameter of every multi-line function definition once.

    CasADi's generated bodies ignore some of their standard arguments (``iw``, ``w``,
    ``mem``); ``-Wextra`` reports each. A ``(void)`` use is the portable C fix.
    """
    out = []
    for line in source.splitlines():
        out.append(line)
        m = _DEF_RE.match(line)
        if m is None or m.group("params").strip() in ("", "void"):
            continue
        names = []
        for param in m.group("params").split(","):
            tok = re.findall(r"\w+", param)
            if tok:
                names.append(tok[-1])
        if names:
            out.append("  " + " ".join(f"(void){n};" for n in names))
    return "\n".join(out) + "\n"


def _work_sizes(casadi_h: str, name: str) -> tuple[int, int]:
    """``(sz_iw, sz_w)`` that CasADi's generated header declares for ``name``, at least 1.

    C has no zero-length arrays, hence the floor of 1.

    Raises
    ------
    CompilationError
        The header does not declare them (an unexpected CasADi version).
    """
    sizes = []
    for what in ("IW", "W"):
        m = re.search(rf"^#define {name}_SZ_{what} (\d+)\s*$", casadi_h, re.MULTILINE)
        if m is None:
            raise CompilationError(f"CasADi's generated header does not define {name}_SZ_{what}")
        sizes.append(max(int(m.group(1)), 1))
    return sizes[0], sizes[1]


def template(name: str) -> Template:
    """The package template ``name`` (``templates/`` of this room)."""
    text = resources.files("srwnn.numeric.codegen").joinpath("templates", name).read_text()
    return Template(text)


def controller_graphs(design: Design, scenario: Scenario) -> tuple[ca.Function, ca.Function]:
    """``(step, sample)``: the two CasADi Functions the C is generated from (CSE on)."""
    step = cse_function(controller_step_function(design), "srwnn_casadi_step")
    return step, sample_function(design, scenario)[0]


def check_input_max(value: object, precision: str = "double") -> float:
    """The input range of ``srwnn_step``, validated and rounded to the C's type.

    Raises
    ------
    ValueError
        Naming ``input_max``, unless a finite number > 0 that the precision can hold.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"input_max must be a number, got {value!r}")
    out = float(value)
    if not (math.isfinite(out) and out > 0):
        raise ValueError(f"input_max must be a finite number > 0, got {value!r}")
    if check_precision(precision) == "single":
        tiny, huge = float(np.finfo(np.float32).tiny), float(np.finfo(np.float32).max)
        if not tiny <= out <= huge:
            raise ValueError(f"input_max must be within single precision's range, got {value!r}")
        out = float(np.float32(out))
    return out


@dataclass(frozen=True)
class SourceInfo:
    """What the C records of its design besides the graphs (header comment and macros).

    Attributes
    ----------
    n_wavelets : int
        ``SRWNN_N_W``.
    params, scenario, design : dict
        ``ControllerParams.to_dict()``, :func:`scenario_dict`, :func:`design_summary`.
    """

    n_wavelets: int
    params: dict
    scenario: dict
    design: dict

    @property
    def delta_max(self) -> float:
        """The rudder limit of the step (``inf``: none)."""
        value = self.params["delta_max"]
        return math.inf if value == "inf" else float(value)


def source_info(design: Design, scenario: Scenario) -> SourceInfo:
    """The :class:`SourceInfo` of ``design`` in ``scenario``."""
    summary = design_summary(design)
    return SourceInfo(n_wavelets=summary["n_wavelets"], params=design.params.to_dict(),
                      scenario=scenario_dict(scenario), design=summary)


def graph_sizes(step: ca.Function, sample: ca.Function) -> dict[str, int]:
    """The array sizes of the header, read off the step's and the sample's inputs.

    Raises
    ------
    ValueError
        If the Functions do not have the step's and the sample's signatures.
    """
    if step.n_in() not in (5, 6) or step.n_out() != step.n_in() - 1:
        raise ValueError(f"step: expected 5 or 6 inputs and one output fewer, got "
                         f"{step.n_in()} -> {step.n_out()}")
    if sample.n_in() != 2 or sample.n_out() != 2 or sample.nnz_out(1) != len(LOG_FIELDS):
        raise ValueError("sample: expected (z, t) -> (z_next, log) with a "
                         f"{len(LOG_FIELDS)}-entry log")
    sizes = {"N_X": step.nnz_in(0), "N_REF": step.nnz_in(1), "N_A": step.nnz_in(2),
             "N_MEM": step.nnz_in(3), "N_THETA_U": step.nnz_in(4),
             "N_SENS": step.nnz_in(5) if step.n_in() == 6 else 0, "N_Z": sample.nnz_in(0),
             "N_LOG": sample.nnz_out(1)}
    sizes["N_PLANT"] = sizes["N_Z"] - sum(sizes[k] for k in ("N_A", "N_MEM", "N_THETA_U",
                                                              "N_SENS"))
    if (sizes["N_X"], sizes["N_REF"], sizes["N_THETA_U"]) != (N_INPUTS, 3, N_THETA_U) \
            or sizes["N_PLANT"] < 1:
        raise ValueError(f"step and sample sizes do not fit together: {sizes}")
    return sizes


def generate_sources(
    params: Design | ControllerParams | None = None, scenario: Scenario | None = None,
    precision: str = "double", input_max: float = INPUT_MAX,
) -> tuple[str, str, dict[str, int], str]:
    """Generate the controller C source and header as strings (no files are left behind).

    Parameters
    ----------
    params : Design or ControllerParams, optional
        The design; ``paper_design()`` by default.
    scenario : Scenario, optional
        The closed loop the sample and rollout integrate; the paper scenario by default.
    precision : {"double", "single"}
        The arithmetic of the C (:mod:`srwnn.numeric.codegen.precision`).
    input_max : float
        The input range of ``srwnn_step`` (:data:`INPUT_MAX`, docs/c-controller.md).

    Returns
    -------
    source, header : str
    sizes : dict
        The array sizes the header defines (see :class:`CPackage`).
    sample_graph : {"SX", "MX"}
    """
    design = as_design(params)
    scenario = paper_scenario() if scenario is None else scenario
    step, sample = controller_graphs(design, scenario)
    source, header, sizes, graph = sources_from_graphs(
        step, sample, source_info(design, scenario), precision, input_max)
    sl = state_layout(design)
    if (sizes["N_A"], sizes["N_MEM"], sizes["N_PLANT"]) != (sl.n_A, sl.n_mem, sl.n_x):
        raise CompilationError(f"the graphs' sizes {sizes} disagree with the design's state "
                               f"layout (n_A = {sl.n_A}, n_mem = {sl.n_mem}, n_x = {sl.n_x})")
    return source, header, sizes, graph


def sources_from_graphs(step: ca.Function, sample: ca.Function, info: SourceInfo,
                        precision: str = "double", input_max: float = INPUT_MAX
                        ) -> tuple[str, str, dict[str, int], str]:
    """The C source and header of the two Functions alone (as :func:`generate_sources`).

    ``srwnn check-package`` regenerates a package's C this way from the Functions its
    manifest carries (``Function.serialize()``), so it needs no design to do it.
    """
    precision = check_precision(precision)
    input_max = check_input_max(input_max, precision)
    real = C_TYPE[precision]
    sizes = graph_sizes(step, sample)
    recurrent = sizes["N_SENS"] > 0
    with tempfile.TemporaryDirectory(prefix="srwnn-cg-") as tmp:
        gen = ca.CodeGenerator(f"{BASENAME}.c", {**CODEGEN_OPTIONS, "casadi_real": real})
        gen.add(step)
        gen.add(sample)
        # CasADi writes into the current directory only when given a bare name.
        gen.generate(str(tmp) + "/")
        casadi_c = (Path(tmp) / f"{BASENAME}.c").read_text()
        casadi_h = (Path(tmp) / f"{BASENAME}.h").read_text()
    if precision == "single":
        casadi_c = to_single(casadi_c)
    # The generated C keeps SX temporaries in locals and declares its own (usually zero) work
    # sizes; the VM's sz_w() (34 doubles at N_w = 1, 1042 at N_w = 64) would only waste stack.
    work = {}
    for key, f in (("STEP", step), ("SAMPLE", sample)):
        work[f"{key}_SZ_IW"], work[f"{key}_SZ_W"] = _work_sizes(casadi_h, f.name())
    fields: dict[str, object] = dict(sizes)
    fields.update(work)
    fields["N_W"] = info.n_wavelets
    fields["RECURRENT"] = int(recurrent)
    fields["LOG_DEFINES"] = "\n".join(
        f"#define SRWNN_LOG_{name.upper()} {i}" for i, name in enumerate(LOG_FIELDS)
    )
    fields["LOG_FIELDS"] = ", ".join(LOG_FIELDS)
    fields["PARAMS"] = json.dumps(info.params)
    fields["SCENARIO"] = json.dumps(info.scenario)
    fields["DESIGN"] = json.dumps(info.design)
    fields.update(_precision_fields(precision, recurrent))
    fields.update(range_fields(precision, input_max, info.delta_max))
    api_h = template("api.h.tmpl").substitute(fields)
    api_c = template("api.c.tmpl").substitute(fields)
    header = api_h.replace("/*@CASADI_HEADER@*/", casadi_h)
    source = (
        silence_unused_parameters(casadi_c)
        + f'\n#include "{BASENAME}.h"\n'
        + api_c
    )
    return source, header, sizes, "SX"


def c_literal(value: float, precision: str) -> str:
    """``value`` (representable in the precision) as an exact C literal of ``srwnn_real``."""
    text = repr(float(value))
    if "e" not in text and "." not in text:
        text += ".0"
    return text + ("f" if precision == "single" else "")


def range_fields(precision: str, input_max: float, delta_max: float) -> dict[str, object]:
    """Template fields of the input range and the command's bound (docs/c-controller.md)."""
    limit = min(delta_max, input_max)
    if precision == "single":
        # the clamp's literal in single precision is float32(delta_max) (precision.py)
        limit = float(np.float32(limit))
    return {"INPUT_MAX": c_literal(input_max, precision), "INPUT_MAX_DOC": f"{input_max:g}",
            "DELTA_LIMIT": c_literal(limit, precision),
            "FABS": "fabsf" if precision == "single" else "fabs"}


def _precision_fields(precision: str, recurrent: bool) -> dict[str, object]:
    """Template fields of the arithmetic type and of the recurrent mode's extra buffers."""
    fields: dict[str, object] = {"PRECISION": precision, "REAL": C_TYPE[precision],
                                 "SINGLE": int(precision == "single")}
    keys = ("SENS_IN", "SENS_OUT", "SENS_ARG", "SENS_RES", "SENS_NULL", "SENS_CHECK",
            "SENS_OUT_CHECK", "SENS_COPY", "SENS_FINITE", "SENS_OUT_FINITE", "SENS_DOC",
            "SENS_DOC_NEXT")
    if not recurrent:
        return {**fields, **dict.fromkeys(keys, "")}
    fields.update({
        "SENS_IN": "\n    const srwnn_real dmem_dA[SRWNN_N_SENS],",
        "SENS_OUT": ",\n    srwnn_real dmem_dA_next[SRWNN_N_SENS]",
        "SENS_ARG": "\n    arg[5] = dmem_dA;",
        "SENS_RES": "\n    res[4] = dmem_dA_next;",
        "SENS_NULL": " || !dmem_dA || !dmem_dA_next",
        "SENS_CHECK": "\n      || !srwnn_within(dmem_dA, SRWNN_N_SENS, SRWNN_INPUT_MAX)",
        "SENS_OUT_CHECK": "\n        || !srwnn_within(dmem_dA_next, SRWNN_N_SENS, "
                          "SRWNN_INPUT_MAX)",
        "SENS_FINITE": "\n              && srwnn_all_finite(dmem_dA, SRWNN_N_SENS)",
        "SENS_OUT_FINITE": "\n                && srwnn_all_finite(dmem_dA_next, SRWNN_N_SENS)",
        "SENS_COPY": "\n    srwnn_copy(dmem_dA_next, dmem_dA, SRWNN_N_SENS);",
        "SENS_DOC": ", dmem_dA",
        "SENS_DOC_NEXT": ", dmem_dA_next",
    })
    return fields


def scenario_dict(scenario: Scenario) -> dict[str, object]:
    """What the manifest and the header record of a scenario (its heading by qualified name)."""
    heading = getattr(scenario.heading, "__qualname__", repr(scenario.heading))
    return {
        "name": scenario.name, "disturbance": scenario.disturbance,
        "horizon": scenario.horizon, "psi0": scenario.psi0, "r0": scenario.r0,
        "substeps": scenario.substeps, "heading": f"{scenario.heading.__module__}.{heading}",
    }


def source_hash(source: str, header: str) -> str:
    """SHA-256 (hex) of a controller source and header."""
    h = hashlib.sha256()
    h.update(source.encode())
    h.update(b"\0")
    h.update(header.encode())
    return h.hexdigest()


def n_wavelets(design: Design) -> int:
    """``SRWNN_N_W``: the SRWNN's wavelets, 0 for another network."""
    options = getattr(design.approximator, "options", None)  # the Design API of issue 15
    if isinstance(options, dict) and "n_wavelets" in options:
        return int(options["n_wavelets"])
    return design.params.n_wavelets if getattr(design, "is_srwnn", False) else 0


def design_summary(design: Design) -> dict[str, object]:
    """What the manifest and the header record of the design (names, not code)."""
    d = design.describe()
    out = {"name": d["name"], "plant": d["plant"]["name"],
           "approximator": d["approximator"]["name"], "n_wavelets": n_wavelets(design),
           "inputs": d["approximator"]["inputs"], "disturbance": d["disturbance"],
           "lyapunov": d["lyapunov"]}
    fingerprint = getattr(design, "fingerprint", None)
    if callable(fingerprint):  # the Design API of issue 15 (docs/c-controller.md)
        out["fingerprint"] = fingerprint()
    return out
