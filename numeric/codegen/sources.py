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

from srwnn.numeric.codegen.input_range import INPUT_MAX, check_input_max, range_fields
from srwnn.numeric.codegen.precision import C_TYPE, check_precision, to_single
from srwnn.numeric.codegen.template_fields import aux_fields, precision_fields
from srwnn.numeric.simulate.measurement import Measurement, as_measurement
from srwnn.numeric.simulate.rollout import LOG_FIELDS, sampled_step_function
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.errors import CompilationError
from srwnn.symbolic.laws.signals import aux_names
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


def sample_function(design: Design, scenario: Scenario,
                    measurement: Measurement | None = None) -> tuple[ca.Function, str]:
    """The closed-loop sample the C is generated from (CSE on), and how it is built (``"SX"``).

    The sample inlines the controller once and the plant ``substeps`` times; as flat SX it
    is about 340 kB of C at N_w = 64, which gcc -O3 compiles in ~4 s (measured).
    """
    sample = cse_function(sampled_step_function(design, scenario, measurement=measurement),
                          "srwnn_casadi_sample")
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


def controller_graphs(design: Design, scenario: Scenario,
                      measurement: Measurement | None = None
                      ) -> tuple[ca.Function, ca.Function]:
    """``(step, sample)``: the two CasADi Functions the C is generated from (CSE on)."""
    step = cse_function(controller_step_function(design), "srwnn_casadi_step")
    return step, sample_function(design, scenario, measurement)[0]


@dataclass(frozen=True)
class SourceInfo:
    """What the C records of its design besides the graphs (header comment and macros).

    Attributes
    ----------
    n_wavelets : int
        ``SRWNN_N_W``.
    params, scenario, design : dict
        ``ControllerParams.to_dict()``, :func:`scenario_dict`, :func:`design_parts` (the
        header's and README's ``Design:`` line; ``aux`` names the controller's own states).
    n_meas : int
        Entries of ``z`` holding the sample's measurement state (a delayed or noisy run;
        never in a package).
    """

    n_wavelets: int
    params: dict
    scenario: dict
    design: dict
    n_meas: int = 0

    @property
    def delta_max(self) -> float:
        """The rudder limit of the step (``inf``: none)."""
        value = self.params["delta_max"]
        return math.inf if value == "inf" else float(value)


def source_info(design: Design, scenario: Scenario,
                measurement: Measurement | None = None) -> SourceInfo:
    """The :class:`SourceInfo` of ``design`` in ``scenario`` (read through ``measurement``)."""
    meas = as_measurement(measurement)
    return SourceInfo(n_wavelets=n_wavelets_of(design), params=design.params.to_dict(),
                      scenario=scenario_dict(scenario, meas), design=design_parts(design),
                      n_meas=meas.n_states(design.law.n_measured(design)))


def graph_sizes(step: ca.Function, sample: ca.Function, n_meas: int = 0) -> dict[str, int]:
    """The array sizes of the header, read off the step's and the sample's inputs.

    The step's optional inputs are found by name: ``dmem_dA`` (the recurrent gradient) and
    ``aux`` (a controller with states of its own); ``n_meas`` entries of the sample's ``z``
    hold a run's measurement state.

    Raises
    ------
    ValueError
        If the Functions do not have the step's and the sample's signatures.
    """
    names = step.name_in()
    if step.n_in() not in (5, 6, 7) or step.n_out() != step.n_in() - 1 or \
            set(names[5:]) - {"dmem_dA", "aux"}:
        raise ValueError(f"step: expected 5 to 7 inputs (dmem_dA, aux after theta_u) and one "
                         f"output fewer, got {step.n_in()} -> {step.n_out()}")
    if sample.n_in() != 2 or sample.n_out() != 2 or sample.nnz_out(1) != len(LOG_FIELDS):
        raise ValueError("sample: expected (z, t) -> (z_next, log) with a "
                         f"{len(LOG_FIELDS)}-entry log")

    def size(name: str) -> int:
        return step.nnz_in(names.index(name)) if name in names else 0

    sizes = {"N_X": step.nnz_in(0), "N_REF": step.nnz_in(1), "N_A": step.nnz_in(2),
             "N_MEM": step.nnz_in(3), "N_THETA_U": step.nnz_in(4),
             "N_SENS": size("dmem_dA"), "N_AUX": size("aux"), "N_Z": sample.nnz_in(0),
             "N_LOG": sample.nnz_out(1)}
    sizes["N_PLANT"] = sizes["N_Z"] - int(n_meas) - sum(
        sizes[k] for k in ("N_A", "N_MEM", "N_THETA_U", "N_SENS", "N_AUX"))
    # the law's sizes: [psi, r(, extras)] and a 3-entry reference for a heading law, x[n]
    # and [y_d, ..., y_d^(n)] for the order-n strict-feedback law (N_REF = N_X + 1)
    heading = (sizes["N_X"] >= N_HEADING
               and (sizes["N_REF"], sizes["N_THETA_U"]) == (3, N_THETA_U))
    if not (heading or sizes["N_REF"] == sizes["N_X"] + 1) or sizes["N_PLANT"] < 1:
        raise ValueError(f"step and sample sizes do not fit together: {sizes}")
    return sizes


def generate_sources(
    design: Design, scenario: Scenario | None = None, precision: str = "double",
    input_max: float = INPUT_MAX, measurement: Measurement | None = None,
) -> tuple[str, str, dict[str, int], str]:
    """Generate the controller C source and header as strings (no files are left behind).

    Parameters
    ----------
    design : Design
    scenario : Scenario, optional
        The closed loop the sample and rollout integrate; the paper scenario by default.
    precision : {"double", "single"}
        The arithmetic of the C (:mod:`srwnn.numeric.codegen.precision`).
    input_max : float
        The input range of ``srwnn_step`` (:data:`INPUT_MAX`, docs/c-controller.md).
    measurement : Measurement, optional
        The sensor effects of the closed loop of the sample and rollout (the step is the
        controller's and does not depend on them).

    Returns
    -------
    source, header : str
    sizes : dict
        The array sizes the header defines (see :class:`CPackage`).
    sample_graph : {"SX", "MX"}
    """
    design = require_design(design)
    scenario = as_scenario(scenario)
    meas = as_measurement(measurement)
    step, sample = controller_graphs(design, scenario, meas)
    source, header, sizes, graph = sources_from_graphs(
        step, sample, source_info(design, scenario, meas), precision, input_max)
    sl = state_layout(design, meas)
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
    sizes = graph_sizes(step, sample, info.n_meas)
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
    fields.update(precision_fields(precision, recurrent))
    fields.update(aux_fields(sizes["N_AUX"], 5 + int(recurrent), 4 + int(recurrent)))
    fields["AUX_NAMES"] = ", ".join(info.design.get("aux", ())) or "none"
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


def scenario_dict(scenario: Scenario, measurement: Measurement | None = None
                  ) -> dict[str, object]:
    """What the header, README and manifest record of the scenario (names, not code; the
    heading by its qualified name), and of the run's measurement when it is not exact."""
    heading = getattr(scenario.heading, "__qualname__", repr(scenario.heading))
    out = {
        "name": scenario.name, "disturbance": scenario.disturbance,
        "horizon": scenario.horizon, "psi0": scenario.psi0, "r0": scenario.r0,
        "substeps": scenario.substeps, "heading": f"{scenario.heading.__module__}.{heading}",
    }
    meas = as_measurement(measurement)
    if meas.active:
        out["measurement"] = meas.describe()
    return out


def source_hash(source: str, header: str) -> str:
    """SHA-256 (hex) of a controller source and header."""
    h = hashlib.sha256()
    h.update(source.encode())
    h.update(b"\0")
    h.update(header.encode())
    return h.hexdigest()


#: The entries of :func:`design_summary` that the header and the README record.
PART_KEYS = ("plant", "approximator", "gradient", "modification")


#: Entries a summary has only for a design that needs them (the law structure when it is not
#: eq. 24, the controller's own states).
OPTIONAL_PART_KEYS = ("law", "aux")


def summary_parts(summary: dict[str, object]) -> dict[str, object]:
    """The :data:`PART_KEYS` entries of a design summary (a manifest's ``design_summary``),
    and those of :data:`OPTIONAL_PART_KEYS` it has.

    Raises
    ------
    ValueError
        Naming the missing entry.
    """
    missing = [k for k in PART_KEYS if k not in summary]
    if missing:
        raise ValueError(f"manifest field 'design_summary.{missing[0]}' is missing")
    return {k: summary[k] for k in (*PART_KEYS, *OPTIONAL_PART_KEYS) if k in summary}


def design_parts(design: Design) -> dict[str, object]:
    """What the header and README of the C record of the design: the plant, the network, its
    gradient mode and the modification with its settings (stable names and numbers: the
    generated text must not change from one process to the next)."""
    return summary_parts(design_summary(design))


def design_summary(design: Design) -> dict[str, object]:
    """What the manifest records of the design (names, not code; the manifest's ``design``
    is :meth:`Design.identity`)."""
    d = design.describe()
    out = {"name": d["name"], "plant": d["plant"]["name"],
           "approximator": d["approximator"]["name"], "n_wavelets": n_wavelets_of(design),
           "inputs": d["approximator"]["inputs"],
           "gradient": d["approximator"]["gradient"], "modification": d["modification"],
           "disturbance": d["disturbance"], "lyapunov": d["lyapunov"]}
    if "law" in d:
        out["law"] = d["law"]
    if aux_names(design):
        out["aux"] = list(aux_names(design))
    return out
