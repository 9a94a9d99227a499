"""Generate the self-contained C controller package with CasADi's code generator.

The package (``srwnn_controller.c/.h``, ``example_main.c``, ``Makefile``, ``README.md``) holds

* the controller step of :func:`srwnn.symbolic.controller.controller_step_function`
  (eqs. (6)-(9), (24), one Euler step of (25)-(26)),
* one closed-loop sample of :func:`srwnn.numeric.rollout.sampled_step_function` (controller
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
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from string import Template

import casadi as ca
import numpy as np

from srwnn.numeric.c_precision import C_TYPE, check_precision, to_single
from srwnn.numeric.c_readme import readme_sections
from srwnn.numeric.embedded import (
    N_ROLL,
    TARGET_FILES,
    arm_toolchain,
    check_target,
    count_flops,
    measure_target,
)
from srwnn.numeric.files import atomic_write_text, write_json
from srwnn.numeric.rollout import LOG_FIELDS, sampled_step_function
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import N_INPUTS, controller_step_function
from srwnn.symbolic.design import N_THETA_U, Design, as_design
from srwnn.symbolic.errors import CompilationError
from srwnn.symbolic.params import ControllerParams, require_count
from srwnn.symbolic.scenarios import Scenario, paper_scenario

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


@dataclass(frozen=True)
class CPackage:
    """What :func:`generate_c_package` wrote.

    Attributes
    ----------
    directory : pathlib.Path
    files : tuple of pathlib.Path
        Every written file (the manifest included).
    source_hash : str
        SHA-256 of the controller source and header (the compile cache key's core).
    sizes : dict
        ``N_X``, ``N_REF``, ``N_A``, ``N_MEM``, ``N_THETA_U``, ``N_SENS``, ``N_Z``, ``N_LOG``.
    sample_graph : str
        How the closed-loop sample was generated: ``"SX"``. Flat SX compiles in about 4 s at
        N_w = 64 (gcc 12, -O3), inside the 10 s target, so no size needs an MX graph
        (docs/c-controller.md).
    """

    directory: Path
    files: tuple[Path, ...]
    source_hash: str
    sizes: dict[str, int]
    sample_graph: str


def cse_function(f: ca.Function, name: str | None = None) -> ca.Function:
    """Rebuild an SX Function with CasADi's common-subexpression elimination switched on."""
    syms = f.sx_in()
    outs = f.call(syms)
    return ca.Function(
        name or f.name(), syms, outs, f.name_in(), f.name_out(), {"cse": True}
    )


def _sample_function(design: Design, scenario: Scenario) -> tuple[ca.Function, str]:
    # The sample inlines the controller once and the plant ``substeps`` times; as flat SX it
    # is about 340 kB of C at N_w = 64, which gcc -O3 compiles in ~4 s (measured).
    sample = cse_function(sampled_step_function(design, scenario), "srwnn_casadi_sample")
    return sample, "SX"


def _silence_unused_parameters(source: str) -> str:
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


def _hex_array(values: np.ndarray, precision: str = "double") -> str:
    # Hex floats (C99) are exact, so example_main starts from bit-identical weights (in
    # single precision: from the weights rounded to float, with the f suffix).
    flat = np.asarray(values, dtype=float).reshape(-1)
    if precision == "single":
        return ",\n  ".join(float(np.float32(v)).hex() + "f" for v in flat)
    return ",\n  ".join(float(v).hex() for v in flat)


def _template(name: str) -> Template:
    text = resources.files("srwnn.numeric").joinpath("templates", name).read_text()
    return Template(text)


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _check_target(out: Path, force: bool) -> None:
    """Refuse to write where it would destroy something srwnn did not write."""
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"out {str(out)!r} exists and is not a directory")
    if force or not out.is_dir() or not any(out.iterdir()):
        return
    manifest = out / MANIFEST
    if not manifest.is_file():
        raise FileExistsError(
            f"out {str(out)!r} is a non-empty directory srwnn did not write; "
            "choose an empty one or pass --force"
        )
    # srwnn wrote it; still refuse if a generated file was edited since (user work). A
    # manifest that cannot say what was written cannot vouch for the files either.
    try:
        recorded = json.loads(manifest.read_text())["sha256"]
        if not isinstance(recorded, dict):
            raise TypeError(type(recorded).__name__)
    except (OSError, ValueError, KeyError, TypeError):
        raise FileExistsError(
            f"out {str(out)!r}: {MANIFEST} is unreadable, so edits to the generated files "
            "cannot be detected; pass --force to overwrite"
        ) from None
    for name in (*PACKAGE_FILES, *TARGET_FILES):
        path = out / name
        if path.is_file() and (name not in recorded or _sha256(path) != recorded[name]):
            raise FileExistsError(
                f"out {str(out)!r}: {name} was edited since srwnn wrote it; pass --force "
                "to overwrite"
            )


def generate_sources(
    params: Design | ControllerParams | None = None, scenario: Scenario | None = None,
    precision: str = "double",
) -> tuple[str, str, dict[str, int], str]:
    """Generate the controller C source and header as strings (no files are left behind).

    Parameters
    ----------
    params : Design or ControllerParams, optional
        The design; ``paper_design()`` by default.
    scenario : Scenario, optional
        The closed loop the sample and rollout integrate; the paper scenario by default.
    precision : {"double", "single"}
        The arithmetic of the C (:mod:`srwnn.numeric.c_precision`).

    Returns
    -------
    source, header : str
    sizes : dict
        The array sizes the header defines (see :class:`CPackage`).
    sample_graph : {"SX", "MX"}
    """
    precision = check_precision(precision)
    design = as_design(params)
    params = design.params
    scenario = paper_scenario() if scenario is None else scenario
    real = C_TYPE[precision]
    step = cse_function(controller_step_function(design), "srwnn_casadi_step")
    sample, graph = _sample_function(design, scenario)
    sl = state_layout(design)
    recurrent = sl.recurrent
    sizes = {
        "N_X": N_INPUTS, "N_REF": 3, "N_A": sl.n_A, "N_MEM": sl.n_mem, "N_THETA_U": N_THETA_U,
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
    fields["N_W"] = params.n_wavelets
    fields["RECURRENT"] = int(recurrent)
    fields["LOG_DEFINES"] = "\n".join(
        f"#define SRWNN_LOG_{name.upper()} {i}" for i, name in enumerate(LOG_FIELDS)
    )
    fields["LOG_FIELDS"] = ", ".join(LOG_FIELDS)
    fields["PARAMS"] = json.dumps(params.to_dict())
    fields["SCENARIO"] = json.dumps(_scenario_dict(scenario))
    fields["DESIGN"] = json.dumps(design_summary(design))
    fields.update(_precision_fields(precision, recurrent))
    api_h = _template("api.h.tmpl").substitute(fields)
    api_c = _template("api.c.tmpl").substitute(fields)
    header = api_h.replace("/*@CASADI_HEADER@*/", casadi_h)
    source = (
        _silence_unused_parameters(casadi_c)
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


def _scenario_dict(scenario: Scenario) -> dict[str, object]:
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


def design_summary(design: Design) -> dict[str, object]:
    """What the manifest and the header record of the design (names, not code)."""
    d = design.describe()
    return {"name": d["name"], "plant": d["plant"]["name"],
            "approximator": d["approximator"]["name"], "inputs": d["approximator"]["inputs"],
            "disturbance": d["disturbance"], "lyapunov": d["lyapunov"]}


def _package_args(design: object, out: object) -> tuple[Path, Design]:
    """Accept ``(design, out)`` (the contract) and the older ``(out, params)``."""
    if isinstance(design, (str, Path)) and not isinstance(out, (str, Path)):
        design, out = out, design
    if not isinstance(out, (str, Path)):
        raise ValueError(f"out must be a folder path, got {out!r}")
    if design is not None and not isinstance(design, (Design, ControllerParams)):
        raise ValueError(f"design must be a Design or ControllerParams, got {design!r}")
    return Path(out), as_design(design)


def generate_c_package(
    design: Design | ControllerParams | str | Path | None,
    out: str | Path | Design | ControllerParams | None = None,
    scenario: Scenario | None = None,
    *,
    seed: int = 0,
    force: bool = False,
    precision: str = "double",
    target: str | None = None,
    certificate: dict | None = None,
) -> CPackage:
    """Write the C controller package of ``design`` into ``out``.

    Parameters
    ----------
    design : Design or ControllerParams
        The design (``generate_c_package(design, out)``); the older order
        ``generate_c_package(out, params)`` is accepted too.
    out : str or pathlib.Path
        Target directory; created if missing. A non-empty directory is refused unless it
        holds the marker :data:`MANIFEST` of an earlier run and none of the files that run
        wrote was edited since (then it is regenerated), or ``force`` is set.
    scenario : Scenario, optional
        Closed loop of the sample, rollout and example; the paper scenario by default.
    seed : int
        Seed of the initial weights that ``example_main.c`` starts from
        (:func:`srwnn.numeric.initial.initial_weights`), the same draw as
        ``srwnn simulate --seed``.
    force : bool
        Write into a non-empty directory srwnn did not write.
    precision : {"double", "single"}
        Arithmetic of the C: ``double`` (default) or ``float`` with float literals and float
        libm calls (:mod:`srwnn.numeric.c_precision`).
    target : {None, "cortex-m4"}
        Add the Cortex-M4F build, the QEMU program and their Makefile rules
        (:mod:`srwnn.numeric.embedded`); size and stack are measured if the toolchain is
        installed, flops always.
    certificate : dict, optional
        What the caller verified of the design (rounding bound, checks, Theorem 1 verdict;
        built by :func:`srwnn.verification.package.certificate`), recorded in the manifest
        and the README.

    Returns
    -------
    CPackage

    Raises
    ------
    FileExistsError
        ``out`` is a file, a non-empty foreign directory, or holds an edited generated file,
        and ``force`` is not set.
    ValueError
        ``seed`` is not an integer >= 0.
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    precision = check_precision(precision)
    out, design = _package_args(design, out)
    params = design.params
    target = check_target(target)
    _check_target(out, force)
    texts, digest, sizes, graph = package_texts(design, scenario, seed=int(seed),
                                                precision=precision, target=target)
    names = [*PACKAGE_FILES, *(TARGET_FILES if target else ())]
    readme = texts.pop("README.md")
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name in names:
        if name == "README.md":
            continue
        atomic_write_text(out / name, texts[name], overwrite=True)  # _check_target decided
        written.append(out / name)
    figures = None
    if target is not None:
        figures = _target_figures(design, out, texts)
    extra = {"target": target, "target_figures": figures, "certificate": certificate}
    atomic_write_text(out / "README.md", readme + readme_sections(extra), overwrite=True)
    written.append(out / "README.md")
    scenario = paper_scenario() if scenario is None else scenario
    manifest = {
        "generator": "srwnn codegen", "casadi": ca.__version__, "files": names,
        "source_sha256": digest, "seed": int(seed), "precision": precision, "target": target,
        "sizes": sizes, "sample_graph": graph, "params": params.to_dict(),
        "scenario": _scenario_dict(scenario), "design": design_summary(design),
        "graph_sha256": graph_hash(design, scenario), "target_figures": figures,
        "certificate": certificate,
        "sha256": {p.name: _sha256(p) for p in written},
    }
    write_json(out / MANIFEST, manifest, overwrite=True)
    written.append(out / MANIFEST)
    return CPackage(out, tuple(written), digest, sizes, graph)


def package_texts(design: Design, scenario: Scenario | None, *, seed: int = 0,
                  precision: str = "double", target: str | None = None
                  ) -> tuple[dict[str, str], str, dict[str, int], str]:
    """Every generated file's text (README without its measured sections), as strings.

    ``srwnn check-package`` regenerates these and compares them with the files on disk.

    Returns
    -------
    (texts, source_hash, sizes, sample_graph)
    """
    from srwnn.numeric.simulate import check_samples, initial_state

    params = design.params
    scenario = paper_scenario() if scenario is None else scenario
    n_steps = require_count("n_steps", check_samples(scenario, params.T))
    source, header, sizes, graph = generate_sources(design, scenario, precision)
    z0, _ = initial_state(design, scenario, int(seed))
    fields = {
        "Z0": _hex_array(z0, precision), "PRECISION": precision, "REAL": C_TYPE[precision],
        "N_STEPS": n_steps, "T_HEX": float(params.T).hex(), "N_ROLL": N_ROLL,
        "T": repr(params.T), "SEED": int(seed), "N_W": params.n_wavelets,
        "BASENAME": BASENAME, "PARAMS": json.dumps(params.to_dict()),
        "SCENARIO": json.dumps(_scenario_dict(scenario)), "LOG_FIELDS": ", ".join(LOG_FIELDS),
        "CASADI_VERSION": ca.__version__, "SAMPLE_GRAPH": graph,
        **{k: v for k, v in sizes.items()},
    }
    fields.update(_target_fields(target, fields))
    texts = {
        f"{BASENAME}.c": source,
        f"{BASENAME}.h": header,
        "example_main.c": _template("example_main.c.tmpl").substitute(fields),
        "Makefile": _template("Makefile.tmpl").substitute(fields),
        "README.md": _template("README.md.tmpl").substitute(fields),
    }
    if target is not None:
        for name in TARGET_FILES:
            texts[name] = _template(name + ".tmpl").substitute(fields)
    return texts, source_hash(source, header), sizes, graph


def _target_fields(target: str | None, fields: dict[str, object]) -> dict[str, object]:
    if target is None:
        return dict.fromkeys(("TARGET_HELP", "TARGET_RULES", "TARGET_CLEAN", "TARGET_PHONY"),
                             "")
    return {
        "TARGET_HELP": "\n# Cortex-M4F: cortex-m4 (object + QEMU program), size, qemu, "
                       "target_main_host.",
        "TARGET_RULES": _template("Makefile_cm4.tmpl").substitute(fields),
        "TARGET_CLEAN": f" {BASENAME}_cm4.o {BASENAME}_cm4.su target_main.elf "
                        "target_main_host",
        "TARGET_PHONY": " cortex-m4 size qemu",
    }


def _target_figures(design: Design, out: Path, texts: dict[str, str]) -> dict[str, object]:
    """Size, stack (measured in a scratch copy, if the toolchain is here) and flops."""
    figures: dict[str, object] = {"flops_per_step": count_flops(
        cse_function(controller_step_function(design), "srwnn_casadi_step"))}
    ok, why = arm_toolchain()
    if not ok:
        figures["not_measured"] = why
        return figures
    with tempfile.TemporaryDirectory(prefix="srwnn-cm4-") as tmp:
        for name in (*texts, "Makefile"):
            (Path(tmp) / name).write_text((out / name).read_text())
        figures.update(measure_target(tmp))
    return figures


def graph_hash(design: Design, scenario: Scenario | None = None) -> str:
    """SHA-256 of the serialized CasADi step and sample Functions the C is generated from."""
    scenario = paper_scenario() if scenario is None else scenario
    h = hashlib.sha256()
    h.update(cse_function(controller_step_function(design), "srwnn_casadi_step")
             .serialize().encode())
    h.update(b"\0")
    h.update(_sample_function(design, scenario)[0].serialize().encode())
    return h.hexdigest()
