"""`srwnn check-package`: every file and manifest field accounted for, any design, the C contract.

Issue 15 items 4 and 8 (tampering, malformed manifests, user and sway-yaw designs) and issue 20
hole 3 (the step's output check exercised, and a planted template bug caught).
"""

from __future__ import annotations

import dataclasses
import json
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from srwnn import cli
from srwnn.design_file import load_design_file
from srwnn.numeric.codegen import sources
from srwnn.numeric.codegen.package import generate_c_package
from srwnn.numeric.codegen.readme import readme_sections
from srwnn.numeric.codegen.sources import BASENAME, MANIFEST
from srwnn.numeric.codegen.spec import (
    encode_graph,
    encode_text,
    graph_text,
    render_package,
    spec_from_design,
)
from srwnn.symbolic.design import paper_design
from srwnn.verification.certificates import c_certificate
from srwnn.verification.certificates import package as package_module
from srwnn.verification.certificates.package import certificate, check_package
from srwnn.verification.certificates.package_files import sha256_bytes

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
DESIGN = paper_design()
_MAKE = shutil.which("make") is not None
needs_make = pytest.mark.skipif(not _MAKE, reason="make is not installed")
#: Tampers that build with the package's Makefile first.
_BUILDS = {"replaced prebuilt .so", ".so built with other flags"}


def _check(pkg: Path, **kw: object) -> package_module.PackageReport:
    return check_package(pkg, checks=False, n_equivalence=100, **kw)


def _copy(src: Path, tmp_path: Path, name: str = "p") -> Path:
    dst = tmp_path / name
    shutil.copytree(src, dst, symlinks=True)
    return dst


def _edit_manifest(pkg: Path, edit: Callable[[dict], None]) -> None:
    man = json.loads((pkg / MANIFEST).read_text())
    edit(man)
    (pkg / MANIFEST).write_text(json.dumps(man))


@pytest.fixture(scope="module")
def pkg(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The paper design in double precision, certified (checks run once: about 15 s)."""
    out = tmp_path_factory.mktemp("cp") / "pkg"
    generate_c_package(DESIGN, out, certificate=certificate(DESIGN, n_measure=300))
    return out


@pytest.fixture(scope="module")
def m4_pkg(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Single precision with the Cortex-M4 target (its figures are recomputed too)."""
    out = tmp_path_factory.mktemp("cp4") / "pkg"
    cert = certificate(DESIGN, "single", n_measure=300, checks=False)
    assert cert["bound_holds"]
    generate_c_package(DESIGN, out, precision="single", target="cortex-m4", certificate=cert)
    return out


def test_a_fresh_package_passes(pkg: Path, m4_pkg: Path) -> None:
    for p in (pkg, m4_pkg):
        rep = _check(p)
        assert rep.ok, rep.failures
        assert any("C step contract" in line for line in rep.passed)
        assert any("byte-identical" in line for line in rep.passed)
        assert any(s.startswith("certificate.checks: ") for s in rep.skipped), rep.skipped
        assert rep.design == DESIGN.identity()
        assert any("design (fingerprint and name): equals" in line for line in rep.passed)


def test_the_checks_are_rerun_and_compared(pkg: Path, tmp_path: Path) -> None:
    """The certificate's checks (rerun on the design rebuilt from the manifest) and what did
    not apply; an edited check result fails."""
    rep = check_package(pkg, n_equivalence=100)
    assert rep.ok, rep.failures
    assert any(line.startswith("checks rerun: ") for line in rep.passed)
    assert any("certificate.checks (rerun): equals" in line for line in rep.passed)
    p = _copy(pkg, tmp_path)
    _edit_manifest(p, lambda m: m["certificate"]["checks"][0].__setitem__("figure", 123.0))
    _edit_manifest(p, lambda m: m["certificate"]["checks_skipped"].pop())
    rep = check_package(p, n_equivalence=100)
    assert any("certificate.checks (rerun): differs" in f for f in rep.failures), rep.failures
    assert any("certificate.checks_skipped" in f and "differs" in f for f in rep.failures)


def _sign_flip(p: Path) -> None:
    text = (p / "README.md").read_text()
    assert "delta = -dr" in text
    (p / "README.md").write_text(text.replace("delta = -dr", "delta = +dr"))


def _literal(p: Path) -> None:
    src = (p / f"{BASENAME}.c").read_text()
    lit = re.search(r"=(-?\d\.\d{4,}e[-+]\d\d);", src).group(1)
    (p / f"{BASENAME}.c").write_text(src.replace(lit, "1.5e+00", 1))


def _replaced_so(p: Path) -> None:
    subprocess.run(["make", "-s", "-C", str(p), f"lib{BASENAME}.so"], check=True)
    (p / f"lib{BASENAME}.so").write_bytes(b"\x7fELF not the build of the checked sources")


def _other_flags(p: Path) -> None:
    subprocess.run(["make", "-s", "-C", str(p), f"lib{BASENAME}.so", "CFLAGS=-O0"], check=True)


def _symlink(p: Path) -> None:
    (p / "example_main.c").unlink()
    (p / "example_main.c").symlink_to(p.parent / "elsewhere.c")


def _crlf(p: Path) -> None:
    (p / "Makefile").write_bytes((p / "Makefile").read_bytes().replace(b"\n", b"\r\n"))


def _manifest(edit: Callable[[dict], None]) -> Callable[[Path], None]:
    return lambda p: _edit_manifest(p, edit)


def _edit_serialized(m: dict) -> None:
    """A gain edited inside the serialized design (its recorded fingerprint kept)."""
    text = graph_text(m["design_serialized"], "design_serialized")
    assert '"k1": 0.5' in text
    m["design_serialized"] = encode_text(text.replace('"k1": 0.5', '"k1": 0.6', 1))


#: Each tamper of issue 15 item 8 (and a few more) and a piece of the failure that names it.
TAMPERS = {
    "README rudder sign flipped": (_sign_flip, "README.md differs"),
    "edited literal in the C": (_literal, f"{BASENAME}.c differs"),
    "extra evil.c": (lambda p: (p / "evil.c").write_text("int evil;\n"),
                     "evil.c is not a file of the package"),
    "extra math_override.h": (lambda p: (p / "math_override.h").write_text("#define exp(x) 0\n"),
                              "math_override.h is not a file of the package"),
    "a sub-folder": (lambda p: (p / "sub").mkdir(), "sub/ is a folder"),
    "a symbolic link": (_symlink, "example_main.c is a symbolic link"),
    "CRLF line endings": (_crlf, "Makefile differs"),
    "replaced prebuilt .so": (_replaced_so, f"lib{BASENAME}.so differs from a rebuild"),
    ".so built with other flags": (_other_flags, f"lib{BASENAME}.so differs from a rebuild"),
    "measured_error": (_manifest(lambda m: m["certificate"]["measured_error"]["delta"]
                                 .__setitem__(0, 1e-30)), "certificate.measured_error"),
    "bound_holds": (_manifest(lambda m: m["certificate"].__setitem__("bound_holds", False)),
                    "certificate.bound_holds"),
    "sha256": (_manifest(lambda m: m["sha256"].__setitem__("Makefile", "0" * 64)),
               "sha256 differs from the regeneration for: Makefile"),
    "source_sha256": (_manifest(lambda m: m.__setitem__("source_sha256", "0" * 64)),
                      "source_sha256: differs"),
    "rounding bound": (_manifest(lambda m: m["certificate"]["rounding"]["outputs"]["delta"]
                                 .__setitem__(0, 1e-30)), "certificate.rounding"),
    "Theorem 1 verdict": (_manifest(lambda m: m["certificate"]["theorem1"]
                                    .__setitem__("proved", False)), "certificate.theorem1"),
    "ultimate bound": (_manifest(lambda m: m["certificate"].__setitem__(
        "ultimate_bound", {"modification": "none", "proved": True})),
        "certificate.ultimate_bound"),
    "gain k1": (_manifest(lambda m: m["params"].__setitem__("k1", 0.6)),
                f"{BASENAME}.h differs"),
    "initial state z0": (_manifest(lambda m: m["z0"].__setitem__(2, 0.123)),
                         "example_main.c differs"),
    "input_max": (_manifest(lambda m: m.__setitem__("input_max", 1e300)),
                  f"{BASENAME}.h differs"),
    "graph_sha256": (_manifest(lambda m: m.__setitem__("graph_sha256", "0" * 64)),
                     "graph_sha256 of the serialized graphs: differs"),
    "an extra manifest field": (_manifest(lambda m: m.__setitem__("note", "trust me")),
                                "manifest field 'note' is not one srwnn codegen writes"),
    "an extra certificate field": (_manifest(lambda m: m["certificate"].__setitem__("ok", 1)),
                                   "certificate field 'ok'"),
    "no certificate": (_manifest(lambda m: m.__setitem__("certificate", None)),
                       "carries no certificate"),
    "design fingerprint": (_manifest(lambda m: m["design"].__setitem__("fingerprint", "0" * 64)),
                           "design (fingerprint and name): differs"),
    "design name": (_manifest(lambda m: m["design"].__setitem__("name", "a verified design")),
                    "design (fingerprint and name): differs"),
    "design_summary": (_manifest(lambda m: m["design_summary"].__setitem__("lyapunov", "V4")),
                       "design_summary: differs"),
    "design_serialized edited": (_manifest(_edit_serialized), "not re-derived"),
}


@pytest.mark.parametrize("name", list(TAMPERS))
def test_each_tamper_fails_with_its_reason(pkg: Path, tmp_path: Path, name: str) -> None:
    edit, want = TAMPERS[name]
    if name in _BUILDS and not _MAKE:
        pytest.skip("make is not installed")
    p = _copy(pkg, tmp_path)
    edit(p)
    rep = _check(p)
    assert not rep.ok, name
    assert any(want in f for f in rep.failures), (name, rep.failures)


def test_target_figures_are_re_measured(m4_pkg: Path, tmp_path: Path) -> None:
    p = _copy(m4_pkg, tmp_path)
    _edit_manifest(p, lambda m: m["target_figures"]["flops_per_step"].__setitem__("total", 1))
    rep = _check(p)
    assert any("target_figures" in f for f in rep.failures), rep.failures


@needs_make
def test_build_products_of_the_makefile_are_accounted_for(pkg: Path, tmp_path: Path) -> None:
    p = _copy(pkg, tmp_path)
    subprocess.run(["make", "-s", "-C", str(p), "all"], check=True)
    rep = _check(p)
    assert rep.ok, rep.failures
    assert any(f"lib{BASENAME}.so" in line and "identical to a rebuild" in line
               for line in rep.passed)


#: Malformed manifests: bad input, one line (ValueError naming the field).
MALFORMED = {
    "seed null": (lambda m: m.__setitem__("seed", None), "'seed' must be an integer"),
    "sizes missing": (lambda m: m.pop("sizes"), "'sizes' is missing"),
    "rounding entry missing": (lambda m: m["certificate"]["rounding"].pop("outputs"),
                               "'certificate.rounding.outputs' is missing"),
    "measured_n huge": (lambda m: m["certificate"].__setitem__("measured_n", 10**9),
                        "'certificate.measured_n'"),
    "graph not CasADi": (lambda m: m["graphs"].__setitem__("step", "AAAA"), "'graphs.step'"),
    "z0 too short": (lambda m: m.__setitem__("z0", [0.0]), "'z0' must have"),
    "params not valid": (lambda m: m["params"].__setitem__("k1", -1.0), "k1"),
    "design not an identity": (lambda m: m["design"].pop("fingerprint"), "'design' must be"),
    "design_serialized missing": (lambda m: m.pop("design_serialized"),
                                  "'design_serialized' is missing"),
    "design_serialized not encoded": (lambda m: m.__setitem__("design_serialized", "{}"),
                                      "'design_serialized'"),
    "design_summary without n_wavelets": (lambda m: m["design_summary"].pop("n_wavelets"),
                                          "'design_summary.n_wavelets'"),
}


@pytest.mark.parametrize("name", list(MALFORMED))
def test_a_malformed_manifest_is_a_value_error_naming_the_field(pkg: Path, tmp_path: Path,
                                                                name: str) -> None:
    edit, want = MALFORMED[name]
    p = _copy(pkg, tmp_path)
    _edit_manifest(p, edit)
    with pytest.raises(ValueError, match=re.escape(want)):
        _check(p)


def test_a_non_strict_or_missing_manifest_is_a_value_error(pkg: Path, tmp_path: Path) -> None:
    p = _copy(pkg, tmp_path)
    (p / MANIFEST).write_text((p / MANIFEST).read_text().replace('"seed": 0', '"seed": NaN'))
    with pytest.raises(ValueError, match="NaN"):
        _check(p)
    with pytest.raises(ValueError, match="not an srwnn package"):
        _check(tmp_path / "nothing")


def test_a_forged_consistent_package_of_other_graphs_fails(pkg: Path, tmp_path: Path) -> None:
    """Every file and digest made consistent with another design's graphs: only the design
    can tell, and does."""
    p = _copy(pkg, tmp_path)
    other = spec_from_design(paper_design(k1=0.6))
    man = json.loads((p / MANIFEST).read_text())
    man["graphs"] = {"encoding": man["graphs"]["encoding"], "step": encode_graph(other.step),
                     "sample": encode_graph(other.sample)}
    man["graph_sha256"] = other.graph_sha256
    forged = dataclasses.replace(spec_from_design(DESIGN), step=other.step, sample=other.sample)
    texts, digest, _, _ = render_package(forged)
    man["source_sha256"] = digest
    texts["README.md"] += readme_sections({"target": None, "target_figures": None,
                                           "certificate": man["certificate"]})
    for name, text in texts.items():
        (p / name).write_text(text)
    man["sha256"] = {n: sha256_bytes(t.encode()) for n, t in texts.items()}
    (p / MANIFEST).write_text(json.dumps(man))
    rep = _check(p)
    assert any("the design's own" in f for f in rep.failures), rep.failures
    # nothing the design-free half recomputes noticed: the forgery was consistent
    assert not any("differs from the regeneration" in f for f in rep.failures), rep.failures


def _drop_line(needle: str) -> Callable[[str], object]:
    real = sources.template

    def template(name: str) -> object:
        tmpl = real(name)
        if name != "api.c.tmpl":
            return tmpl
        assert needle in tmpl.template
        return type(tmpl)(tmpl.template.replace(needle, "", 1))

    return template


#: Bugs planted in the step's template (issue 20 hole 3 and its relatives).
PLANTED = {
    "delta check removed": ("\n        || !srwnn_within(delta, 1, SRWNN_DELTA_LIMIT)",
                            "delta[0] = nan injected"),
    "A_next check removed": ("\n        || !srwnn_within(A_next, SRWNN_N_A, SRWNN_INPUT_MAX)",
                             "A_next[0] = nan injected"),
    "x check removed": ("!srwnn_within(x, SRWNN_N_X, SRWNN_INPUT_MAX)\n      || ",
                        "x[0] = nan"),
    "safe output not written": ("    *delta = 0;\n", "not the safe output"),
}


@pytest.mark.parametrize("name", list(PLANTED))
def test_check_package_catches_a_bug_planted_in_the_template(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str) -> None:
    needle, want = PLANTED[name]
    monkeypatch.setattr(sources, "template", _drop_line(needle))
    out = tmp_path / "bug"
    generate_c_package(DESIGN, out, certificate=certificate(DESIGN, n_measure=50,
                                                              checks=False))
    rep = _check(out)
    assert not rep.ok
    assert any("C step contract" in f and want in f for f in rep.failures), rep.failures
    # the regeneration uses the same (wrong) template: only the exercise sees the bug
    assert not any("differs" in f for f in rep.failures), rep.failures


def _user_module() -> object:
    sys.path.insert(0, str(EXAMPLES))
    try:
        import your_own_design
    finally:
        sys.path.remove(str(EXAMPLES))
    return your_own_design


def test_a_user_design_package_is_checked_from_its_manifest(tmp_path: Path) -> None:
    """Issue 15 item 4: the design of examples/your_own_design.py (a Nomoto ship and an RBF
    network of the user's) is rebuilt from the manifest (Design.deserialize) and every field
    re-derived; what needs the network's initial-weight draw (not carried) is skipped."""
    mod = _user_module()
    design, scenario = mod.user_design(), mod.ship_scenario()
    out = tmp_path / "user"
    cert = certificate(design, scenario=scenario, n_measure=200)
    assert all(c["passed"] for c in cert["checks"])
    generate_c_package(design, out, scenario, certificate=cert)
    rep = check_package(out, n_equivalence=100, scenario=scenario)
    assert rep.ok, rep.failures
    assert rep.design == design.identity()
    assert any("byte-identical" in line for line in rep.passed)
    assert any("certificate.checks (rerun): equals" in line for line in rep.passed)
    assert any(s.startswith("z0: the initial weights") for s in rep.skipped)
    assert any("matched teacher" in s and "initial-weight draw" in s for s in rep.skipped)
    # the scenario is code: without it the design half is not re-derived, and says so
    rep = _check(out)
    assert [f for f in rep.failures if "not re-derived" in f] == rep.failures != []
    # the user's own design lends its draw: z0 is re-derived too
    rep = _check(out, design=design, scenario=scenario)
    assert rep.ok, rep.failures
    assert not any(s.startswith("z0") for s in rep.skipped)
    # another design is not the package's; an edited literal fails
    rep = _check(out, design=design.replace(k2=1.1), scenario=scenario)
    assert any("the design's own" in f for f in rep.failures), rep.failures
    assert any("the given design's fingerprint" in f for f in rep.failures), rep.failures
    p = _copy(out, tmp_path, "edited")
    _literal(p)
    rep = _check(p, scenario=scenario)
    assert any(f"{BASENAME}.c differs" in f for f in rep.failures)


def test_a_sway_yaw_package_passes_and_fails_on_an_edit(tmp_path: Path) -> None:
    """examples/sway_yaw.toml: REMUS's sway-yaw plant with the sigma-modification."""
    design = load_design_file(EXAMPLES / "sway_yaw.toml")
    assert design.plant.kind == "sway-yaw" and design.modification.name == "sigma"
    out = tmp_path / "sway"
    cert = certificate(design, n_measure=200, checks=False)
    assert "not_derived" in cert["rounding"] and cert["bound_holds"] is None  # atan2
    assert cert["ultimate_bound"]["modification"] == "sigma"
    generate_c_package(design, out, certificate=cert)
    rep = _check(out)
    assert rep.ok, rep.failures
    assert rep.design == design.identity()
    assert any("rounding bound: not derived" in s for s in rep.skipped)
    edited = _copy(out, tmp_path, "lit")
    _literal(edited)
    assert any(f"{BASENAME}.c differs" in f for f in _check(edited).failures)
    _edit_manifest(out, lambda m: m["certificate"]["measured_error"]["delta"]
                   .__setitem__(0, 1e-30))
    assert any("certificate.measured_error" in f for f in _check(out).failures)


def test_the_robust_bound_is_recorded_and_rechecked(tmp_path: Path) -> None:
    design = paper_design(modification="sigma")
    cert = certificate(design, n_measure=100, checks=False)
    ub = cert["ultimate_bound"]
    assert ub["proved"] and ub["c"] > 0 and ub["E1_max"] > 0
    out = tmp_path / "sigma"
    generate_c_package(design, out, certificate=cert)
    assert "ultimate bound V3_dot <= -c V3 + b proved" in (out / "README.md").read_text()
    assert _check(out).ok
    _edit_manifest(out, lambda m: m["certificate"]["ultimate_bound"].__setitem__("E1_max", 0.1))
    rep = _check(out)
    assert any("certificate.ultimate_bound" in f for f in rep.failures), rep.failures


# ---- the command line -------------------------------------------------------------------

@pytest.fixture
def quick_checks(monkeypatch: pytest.MonkeyPatch) -> list[dict]:
    """The CLI reruns the design's checks (20 s); a fixed list stands in for them here."""
    fake = [{"name": "a stand-in check", "passed": True}]
    for module in (package_module, c_certificate):  # the certificate and its recheck
        monkeypatch.setattr(module, "checks_record",
                            lambda design: {"checks": fake, "skipped": []})
    monkeypatch.setattr(c_certificate, "design_checks", lambda design: fake)
    return fake


def test_cli_exit_codes(tmp_path: Path, quick_checks: list[dict],
                        capsys: pytest.CaptureFixture) -> None:
    p = tmp_path / "p"
    generate_c_package(DESIGN, p, certificate=certificate(DESIGN, n_measure=100))
    assert cli.main(["check-package", str(p)]) == 0
    out = capsys.readouterr().out
    assert "check-package: all hold" in out and "ok: C step contract" in out
    (p / "evil.c").write_text("int evil;\n")
    assert cli.main(["check-package", str(p), "--json"]) == 1
    rep = json.loads(capsys.readouterr().out)
    assert not rep["ok"] and any("evil.c" in f for f in rep["failures"])
    assert rep["design"] == DESIGN.identity()
    _edit_manifest(p, lambda m: m.__setitem__("seed", None))
    assert cli.main(["check-package", str(p)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "'seed'" in err[0], err
    assert cli.main(["check-package", str(tmp_path / "nothing")]) == 2


def test_cli_the_user_design_file_passes_and_names_its_design(
        tmp_path: Path, quick_checks: list[dict], capsys: pytest.CaptureFixture) -> None:
    """`srwnn codegen --design examples/nomoto.toml` then `srwnn check-package DIR`: rebuilt
    from the manifest alone; --design FILE lends the network's draw; the JSON names the
    design as `srwnn design --show --json` does."""
    toml = str(EXAMPLES / "nomoto.toml")
    out = tmp_path / "c"
    assert cli.main(["codegen", "--out", str(out), "--design", toml, "--k2", "1.2"]) == 0
    capsys.readouterr()
    assert cli.main(["design", "--show", "--json", "--design", toml, "--k2", "1.2"]) == 0
    want = json.loads(capsys.readouterr().out)["design"]
    assert cli.main(["check-package", str(out), "--json"]) == 0, capsys.readouterr().err
    rep = json.loads(capsys.readouterr().out)
    assert rep["ok"] and rep["design"] == want
    assert any(s.startswith("z0: the initial weights") for s in rep["skipped"])
    assert cli.main(["check-package", str(out), "--json", "--design", toml]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["ok"] and not any(s.startswith("z0") for s in rep["skipped"]), rep
    _literal(out)
    assert cli.main(["check-package", str(out)]) == 1
    assert f"{BASENAME}.c differs" in capsys.readouterr().err
