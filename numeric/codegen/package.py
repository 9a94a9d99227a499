"""Write the C controller package: the files, the Cortex-M4 extras, the manifest.

:func:`generate_c_package` renders every file of the package from the design's
:class:`~srwnn.numeric.codegen.spec.PackageSpec` (:mod:`srwnn.numeric.codegen.spec`), refuses
to overwrite what srwnn did not write, measures the target build when ``target`` is given,
and records the manifest: the caller's certificate, and the serialized step and sample
Functions, from which ``srwnn check-package`` regenerates the C of any design.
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
    TARGET_FILES,
    arm_toolchain,
    check_target,
    count_flops,
    measure_target,
)
from srwnn.numeric.codegen.input_range import INPUT_MAX, check_input_max
from srwnn.numeric.codegen.precision import check_precision
from srwnn.numeric.codegen.readme import readme_sections
from srwnn.numeric.codegen.sources import (
    MANIFEST,
    PACKAGE_FILES,
    controller_graphs,
    design_summary,
    scenario_dict,
)
from srwnn.numeric.codegen.spec import (
    GRAPH_ENCODING,
    PackageSpec,
    encode_graph,
    encode_text,
    graph_digest,
    render_package,
    spec_from_design,
)
from srwnn.numeric.files import atomic_write_text, write_json
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.scenarios.catalog import Scenario, as_scenario

#: The manifest's ``generator``.
GENERATOR = "srwnn codegen"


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


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def check_output_dir(out: Path, force: bool) -> None:
    """Refuse to write where it would destroy something srwnn did not write.

    Raises
    ------
    FileExistsError
        As :func:`generate_c_package` says.
    """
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


def check_seed(seed: object) -> int:
    """The seed of ``example_main``'s initial weights.

    Raises
    ------
    ValueError
        Unless an integer >= 0.
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    return int(seed)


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
    input_max: float = INPUT_MAX,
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
    input_max : float
        The input range of ``srwnn_step``: every input and state entry within
        ``+-input_max`` (default :data:`~srwnn.numeric.codegen.input_range.INPUT_MAX`), else the
        step is refused (docs/c-controller.md, "Input range").

    Returns
    -------
    CPackage

    Raises
    ------
    FileExistsError
        ``out`` is a file, a non-empty foreign directory, or holds an edited generated file,
        and ``force`` is not set.
    ValueError
        Not a Design, ``out`` not a path, a scenario that is not a Scenario, ``seed`` not an
        integer >= 0, or ``input_max`` not a finite number > 0.
    """
    design = require_design(design)
    if not isinstance(out, (str, Path)) or not str(out).strip():
        raise ValueError(f"out must be a folder path, got {out!r}")
    out = Path(out)
    scenario = as_scenario(scenario)
    seed = check_seed(seed)
    precision = check_precision(precision)
    input_max = check_input_max(input_max, precision)
    target = check_target(target)
    check_output_dir(out, force)
    spec = spec_from_design(design, scenario, seed=int(seed), precision=precision,
                            target=target, input_max=input_max)
    texts, digest, sizes, graph = render_package(spec)
    readme = texts.pop("README.md")
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name in spec.files:
        if name == "README.md":
            continue
        atomic_write_text(out / name, texts[name], overwrite=True)  # check_output_dir decided
        written.append(out / name)
    figures = None
    if target is not None:
        figures = target_figures(spec, out, texts)
    extra = {"target": target, "target_figures": figures, "certificate": certificate}
    atomic_write_text(out / "README.md", readme + readme_sections(extra), overwrite=True)
    written.append(out / "README.md")
    manifest = {
        "design": design.identity(),
        "generator": GENERATOR, "casadi": ca.__version__, "files": spec.files,
        "source_sha256": digest, "seed": int(seed), "precision": precision, "target": target,
        "input_max": spec.input_max, "sizes": sizes, "sample_graph": graph,
        "params": design.params.to_dict(), "scenario": scenario_dict(scenario),
        "design_summary": design_summary(design), "design_serialized": design_text(design),
        "n_steps": spec.n_steps, "z0": list(spec.z0),
        "graphs": {"encoding": GRAPH_ENCODING, "step": encode_graph(spec.step),
                   "sample": encode_graph(spec.sample)},
        "graph_sha256": spec.graph_sha256, "target_figures": figures,
        "certificate": certificate,
        "sha256": {p.name: _sha256(p) for p in written},
    }
    write_json(out / MANIFEST, manifest, overwrite=True)
    written.append(out / MANIFEST)
    return CPackage(out, tuple(written), digest, sizes, graph)


def design_text(design: Design) -> str:
    """``design.serialize()`` compressed as the graphs are (the manifest's
    ``design_serialized``, which ``check-package`` rebuilds the design from with
    ``Design.deserialize``)."""
    return encode_text(design.serialize())


def package_texts(design: Design, scenario: Scenario | None, *, seed: int = 0,
                  precision: str = "double", target: str | None = None,
                  input_max: float = INPUT_MAX
                  ) -> tuple[dict[str, str], str, dict[str, int], str]:
    """Every generated file's text (README without its measured sections), as strings.

    Returns
    -------
    (texts, source_hash, sizes, sample_graph)
    """
    return render_package(spec_from_design(design, scenario, seed=seed, precision=precision,
                                           target=target, input_max=input_max))


def target_figures(spec: PackageSpec, out: Path, texts: dict[str, str]) -> dict[str, object]:
    """Size, stack (measured in a scratch copy, if the toolchain is here) and flops."""
    figures: dict[str, object] = {"flops_per_step": count_flops(spec.step)}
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
    step, sample = controller_graphs(require_design(design), as_scenario(scenario))
    return graph_digest(step.serialize(), sample.serialize())
