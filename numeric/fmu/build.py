"""Build an FMI 2.0 or 3.0 co-simulation FMU of a design: sources, binary, metadata, zip.

:func:`export_fmu` generates the controller C (:mod:`srwnn.numeric.codegen.sources`), the
FMI interface and its configuration (:mod:`srwnn.numeric.fmu.sources`), the variable table and
``modelDescription.xml`` (:mod:`srwnn.numeric.fmu.model_description`; ``model_description3``
for FMI 3.0), compiles ``binaries/linux64/<modelIdentifier>.so`` (FMI 3.0:
``binaries/x86_64-linux/``) with the system compiler
(:mod:`srwnn.numeric.codegen.compile`, the same flags as every srwnn build plus
``-fvisibility=hidden``: only the ``fmi2*`` functions are exported), and writes the archive
atomically. The design's fingerprint, the certificate the caller computed and the source
hashes go to ``resources/srwnn_fmu.json`` and to a tool annotation in the model description.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import platform
import sys
import tempfile
import uuid
import zipfile
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

from srwnn.numeric.codegen.compile import compile_cached
from srwnn.numeric.codegen.package import graph_hash
from srwnn.numeric.codegen.sources import generate_sources, source_hash
from srwnn.numeric.files import atomic_path, json_text
from srwnn.numeric.fmu.model_description import (
    MODEL_IDENTIFIER,
    check_kind,
    fmu_layout,
    model_description_xml,
)
from srwnn.numeric.fmu.model_description3 import build_description_xml, model_description_xml3
from srwnn.numeric.fmu.sources import c_files, fmu_sources, interface_sha256
from srwnn.numeric.simulate.run import check_samples, initial_state
from srwnn.numeric.state import state_layout
from srwnn.symbolic.design import Design
from srwnn.symbolic.laws.law import require_heading_law
from srwnn.symbolic.laws.signals import aux_names, measured_names
from srwnn.symbolic.scenarios.catalog import Scenario, paper_scenario

#: FMI versions :func:`export_fmu` writes.
FMI_VERSIONS = ("2", "3")

#: The metadata file inside the FMU.
METADATA = "resources/srwnn_fmu.json"

#: Extra compiler flag of the FMU binary: hide everything but the FMI functions, so two
#: srwnn FMUs in one process cannot bind each other's ``srwnn_step``.
VISIBILITY_FLAGS = ("-fvisibility=hidden",)

# Fixed archive timestamps: the same design gives the same archive entries.
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)


@dataclass(frozen=True)
class FMUExport:
    """What :func:`export_fmu` wrote.

    Attributes
    ----------
    path : pathlib.Path
        The ``.fmu`` archive.
    kind : {"controller", "closed-loop"}
    fmi : {"2", "3"}
    guid, fingerprint, model_identifier : str
    entries : tuple of str
        The archive's file names.
    binary : str or None
        The archive path of the compiled binary (``None``: not an x86-64 Linux host).
    metadata : dict
        The contents of ``resources/srwnn_fmu.json``.
    model_description : str
        ``modelDescription.xml``.
    """

    path: Path
    kind: str
    fmi: str
    guid: str
    fingerprint: str
    model_identifier: str
    entries: tuple[str, ...]
    binary: str | None
    metadata: dict
    model_description: str


def check_fmi_version(fmi: object) -> str:
    """``"2"`` (FMI 2.0) or ``"3"`` (FMI 3.0); raise ``ValueError`` naming ``fmi`` otherwise."""
    text = str(fmi).strip()
    for version in FMI_VERSIONS:
        if text in (version, f"{version}.0"):
            return version
    raise ValueError(f"fmi must be 2 (FMI 2.0) or 3 (FMI 3.0), got {fmi!r}")


def host_platform(fmi: str = "2") -> str | None:
    """The platform folder of this host's binaries, or ``None`` (not x86-64 Linux).

    ``linux64`` in FMI 2.0, ``x86_64-linux`` in FMI 3.0.
    """
    if sys.platform.startswith("linux") and platform.machine() in ("x86_64", "AMD64"):
        return "linux64" if fmi == "2" else "x86_64-linux"
    return None


def srwnn_version() -> str:
    """The installed srwnn's version (the front door's ``__version__`` sits above numeric)."""
    try:
        return importlib.metadata.version("srwnn")
    except importlib.metadata.PackageNotFoundError:  # pragma: no cover - a bare checkout
        return "unknown"


def _scenario_record(scenario: Scenario) -> dict[str, object]:
    heading = scenario.heading
    return {"name": scenario.name, "disturbance": scenario.disturbance,
            "horizon": scenario.horizon, "psi0": scenario.psi0, "r0": scenario.r0,
            "substeps": scenario.substeps,
            "heading": f"{heading.__module__}.{getattr(heading, '__qualname__', heading)}"}


def _guid(*parts: str) -> str:
    h = hashlib.sha256()
    for p in parts:
        h.update(p.encode())
        h.update(b"\0")
    return "{" + str(uuid.UUID(hex=h.hexdigest()[:32])) + "}"


def _compile(files: dict[str, str], identifier: str, fmi: str) -> bytes:
    """The shared library of the FMU's sources (cached by their hash), as bytes."""
    with tempfile.TemporaryDirectory(prefix="srwnn-fmu-") as tmp:
        for name, text in files.items():
            (Path(tmp) / name).write_text(text)
        lib = compile_cached([Path(tmp) / name for name in c_files(fmi)],
                             extra=VISIBILITY_FLAGS,
                             include_dirs=[tmp], name=identifier)
        return lib.read_bytes()


def _write_zip(path: Path, entries: dict[str, bytes], overwrite: bool) -> None:
    with atomic_path(path, overwrite=overwrite, hint="--force") as tmp:
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
            for name, data in entries.items():
                info = zipfile.ZipInfo(name, date_time=_ZIP_DATE)
                info.compress_type = zipfile.ZIP_DEFLATED
                info.external_attr = (0o755 if name.startswith("binaries/") else 0o644) << 16
                zf.writestr(info, data)


def check_exportable(design: Design) -> None:
    """Refuse a design the FMU's interface cannot carry, naming what it has.

    The FMU's variables are the step of a heading law on ``[psi, r]``: inputs psi, r and the
    reference, output delta, the weights as its state. Controller states of a law structure
    (its command filter, its integral), the kept rudder command of the (r, delta_prev) map
    and a measured extra of the (v, r) map have no variables in it.

    Raises
    ------
    ValueError
        Naming the design and what the FMU cannot carry (a strict-feedback law by its name).
    """
    require_heading_law(design, "export-fmu")
    law_states = tuple(design.law.states)
    kept = tuple(n for n in aux_names(design) if n not in law_states)
    extras = measured_names(design)
    parts = ([f"the states of the {design.law.title} ({', '.join(law_states)})"] if law_states
             else []) + (["the input map's kept rudder command (delta_prev)"] if kept else []) \
        + ([f"the input map's measured {', '.join(extras)}"] if extras else [])
    if parts:
        raise ValueError(f"design {design.name!r}: the FMU's interface is the step of "
                         f"[psi, r] without controller states or measured extras; it cannot "
                         f"carry {' and '.join(parts)} (export-fmu; srwnn codegen writes "
                         "the C step with them)")


def export_fmu(
    design: Design,
    out: str | Path,
    scenario: Scenario | None = None,
    *,
    kind: str = "controller",
    seed: int = 0,
    fmi: str = "2",
    force: bool = False,
    certificate: dict | None = None,
) -> FMUExport:
    """Write an FMI 2.0 (or 3.0) co-simulation FMU of ``design`` to ``out``.

    Parameters
    ----------
    design : Design
        The design (``srwnn.paper_design()`` for the paper's).
    out : str or pathlib.Path
        The archive; must end in ``.fmu``. An existing file is refused unless ``force``.
    scenario : Scenario, optional
        The closed loop ``srwnn_sample`` integrates (the closed-loop FMU's reference,
        disturbance and initial state) and the default experiment's stop time; the paper
        scenario by default.
    kind : {"controller", "closed-loop"}
        The controller alone (inputs psi, r, psi_d, psi_d_dot, psi_d_ddot; output delta) or
        the sampled closed loop with the design's plant.
    seed : int
        Seed of the initial weights, the start values of the ``A0`` parameters (the draw of
        ``srwnn simulate --seed``).
    fmi : {"2", "3"}
        FMI version (:func:`check_fmi_version`); 2.0 by default.
    force : bool
        Replace an existing ``out``.
    certificate : dict, optional
        What the caller verified of the design
        (:func:`srwnn.verification.certificates.package.certificate`), recorded in the
        metadata; ``None`` records that none was computed.

    Returns
    -------
    FMUExport

    Raises
    ------
    ValueError
        Bad ``kind``, ``fmi``, ``seed`` or ``out``.
    FileExistsError
        ``out`` exists and ``force`` is not set.
    CompilationError
        The system compiler failed on the sources.
    """
    if not isinstance(design, Design):
        raise ValueError(f"design must be a srwnn Design, got {type(design).__name__}")
    check_exportable(design)
    kind = check_kind(kind)
    fmi = check_fmi_version(fmi)
    out = Path(out)
    if out.suffix != ".fmu":
        raise ValueError(f"out must be a .fmu file, got {str(out)!r}")
    if out.exists() and not force:
        raise FileExistsError(f"{out} exists; pass --force to replace it")
    __version__ = srwnn_version()
    scenario = paper_scenario() if scenario is None else scenario
    check_samples(scenario, design.params.T)
    z0, A0 = initial_state(design, scenario, seed)
    x0 = z0[state_layout(design).slices["x"]]
    layout = fmu_layout(design, kind, A0, x0 if kind == "closed-loop" else None)
    fingerprint, how = design.fingerprint(), "Design.fingerprint()"
    source, header, sizes, _ = generate_sources(design, scenario, "double")
    digest = source_hash(source, header)
    identifier = MODEL_IDENTIFIER[kind]
    # The GUID names everything the binary and the XML must agree on: the design, the kind
    # and version, the generated controller, the variable table, the interface code.
    table = json_text([[v.name, v.vr, v.causality] for v in layout.variables])
    guid = _guid(fingerprint, kind, fmi, digest, table, json_text(A0.tolist()),
                 json_text(x0.tolist()), interface_sha256(fmi))
    period = float(design.params.T)
    files = fmu_sources(layout, source, header, guid=guid, fingerprint=fingerprint,
                        period=period, fmi=fmi)
    names = {
        "model_name": f"srwnn {kind}: {design.name}",
        "description": (f"SRWNN adaptive backstepping yaw {kind} ({design.name}), generated "
                        f"by srwnn {__version__} from the verified CasADi graphs; one "
                        f"communication step is one sample of T = {period!r} s"),
        "generation_tool": f"srwnn {__version__} (CasADi {ca.__version__})",
        "annotation": {"fingerprint": fingerprint, "fingerprintMethod": how,
                       "name": design.name, "metadata": METADATA,
                       "certified": "true" if certificate else "false"},
    }
    if fmi == "2":
        xml = model_description_xml(layout, guid=guid, period=period,
                                    stop_time=float(scenario.horizon),
                                    source_files=c_files(fmi), **names)
    else:
        xml = model_description_xml3(layout, token=guid, period=period,
                                     stop_time=float(scenario.horizon), **names)
        files["buildDescription.xml"] = build_description_xml(identifier, c_files(fmi))
    entries: dict[str, bytes] = {"modelDescription.xml": xml.encode()}
    folder = host_platform(fmi)
    binary = None
    if folder is not None:
        binary = f"binaries/{folder}/{identifier}.so"
        entries[binary] = _compile(files, identifier, fmi)
    for name in sorted(files):
        entries[f"sources/{name}"] = files[name].encode()
    metadata = {
        "generator": f"srwnn {__version__} export-fmu", "casadi": ca.__version__,
        "fmi_version": f"{fmi}.0", "kind": kind, "model_identifier": identifier, "guid": guid,
        "design": {"fingerprint": fingerprint, "name": design.name},
        "fingerprint_method": how, "description": design.describe(),
        "params": design.params.to_dict(), "scenario": _scenario_record(scenario),
        "seed": int(seed), "A0": A0.tolist(), "x0": x0.tolist(),
        "sample_period": period, "sizes": sizes, "source_sha256": digest,
        "graph_sha256": graph_hash(design, scenario),
        "sha256": {name: hashlib.sha256(data).hexdigest() for name, data in entries.items()},
        "binary": binary, "binary_platform_missing": None if folder else
        f"no binary: {sys.platform}/{platform.machine()} is not x86-64 Linux (a source FMU)",
        "certificate": certificate,
        "variables": [{"name": v.name, "valueReference": v.vr, "causality": v.causality,
                       "unit": v.unit} for v in layout.variables],
    }
    entries[METADATA] = json_text(metadata).encode()
    _write_zip(out, entries, overwrite=force)
    return FMUExport(out, kind, fmi, guid, fingerprint, identifier, tuple(entries), binary,
                     metadata, xml)

