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
import re
import tempfile
from importlib import resources
from pathlib import Path
from string import Template

import casadi as ca

from srwnn.numeric.codegen.precision import C_TYPE, check_precision, to_single
from srwnn.numeric.simulate.rollout import LOG_FIELDS, sampled_step_function
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.errors import CompilationError
from srwnn.symbolic.plants.model import N_HEADING, N_THETA_U
from srwnn.symbolic.scenarios.catalog import Scenario, as_scenario

#: Base name of the generated controller source and header.
BASENAME = "srwnn_controller"

#: Marker written into every package directory; its presence means "srwnn wrote this".
MANIFEST = "srwnn_manifest.json"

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
    """The closed-loop sample the C is generated from, and how it is built (``"SX"``).

    The sample inlines the controller once and the plant ``substeps`` times; as flat SX it
    is about 340 kB of C at N_w = 64, which gcc -O3 compiles in ~4 s (measured).
    """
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
    """The package template ``name`` (``numeric/codegen/templates/``) as a ``Template``."""
    text = resources.files("srwnn.numeric.codegen").joinpath("templates", name).read_text()
    return Template(text)


def n_wavelets_of(design: Design) -> int:
    """N_w of the design's SRWNN for the C's ``SRWNN_N_W`` and labels; 0 for another network."""
    return int(design.approximator.options.get("n_wavelets", 0))


def generate_sources(
    design: Design, scenario: Scenario | None = None, precision: str = "double",
) -> tuple[str, str, dict[str, int], str]:
    """Generate the controller C source and header as strings (no files are left behind).

    Parameters
    ----------
    design : Design
    scenario : Scenario, optional
        The closed loop the sample and rollout integrate; the paper scenario by default.
    precision : {"double", "single"}
        The arithmetic of the C (:mod:`srwnn.numeric.codegen.precision`).

    Returns
    -------
    source, header : str
    sizes : dict
        The array sizes the header defines (see :class:`CPackage`).
    sample_graph : {"SX", "MX"}
    """
    precision = check_precision(precision)
    design = require_design(design)
    params = design.params
    scenario = as_scenario(scenario)
    real = C_TYPE[precision]
    step = cse_function(controller_step_function(design), "srwnn_casadi_step")
    sample, graph = sample_function(design, scenario)
    sl = state_layout(design)
    recurrent = sl.recurrent
    sizes = {
        "N_X": N_HEADING, "N_REF": 3, "N_A": sl.n_A, "N_MEM": sl.n_mem, "N_THETA_U": N_THETA_U,
        "N_SENS": sl.n_mem * sl.n_A if recurrent else 0, "N_Z": sl.size,
        "N_LOG": len(LOG_FIELDS), "N_PLANT": sl.n_x,
    }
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
    fields = dict(sizes)
    fields.update(work)
    fields["N_W"] = n_wavelets_of(design)
    fields["RECURRENT"] = int(recurrent)
    fields["LOG_DEFINES"] = "\n".join(
        f"#define SRWNN_LOG_{name.upper()} {i}" for i, name in enumerate(LOG_FIELDS)
    )
    fields["LOG_FIELDS"] = ", ".join(LOG_FIELDS)
    fields["PARAMS"] = json.dumps(params.to_dict())
    fields["SCENARIO"] = json.dumps(scenario_dict(scenario))
    fields["DESIGN"] = json.dumps(design_parts(design))
    fields.update(_precision_fields(precision, recurrent))
    api_h = template("api.h.tmpl").substitute(fields)
    api_c = template("api.c.tmpl").substitute(fields)
    header = api_h.replace("/*@CASADI_HEADER@*/", casadi_h)
    source = (
        silence_unused_parameters(casadi_c)
        + f'\n#include "{BASENAME}.h"\n'
        + api_c
    )
    return source, header, sizes, graph


def _precision_fields(precision: str, recurrent: bool) -> dict[str, object]:
    """Template fields of the arithmetic type and of the recurrent mode's extra buffers."""
    fields: dict[str, object] = {"PRECISION": precision, "REAL": C_TYPE[precision],
                                 "SINGLE": int(precision == "single")}
    keys = ("SENS_IN", "SENS_OUT", "SENS_ARG", "SENS_RES", "SENS_NULL", "SENS_CHECK",
            "SENS_OUT_CHECK", "SENS_COPY")
    if not recurrent:
        return {**fields, **dict.fromkeys(keys, "")}
    fields.update({
        "SENS_IN": "\n    const srwnn_real dmem_dA[SRWNN_N_SENS],",
        "SENS_OUT": ",\n    srwnn_real dmem_dA_next[SRWNN_N_SENS]",
        "SENS_ARG": "\n    arg[5] = dmem_dA;",
        "SENS_RES": "\n    res[4] = dmem_dA_next;",
        "SENS_NULL": " || !dmem_dA || !dmem_dA_next",
        "SENS_CHECK": "\n      || !srwnn_all_finite(dmem_dA, SRWNN_N_SENS)",
        "SENS_OUT_CHECK": "\n        || !srwnn_all_finite(dmem_dA_next, SRWNN_N_SENS)",
        "SENS_COPY": "\n    srwnn_copy(dmem_dA_next, dmem_dA, SRWNN_N_SENS);",
    })
    return fields


def scenario_dict(scenario: Scenario) -> dict[str, object]:
    """What the header, README and manifest record of the scenario (names, not code)."""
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


def design_parts(design: Design) -> dict[str, object]:
    """What the header and README of the C record of the design: the plant, the network, its
    gradient mode and the modification with its settings (stable names and numbers: the
    generated text must not change from one process to the next)."""
    return {"plant": design.plant.name, "approximator": design.approximator.name,
            "gradient": design.approximator.gradient,
            "modification": design.modification.describe()}


def design_summary(design: Design) -> dict[str, object]:
    """What the manifest and the header record of the design (names, not code)."""
    d = design.describe()
    return {"name": d["name"], "plant": d["plant"]["name"],
            "approximator": d["approximator"]["name"], "inputs": d["approximator"]["inputs"],
            "gradient": d["approximator"]["gradient"], "modification": d["modification"],
            "disturbance": d["disturbance"], "lyapunov": d["lyapunov"]}
