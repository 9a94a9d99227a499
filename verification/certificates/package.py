"""The certificate a generated C package carries, and the check that it still holds.

:func:`certificate` collects what srwnn verified of a design for its C: the rounding bound of
the step (:mod:`srwnn.verification.certificates.rounding`) and the error measured against CasADi's
VM, the
results of ``run_checks(design, quick=True)``, the Theorem 1 verdict, ``design.describe()``
and the hash of the CasADi graph the C came from. :func:`check_package` re-derives all of it
from the manifest: it regenerates every file and proves them identical to the ones on disk,
recomputes the graph hash and the bound, reruns the checks, and runs the package's own C
(compiled from the files on disk) against the VM. Any difference is a named failure.
"""

from __future__ import annotations

import json
import math
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from srwnn.numeric.codegen.binding import CompiledController
from srwnn.numeric.codegen.compile import compile_cached
from srwnn.numeric.codegen.package import graph_hash, package_texts
from srwnn.numeric.codegen.sources import BASENAME, MANIFEST
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import Scenario, paper_scenario
from srwnn.verification.certificates.manifest_entry import check_sampled_entry
from srwnn.verification.certificates.rounding import OperatingBox, measured_error, rounding_bound

#: Points of the box the certificate's measured error and the equivalence test use.
N_MEASURE = 10_000
N_EQUIVALENCE = 2_000
_CHECKS: dict[tuple, list[dict]] = {}


def _jsonable(obj: object) -> object:
    # describe() and verdicts may hold tuples or numpy scalars; JSON-normalise them once so
    # the manifest and a fresh computation compare equal.
    return json.loads(json.dumps(obj, default=str))


def design_checks(design: Design) -> list[dict]:
    """``run_checks(design, quick=True)`` as dicts (cached per design in this process)."""
    from srwnn.verification.checks import run_checks

    key = design.key()
    if key not in _CHECKS:
        _CHECKS[key] = [_jsonable(r.to_dict()) for r in run_checks(design, quick=True)]
    return _CHECKS[key]


def _verdict(design: Design) -> object:
    from srwnn.verification.proofs.theorem1 import theorem1_verdict

    return _jsonable(theorem1_verdict(design))


def certificate(design: Design, precision: str = "double", scenario: Scenario | None = None,
                *, n_measure: int = N_MEASURE, checks: bool = True) -> dict[str, object]:
    """Everything the manifest records of the design's verification.

    Parameters
    ----------
    design : Design
    precision : {"double", "single"}
    scenario : Scenario, optional
    n_measure : int
        Box points of the measured error.
    checks : bool
        Run ``run_checks`` (about 20 s); without, the certificate says so.
    """
    bound = rounding_bound(design, precision)
    meas = measured_error(design, precision, n_measure)
    return {
        "design": _jsonable(design.describe()),
        "graph_sha256": graph_hash(design, scenario),
        "precision": precision,
        "rounding": bound.to_dict(),
        "measured_error": meas, "measured_n": n_measure,
        "bound_holds": _bound_holds(bound.outputs, meas, rounding_bound(design, "double")
                                    .outputs if precision == "single" else None),
        "checks": design_checks(design) if checks else None,
        "theorem1": _verdict(design),
    }


def _bound_holds(bound: dict, meas: dict, vm_bound: dict | None) -> bool:
    # measured = |C - VM| <= |C - exact| + |VM - exact|: the VM's own (double) bound is added.
    for k, b in bound.items():
        extra = vm_bound[k] if vm_bound else [0.0] * len(b)
        if any(m > x + y for m, x, y in zip(meas[k], b, extra, strict=True)):
            return False
    return True


@dataclass
class PackageReport:
    """What :func:`check_package` found: ``ok`` only if every item holds."""

    directory: str
    failures: list[str] = field(default_factory=list)
    passed: list[str] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        """Every item held."""
        return not self.failures

    def to_dict(self) -> dict[str, object]:
        """Strict-JSON form."""
        return {"directory": self.directory, "ok": self.ok, "failures": self.failures,
                "passed": self.passed, "seconds": self.seconds}


def _read_manifest(directory: Path) -> dict:
    path = directory / MANIFEST
    if not path.is_file():
        raise ValueError(f"{str(directory)!r} holds no {MANIFEST}: not an srwnn package")
    try:
        man = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ValueError(f"{path}: unreadable manifest ({exc})") from None
    if not isinstance(man, dict):
        raise ValueError(f"{path}: the manifest is not a JSON object")
    return man


def design_from_manifest(man: dict) -> tuple[Design, Scenario]:
    """The design and scenario a manifest names (designs built from ControllerParams).

    Raises
    ------
    ValueError
        The manifest's params or scenario cannot be rebuilt.
    """
    raw = dict(man.get("params") or {})
    if raw.get("delta_max") == "inf":
        raw["delta_max"] = math.inf
    try:
        params = ControllerParams(**raw)
    except TypeError as exc:
        raise ValueError(f"manifest params: {exc}") from None
    sc = man.get("scenario") or {}
    scenario = paper_scenario(bool(sc.get("disturbance", True)))
    return paper_design(params=params), scenario


def _first_difference(a: str, b: str) -> str:
    for i, (x, y) in enumerate(zip(a.splitlines(), b.splitlines(), strict=False), start=1):
        if x != y:
            return f"line {i}: {x.strip()[:80]!r} != regenerated {y.strip()[:80]!r}"
    return "length differs"


def check_package(directory: str | Path, *, checks: bool = True,
                  n_equivalence: int = N_EQUIVALENCE) -> PackageReport:
    """Prove that the package in ``directory`` is the verified design's, or say why not.

    Raises
    ------
    ValueError
        No readable manifest, or one whose design cannot be rebuilt.
    """
    t0 = time.perf_counter()
    directory = Path(directory)
    man = _read_manifest(directory)
    design, scenario = design_from_manifest(man)
    rep = PackageReport(str(directory))
    precision, target = man.get("precision", "double"), man.get("target")
    texts, _, _, _ = package_texts(design, scenario, seed=int(man.get("seed", 0)),
                                   precision=precision, target=target)
    texts.pop("README.md")
    for name, text in texts.items():
        path = directory / name
        if not path.is_file():
            rep.failures.append(f"{name} is missing")
        elif path.read_text() != text:
            rep.failures.append(f"{name} differs from the regeneration from the manifest: "
                                f"{_first_difference(path.read_text(), text)}")
    if not rep.failures:
        rep.passed.append(f"{len(texts)} generated files identical to the regeneration")
    cert = man.get("certificate")
    if not isinstance(cert, dict):
        rep.failures.append("the manifest carries no certificate (generated with "
                            "--no-certificate?)")
        rep.seconds = time.perf_counter() - t0
        return rep
    gh = graph_hash(design, scenario)
    for what, recorded, fresh in (
            ("graph hash", cert.get("graph_sha256"), gh),
            ("graph hash (top level)", man.get("graph_sha256"), gh),
            ("design", cert.get("design"), _jsonable(design.describe())),
            ("rounding bound", cert.get("rounding"), _jsonable(
                rounding_bound(design, precision).to_dict())),
            ("Theorem 1 verdict", cert.get("theorem1"), _verdict(design))):
        (rep.passed if recorded == fresh else rep.failures).append(
            f"{what} {'matches' if recorded == fresh else 'differs from'} the recomputation")
    check_sampled_entry(design, cert, rep.passed, rep.failures)
    if checks:
        fresh_checks = design_checks(design)
        if cert.get("checks") != fresh_checks:
            rep.failures.append("the recorded check results differ from a rerun")
        failed = [c["name"] for c in fresh_checks if not c.get("passed")]
        (rep.failures if failed else rep.passed).append(
            f"checks rerun: {len(fresh_checks) - len(failed)} of {len(fresh_checks)} pass"
            + (f"; failing: {', '.join(failed)}" if failed else ""))
    _equivalence(directory, design, scenario, man, cert, rep, n_equivalence)
    rep.seconds = time.perf_counter() - t0
    return rep


def _equivalence(directory: Path, design: Design, scenario: Scenario, man: dict, cert: dict,
                 rep: PackageReport, n: int) -> None:
    """The package's own C (from the files on disk) against the CasADi VM on box points."""
    precision = man.get("precision", "double")
    with tempfile.TemporaryDirectory(prefix="srwnn-chk-") as tmp:
        lib = compile_cached([directory / f"{BASENAME}.c", directory / f"{BASENAME}.h"],
                             name=f"{BASENAME}-check-{precision}", include_dirs=[tmp])
    ctrl = CompiledController(lib, man["sizes"], design, scenario,
                              man.get("source_sha256", ""), precision=precision)
    box = OperatingBox(**cert["rounding"]["box"])
    pts = box.sample(design, n, np.random.default_rng(12345))
    meas = measured_error(design, precision, n, inputs=pts, ctrl=ctrl)
    bound = rounding_bound(design, precision, box).outputs
    vm = rounding_bound(design, "double", box).outputs
    if precision == "double":
        bound = {k: [2 * b for b in v] for k, v in bound.items()}
    ok = _bound_holds(bound, meas, vm if precision == "single" else None)
    worst = {k: max(v, default=0.0) for k, v in meas.items()}
    (rep.passed if ok else rep.failures).append(
        f"compiled package vs CasADi VM on {n} box points: max error {worst} "
        f"{'within' if ok else 'EXCEEDS'} the rounding bound")
