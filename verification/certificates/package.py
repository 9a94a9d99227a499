"""The check that a generated C package still holds its certificate (``srwnn check-package``).

The certificate is :func:`srwnn.verification.certificates.c_certificate.certificate`
(re-exported here).
:func:`check_package` re-derives every field of the manifest, in two halves:

1. **without the design**, from the serialized step and sample the manifest carries: every
   file regenerated and compared byte for byte (the README with its certificate sections),
   every other file in the folder accounted for (:mod:`.package_files`), the digests, sizes
   and target figures recomputed, and the C step's safety contract exercised
   (:mod:`.step_contract`). This works for any design;
2. **with the design**, rebuilt from the manifest's ``design_serialized``
   (:func:`design_from_manifest`, ``Design.deserialize``): its identity, summary, graphs,
   initial state and description equal to the manifest's, the rounding bound, the measured
   error (re-measured on the package's own compiled C), ``bound_holds``, the checks (rerun),
   the Theorem 1 verdict and the robust bound recomputed, the compiled C step run against the
   VM within the bound, and the package's closed-loop rollout run over its scenario against
   its own sample chained (bit for bit) and the design's CasADi rollout
   (:mod:`.rollout_check`). A design the caller gives (its own objects, with the network's
   initial-weight draw the manifest does not carry) must have the manifest's fingerprint; its
   draw then re-derives ``example_main``'s initial weights too.

Any difference is a named failure; a manifest that is not well-formed is a ``ValueError``.
"""

from __future__ import annotations

import math
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from srwnn.numeric.codegen.binding import CompiledController
from srwnn.numeric.codegen.compile import compile_cached
from srwnn.numeric.codegen.embedded import arm_toolchain, count_flops, measure_target
from srwnn.numeric.codegen.manifest import (
    FIELDS,
    read_manifest,
    spec_from_manifest,
    validate_manifest,
)
from srwnn.numeric.codegen.package import GENERATOR
from srwnn.numeric.codegen.readme import readme_sections
from srwnn.numeric.codegen.sources import BASENAME, design_summary
from srwnn.numeric.codegen.spec import (
    PackageSpec,
    graph_digest,
    graph_text,
    render_package,
    spec_from_design,
)
from srwnn.numeric.state import state_layout
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.scenarios.catalog import Scenario, as_scenario
from srwnn.verification.certificates.c_certificate import (
    N_MEASURE,
    bound_holds,
    certificate,
    checks_record,
    jsonable,
    robust_bound,
    rounding_record,
    verdict,
)
from srwnn.verification.certificates.certificate_schema import (
    CERTIFICATE_KEYS,
    OPTIONAL_CERTIFICATE_KEYS,
    validate_certificate,
)
from srwnn.verification.certificates.manifest_entry import check_sampled_entry
from srwnn.verification.certificates.package_files import check_files
from srwnn.verification.certificates.rebuild import (
    DesignUnavailableError,
    design_from_manifest,
    scenario_from_manifest,
)
from srwnn.verification.certificates.rollout_check import check_rollout
from srwnn.verification.certificates.rounding import (
    OperatingBox,
    measured_error,
    rounding_bound,
)
from srwnn.verification.certificates.step_contract import check_step_contract
from srwnn.verification.checks import needs_teacher

#: Points of the box of the compiled-C-against-VM run.
N_EQUIVALENCE = 2_000

__all__ = ["N_EQUIVALENCE", "N_MEASURE", "DesignUnavailableError", "PackageReport",
           "certificate", "check_package", "design_from_manifest", "robust_bound"]


@dataclass
class PackageReport:
    """What :func:`check_package` found: ``ok`` only if every item holds.

    ``skipped`` names what was not re-derived and why (``checks=False``, a check that needs
    the initial-weight draw of a network the manifest cannot carry, a bound not derived).
    ``design`` is the identity of the design checked (``{"fingerprint", "name"}``): the
    rebuilt one, or the manifest's claim when it could not be rebuilt (a failure says so).
    """

    directory: str
    design: dict[str, str] | None = None
    failures: list[str] = field(default_factory=list)
    passed: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        """Every item held."""
        return not self.failures

    def to_dict(self) -> dict[str, object]:
        """Strict-JSON form."""
        return {"design": self.design, "directory": self.directory, "ok": self.ok,
                "failures": self.failures, "passed": self.passed, "skipped": self.skipped,
                "seconds": self.seconds}

    def compare(self, what: str, recorded: object, fresh: object) -> bool:
        """Record whether the manifest's ``what`` equals its recomputation."""
        same = jsonable(recorded) == jsonable(fresh)
        (self.passed if same else self.failures).append(
            f"{what}: {'equals' if same else 'differs from'} its recomputation")
        return same


def check_package(directory: str | Path, *, checks: bool = True,
                  n_equivalence: int = N_EQUIVALENCE, design: Design | None = None,
                  scenario: Scenario | None = None) -> PackageReport:
    """Prove that the package in ``directory`` is the verified design's, or say why not.

    Parameters
    ----------
    directory : str or pathlib.Path
    checks : bool
        Rerun the design's checks (about 20 s); ``False`` lists them as skipped.
    n_equivalence : int
        Box points of the compiled-C-against-VM run.
    design : Design, optional
        The design the package claims to be of, with its own objects (the network's
        initial-weight draw included, which the manifest cannot carry). It must have the
        manifest's fingerprint; the design rebuilt from the manifest is checked either way.
    scenario : Scenario, optional
        The scenario, for one built in Python (the catalog's are rebuilt by name).

    Raises
    ------
    ValueError
        No manifest, or one that is not well-formed (a field missing or of the wrong type,
        a graph CasADi cannot read), or a ``design``/``scenario`` of the wrong type.
    """
    t0 = time.perf_counter()
    directory = Path(directory)
    given = None if design is None else require_design(design)
    scenario = None if scenario is None else as_scenario(scenario)
    man = read_manifest(directory)
    validate_manifest(man)
    spec = spec_from_manifest(man)
    cert = man["certificate"]
    if cert is not None:
        validate_certificate(cert)
    rep = PackageReport(str(directory), design=dict(man["design"]))
    for name in sorted(set(man) - set(FIELDS)):
        rep.failures.append(f"manifest field {name!r} is not one srwnn codegen writes: "
                            "nothing recomputes it, so nothing vouches for it")
    texts = _design_free(man, spec, rep)
    check_files(directory, texts, man["sha256"], spec.target, rep.failures, rep.passed)
    check_step_contract(texts[f"{BASENAME}.c"], texts[f"{BASENAME}.h"], spec, rep.failures,
                        rep.passed)
    try:
        rebuilt = design_from_manifest(man)
        scenario = scenario_from_manifest(man) if scenario is None else scenario
    except DesignUnavailableError as exc:
        rep.failures.append(f"the design was not re-derived: {exc}; so its graphs, checks, "
                            "rounding bound, measured error, Theorem 1 verdict, robust "
                            "bound and closed-loop rollout are not re-checked")
    else:
        rep.design = rebuilt.identity()
        if given is not None:
            rep.compare("the given design's fingerprint (the manifest's design)",
                        man["design"]["fingerprint"], given.fingerprint())
        _with_design(directory, man, spec, rebuilt, given, scenario, rep, checks,
                     n_equivalence)
    rep.seconds = time.perf_counter() - t0
    return rep


def _design_free(man: dict, spec: PackageSpec, rep: PackageReport) -> dict[str, str]:
    """The fields recomputed from the serialized graphs alone; returns the full texts."""
    rep.compare("generator", man["generator"], GENERATOR)
    if man["casadi"] != ca.__version__:
        rep.failures.append(f"the package was generated with CasADi {man['casadi']}, this "
                            f"srwnn runs {ca.__version__}: the regeneration may differ for that "
                            "reason alone (check it with the same CasADi)")
    texts, digest, sizes, graph = render_package(spec)
    rep.compare("files", man["files"], spec.files)
    rep.compare("source_sha256", man["source_sha256"], digest)
    rep.compare("sizes", man["sizes"], sizes)
    rep.compare("sample_graph", man["sample_graph"], graph)
    rep.compare("graph_sha256 of the serialized graphs", man["graph_sha256"], graph_digest(
        graph_text(man["graphs"]["step"], "graphs.step"),
        graph_text(man["graphs"]["sample"], "graphs.sample")))
    figures = man["target_figures"]
    if (figures is None) != (spec.target is None):
        rep.failures.append("target_figures do not fit the target")
    elif figures is not None:
        _target_figures(figures, spec, texts, rep)
    texts["README.md"] += readme_sections(
        {"target": spec.target, "target_figures": figures, "certificate": man["certificate"]})
    return texts


def _target_figures(recorded: dict, spec: PackageSpec, texts: dict[str, str],
                    rep: PackageReport) -> None:
    fresh: dict[str, object] = {"flops_per_step": count_flops(spec.step)}
    ok, why = arm_toolchain()
    if ok:
        with tempfile.TemporaryDirectory(prefix="srwnn-cm4-") as tmp:
            for name, text in texts.items():
                (Path(tmp) / name).write_text(text)
            fresh.update(measure_target(tmp))
    elif "not_measured" in recorded:
        fresh["not_measured"] = recorded["not_measured"]  # nothing to re-measure either way
    else:
        rep.failures.append(f"target_figures cannot be re-measured here ({why})")
        return
    rep.compare("target_figures (flops, size and stack re-measured)", recorded, fresh)


def _with_design(directory: Path, man: dict, spec: PackageSpec, design: Design,
                 given: Design | None, scenario: Scenario, rep: PackageReport, checks: bool,
                 n_equivalence: int) -> None:
    """The fields only the design can recompute (``design`` is the one rebuilt from the
    manifest; ``given``, if any, only lends its network's initial-weight draw)."""
    rep.compare("design (fingerprint and name)", man["design"], design.identity())
    rep.compare("design_summary", man["design_summary"], design_summary(design))
    draw = given if given is not None else design
    A0 = None
    if draw.approximator.init is None:
        # a user network's draw is code the manifest does not carry: example_main's weights
        # are taken as recorded, the rest of z0 (plant state, memory) is still re-derived
        A0 = np.asarray(man["z0"], dtype=float)[state_layout(design).slices["A"]]
        rep.skipped.append("z0: the initial weights of the seed's draw are taken as recorded "
                           "(the network's initial-weight draw is Python code the manifest "
                           "does not carry; pass the design to re-derive them)")
    fresh = spec_from_design(draw, scenario, seed=spec.seed, precision=spec.precision,
                             target=spec.target, input_max=spec.input_max, A0=A0)
    rep.compare("the serialized graphs (graph hash of the design's own)", man["graph_sha256"],
                fresh.graph_sha256)
    rep.compare("z0 (the seed's initial state)", man["z0"], list(fresh.z0))
    rep.compare("n_steps", man["n_steps"], fresh.n_steps)
    rep.compare("params", man["params"], fresh.info.params)
    rep.compare("scenario", man["scenario"], fresh.info.scenario)
    rep.compare("the header's design parts", spec.info.design, fresh.info.design)
    ctrl = _package_controller(directory, man, design, scenario)
    check_rollout(ctrl, man["z0"], man["n_steps"], scenario, rep.failures, rep.passed,
                  rep.skipped)
    cert = man["certificate"]
    if cert is None:
        rep.failures.append("the manifest carries no certificate (generated with "
                            "--no-certificate?)")
        return
    for name in sorted(set(cert) - set(CERTIFICATE_KEYS) - set(OPTIONAL_CERTIFICATE_KEYS)):
        rep.failures.append(f"certificate field {name!r} is not one srwnn writes")
    precision = spec.precision
    rep.compare("certificate.design", cert["design"], design.describe())
    rep.compare("certificate.graph_sha256", cert["graph_sha256"], fresh.graph_sha256)
    rep.compare("certificate.precision", cert["precision"], precision)
    rep.compare("certificate.theorem1 (the Theorem 1 verdict)", cert["theorem1"],
                verdict(design))
    rep.compare("certificate.ultimate_bound (the robust modification's bound)",
                cert["ultimate_bound"], robust_bound(design))
    check_sampled_entry(design, cert, rep.passed, rep.failures)  # srwnn codegen --certify
    if checks:
        _checks(cert, design, rep)
    else:
        rep.skipped.append("certificate.checks: the design's checks were not rerun "
                           "(checks=False)")
    meas = measured_error(design, precision, cert["measured_n"], ctrl=ctrl)
    rep.compare(f"certificate.measured_error (re-measured on the package's C, "
                f"{cert['measured_n']} points)", cert["measured_error"], meas)
    rounding, holds = rounding_record(design, precision, meas)
    rep.compare("certificate.rounding (the rounding bound)", cert["rounding"], rounding)
    rep.compare("certificate.bound_holds", cert["bound_holds"], holds)
    if "not_derived" in rounding:
        rep.skipped.append(f"rounding bound: not derived for this design "
                           f"({rounding['not_derived']}); the measured error is re-measured, "
                           "nothing bounds it")
    else:
        _equivalence(design, ctrl, precision, rep, n_equivalence)


def _checks(cert: dict, design: Design, rep: PackageReport) -> None:
    """The certificate's checks against a rerun on the design the manifest carries."""
    fresh = checks_record(design)
    rep.compare("certificate.checks (rerun)", cert["checks"], fresh["checks"])
    rep.compare("certificate.checks_skipped (what did not apply, and why)",
                cert["checks_skipped"], fresh["skipped"])
    failed = [c["name"] for c in fresh["checks"] if not c.get("passed")]
    (rep.failures if failed else rep.passed).append(
        f"checks rerun: {len(fresh['checks']) - len(failed)} of {len(fresh['checks'])} pass"
        + (f"; failing: {', '.join(failed)}" if failed else ""))
    if design.approximator.init is None:
        rep.skipped += [f"check {name!r}: {why} (the network's initial-weight draw is Python "
                        "code the manifest does not carry; the certificate skipped it too)"
                        for name, why in fresh["skipped"] if why == needs_teacher(design)]


def _package_controller(directory: Path, man: dict, design: Design, scenario: Scenario
                        ) -> CompiledController:
    """The package's own C, compiled from the files on disk."""
    with tempfile.TemporaryDirectory(prefix="srwnn-chk-") as tmp:
        lib = compile_cached([directory / f"{BASENAME}.c", directory / f"{BASENAME}.h"],
                             name=f"{BASENAME}-check-{man['precision']}", include_dirs=[tmp])
    return CompiledController(lib, man["sizes"], design, scenario, man["source_sha256"],
                              precision=man["precision"], input_max=man["input_max"])


def _equivalence(design: Design, ctrl: CompiledController, precision: str,
                 rep: PackageReport, n: int) -> None:
    """The package's own C against the CasADi VM on fresh box points, within the bound."""
    box = OperatingBox()
    pts = box.sample(design, n, np.random.default_rng(12345))
    meas = measured_error(design, precision, n, inputs=pts, ctrl=ctrl)
    bound = rounding_bound(design, precision, box).outputs
    vm = rounding_bound(design, "double", box).outputs
    if precision == "double":
        bound = {k: [2 * b for b in v] for k, v in bound.items()}
    ok = bound_holds(bound, meas, vm if precision == "single" else None)
    worst = {k: max(v, default=0.0) for k, v in meas.items()}
    worst = {k: float(f"{v:.3g}") if math.isfinite(v) else v for k, v in worst.items()}
    unbounded = [k for k, v in bound.items() if not all(math.isfinite(b) for b in v)]
    (rep.passed if ok else rep.failures).append(
        f"compiled package vs CasADi VM on {n} box points: max error {worst} "
        f"{'within' if ok else 'EXCEEDS'} the rounding bound"
        + (f" ({', '.join(unbounded)}: no finite bound, measured only)" if unbounded else ""))
