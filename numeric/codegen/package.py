"""Write the C controller package: the files, the Cortex-M4 extras, the manifest.

:func:`generate_c_package` renders every file
of the package from the sources of :func:`srwnn.numeric.codegen.sources.generate_sources` and the
templates, refuses to overwrite what srwnn did not write, measures the target build when
``target`` is given, and records the manifest (with the caller's certificate).
"""

from __future__ import annotations

import hashlib
import json
import tempfile
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from srwnn.numeric.codegen.embedded import (
    N_ROLL,
    TARGET_FILES,
    arm_toolchain,
    check_target,
    count_flops,
    measure_target,
)
from srwnn.numeric.codegen.precision import C_TYPE, check_precision
from srwnn.numeric.codegen.readme import readme_sections
from srwnn.numeric.codegen.sources import (
    BASENAME,
    MANIFEST,
    PACKAGE_FILES,
    cse_function,
    design_parts,
    design_summary,
    generate_sources,
    n_wavelets_of,
    sample_function,
    scenario_dict,
    source_hash,
    template,
)
from srwnn.numeric.files import atomic_write_text, write_json
from srwnn.numeric.simulate.rollout import LOG_FIELDS
from srwnn.numeric.simulate.run import check_samples, initial_state
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.scenarios.catalog import Scenario, as_scenario
from srwnn.symbolic.validate import require_count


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


def _hex_array(values: np.ndarray, precision: str = "double") -> str:
    # Hex floats (C99) are exact, so example_main starts from bit-identical weights (in
    # single precision: from the weights rounded to float, with the f suffix).
    flat = np.asarray(values, dtype=float).reshape(-1)
    if precision == "single":
        return ",\n  ".join(float(np.float32(v)).hex() + "f" for v in flat)
    return ",\n  ".join(float(v).hex() for v in flat)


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


def generate_c_package(
    design: Design,
    out: str | Path,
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
    design : Design
    out : str or pathlib.Path
        Target directory; created if missing. A non-empty directory is refused unless it
        holds the marker :data:`MANIFEST` of an earlier run and none of the files that run
        wrote was edited since (then it is regenerated), or ``force`` is set.
    scenario : Scenario, optional
        Closed loop of the sample, rollout and example; the paper scenario by default.
    seed : int
        Seed of the initial weights that ``example_main.c`` starts from (the network's
        draw, ``design.approximator.init``), the same draw as ``srwnn simulate --seed``.
    force : bool
        Write into a non-empty directory srwnn did not write.
    precision : {"double", "single"}
        Arithmetic of the C: ``double`` (default) or ``float`` with float literals and float
        libm calls (:mod:`srwnn.numeric.codegen.precision`).
    target : {None, "cortex-m4"}
        Add the Cortex-M4F build, the QEMU program and their Makefile rules
        (:mod:`srwnn.numeric.codegen.embedded`); size and stack are measured if the toolchain is
        installed, flops always.
    certificate : dict, optional
        What the caller verified of the design (rounding bound, checks, Theorem 1 verdict;
        built by :func:`srwnn.verification.certificates.package.certificate`), recorded in the
        manifest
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
        Not a Design, ``out`` not a path, a scenario that is not a Scenario, or ``seed``
        not an integer >= 0.
    """
    design = require_design(design)
    if not isinstance(out, (str, Path)) or not str(out):
        raise ValueError(f"out must be a folder path, got {out!r}")
    out = Path(out)
    scenario = as_scenario(scenario)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    precision = check_precision(precision)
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
    manifest = {
        "design": design.identity(),
        "generator": "srwnn codegen", "casadi": ca.__version__, "files": names,
        "source_sha256": digest, "seed": int(seed), "precision": precision, "target": target,
        "sizes": sizes, "sample_graph": graph, "params": params.to_dict(),
        "scenario": scenario_dict(scenario), "design_summary": design_summary(design),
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
    design = require_design(design)
    params = design.params
    scenario = as_scenario(scenario)
    n_steps = require_count("n_steps", check_samples(scenario, params.T))
    source, header, sizes, graph = generate_sources(design, scenario, precision)
    z0, _ = initial_state(design, scenario, int(seed))
    fields = {
        "Z0": _hex_array(z0, precision), "PRECISION": precision, "REAL": C_TYPE[precision],
        "N_STEPS": n_steps, "T_HEX": float(params.T).hex(), "N_ROLL": N_ROLL,
        "T": repr(params.T), "SEED": int(seed), "N_W": n_wavelets_of(design),
        "BASENAME": BASENAME, "PARAMS": json.dumps(params.to_dict()),
        "DESIGN": json.dumps(design_parts(design)),
        "SCENARIO": json.dumps(scenario_dict(scenario)), "LOG_FIELDS": ", ".join(LOG_FIELDS),
        "CASADI_VERSION": ca.__version__, "SAMPLE_GRAPH": graph,
        **{k: v for k, v in sizes.items()},
    }
    fields.update(_target_fields(target, fields))
    texts = {
        f"{BASENAME}.c": source,
        f"{BASENAME}.h": header,
        "example_main.c": template("example_main.c.tmpl").substitute(fields),
        "Makefile": template("Makefile.tmpl").substitute(fields),
        "README.md": template("README.md.tmpl").substitute(fields),
    }
    if target is not None:
        for name in TARGET_FILES:
            texts[name] = template(name + ".tmpl").substitute(fields)
    return texts, source_hash(source, header), sizes, graph


def _target_fields(target: str | None, fields: dict[str, object]) -> dict[str, object]:
    if target is None:
        return dict.fromkeys(("TARGET_HELP", "TARGET_RULES", "TARGET_CLEAN", "TARGET_PHONY"),
                             "")
    return {
        "TARGET_HELP": "\n# Cortex-M4F: cortex-m4 (object + QEMU program), size, qemu, "
                       "target_main_host.",
        "TARGET_RULES": template("Makefile_cm4.tmpl").substitute(fields),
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
    scenario = as_scenario(scenario)
    h = hashlib.sha256()
    h.update(cse_function(controller_step_function(design), "srwnn_casadi_step")
             .serialize().encode())
    h.update(b"\0")
    h.update(sample_function(design, scenario)[0].serialize().encode())
    return h.hexdigest()
