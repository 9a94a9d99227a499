"""The generated C package: files, no-warning build, no malloc / no runtime, example MSE."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from srwnn.numeric.codegen import sources as codegen
from srwnn.numeric.codegen.compile import build_flags, compiler, run_compiler
from srwnn.numeric.codegen.package import generate_c_package
from srwnn.numeric.codegen.sources import BASENAME, MANIFEST, PACKAGE_FILES
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.errors import CompilationError
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import paper_scenario

PAPER = paper_design()

#: The issue's warning contract, plus -Werror so any warning fails the build.
ISSUE_FLAGS = ["-std=c99", "-Wall", "-Wextra", "-O3", "-Werror"]

#: External symbols generated code may need: libm and nothing else.
ALLOWED_UNDEFINED = {
    "exp", "sin", "cos", "tan", "log", "sqrt", "pow", "fabs", "fmin", "fmax", "tanh",
    "atan2", "asin", "acos", "atan", "sinh", "cosh", "floor", "ceil", "fmod", "erf", "log1p",
    "expm1", "copysign", "hypot", "sincos",
}


@pytest.fixture(scope="module")
def package(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("pkg") / "c"
    generate_c_package(PAPER, out, paper_scenario(), seed=0)
    return out


@pytest.fixture(scope="module")
def built_example(package: Path) -> Path:
    """example_main built by the package's own Makefile with the issue's flags."""
    if shutil.which("make") is None:
        pytest.skip("make is not installed")
    proc = subprocess.run(
        ["make", "-C", str(package), "example_main", f"CC={compiler()}",
         "CFLAGS=" + " ".join(ISSUE_FLAGS)],
        capture_output=True, text=True, check=False,
    )
    assert proc.returncode == 0, proc.stderr
    return package / "example_main"


def test_package_files_and_manifest(package: Path) -> None:
    names = {p.name for p in package.iterdir()}
    assert set(PACKAGE_FILES) | {MANIFEST} <= names
    man = json.loads((package / MANIFEST).read_text())
    assert man["sizes"]["N_A"] == 9 and man["sizes"]["N_Z"] == 16
    assert man["design"] == PAPER.identity()  # the manifest names its design at the top
    readme = (package / "README.md").read_text()
    for needle in ("delta = -dr", "rad/s", "SRWNN_N_A", "srwnn_step(", "srwnn_rollout("):
        assert needle in readme


def test_header_sizes_match_the_design() -> None:
    design = paper_design(n_wavelets=3, gradient="recurrent")
    _, header, sizes, _ = codegen.generate_sources(design, paper_scenario())
    lay_size = 3 * 3 * 2 + 3 + 2
    assert re.search(rf"#define SRWNN_N_A {lay_size}\b", header)
    assert re.search(rf"#define SRWNN_N_SENS {6 * lay_size}\b", header)
    assert sizes["N_Z"] == 2 + lay_size + 6 + 3 + 6 * lay_size
    assert re.search(r"#define SRWNN_N_W 3\b", header)
    assert '"gradient": "recurrent"' in header  # the header says which law it implements


def test_header_names_the_modification() -> None:
    _, header, _, _ = codegen.generate_sources(paper_design(modification="sigma", sigma1=0.2))
    assert '"modification": {"name": "sigma", "sigma1": 0.2, "sigma2": 5.0}' in header


def test_compiles_without_warning_under_issue_flags(package: Path, built_example: Path,
                                                    tmp_path: Path) -> None:
    # The Makefile build above used -Werror; build the library too and keep stderr.
    err = run_compiler([package / f"{BASENAME}.c"], tmp_path / "lib.so",
                       [*ISSUE_FLAGS, "-fPIC", "-shared"])
    assert err.strip() == ""
    assert built_example.is_file()


def test_recurrent_package_compiles_without_warning(tmp_path: Path) -> None:
    out = tmp_path / "rec"
    generate_c_package(paper_design(n_wavelets=2, gradient="recurrent"), out)
    err = run_compiler([out / "example_main.c", out / f"{BASENAME}.c"], tmp_path / "ex",
                       ISSUE_FLAGS, [out])
    assert err.strip() == ""


def test_warning_check_fails_on_raw_casadi_output(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    """Without the wrapper's fix CasADi's code warns (unused parameters): the check bites."""
    monkeypatch.setattr(codegen, "silence_unused_parameters", lambda s: s)
    source, header, _, _ = codegen.generate_sources(PAPER, paper_scenario())
    (tmp_path / f"{BASENAME}.c").write_text(source)
    (tmp_path / f"{BASENAME}.h").write_text(header)
    with pytest.raises(CompilationError, match="unused"):
        run_compiler([tmp_path / f"{BASENAME}.c"], tmp_path / "lib.so",
                     [*ISSUE_FLAGS[:3], "-O1", "-Werror", "-fPIC", "-shared"])


def undefined_symbols(obj: Path) -> set[str]:
    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("nm is not installed")
    out = subprocess.run([nm, "-u", str(obj)], capture_output=True, text=True, check=True)
    return {line.split()[-1].split("@")[0] for line in out.stdout.splitlines() if line.strip()}


#: No variable-length arrays either: a VLA is a run-time stack allocation of unknown size.
NO_VLA = ("-Wvla", "-Werror")


def object_file(source: Path, tmp_path: Path) -> Path:
    obj = tmp_path / (source.stem + ".o")
    run_compiler([source], obj,
                 build_flags(shared=False, opt=("-O1",), extra=("-c", *NO_VLA)),
                 [source.parent])
    return obj


def test_no_malloc_and_no_casadi_runtime(package: Path, tmp_path: Path) -> None:
    text = (package / f"{BASENAME}.c").read_text()
    includes = set(re.findall(r'#include\s+[<"]([^>"]+)[>"]', text))
    assert includes == {"math.h", f"{BASENAME}.h"}
    undefined = undefined_symbols(object_file(package / f"{BASENAME}.c", tmp_path))
    assert undefined <= ALLOWED_UNDEFINED, undefined - ALLOWED_UNDEFINED


def test_symbol_check_sees_malloc(tmp_path: Path) -> None:
    """The undefined-symbol check fails on code that allocates (the test of the test)."""
    src = tmp_path / "bad.c"
    src.write_text("#include <stdlib.h>\ndouble *f(int n) { return malloc(n * 8); }\n")
    assert "malloc" in undefined_symbols(object_file(src, tmp_path)) - ALLOWED_UNDEFINED


def test_object_build_refuses_a_variable_length_array(tmp_path: Path) -> None:
    src = tmp_path / "vla.c"
    src.write_text("double f(int n) { double w[n]; w[0] = 1.0; return w[0]; }\n")
    with pytest.raises(CompilationError, match="vla|variable length"):
        object_file(src, tmp_path)


def _example_mse(exe: Path) -> dict:
    proc = subprocess.run([str(exe)], capture_output=True, text=True, check=True)
    return json.loads(proc.stdout)


def test_example_main_mse_equals_simulate(built_example: Path) -> None:
    sim = pytest.importorskip("srwnn.numeric.simulate.run")
    out = _example_mse(built_example)
    assert out["n_steps"] == 600 and out["seed"] == 0
    want = sim.simulate(PAPER, paper_scenario(), seed=0).mse
    assert out["mse"] == pytest.approx(want, rel=1e-12, abs=0)
    # A different seed gives a different figure: the comparison is not vacuous.
    other = sim.simulate(PAPER, paper_scenario(), seed=1).mse
    assert out["mse"] != pytest.approx(other, rel=1e-6)


def test_refuses_foreign_nonempty_dir(tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(FileExistsError, match="did not write"):
        generate_c_package(PAPER, tmp_path)
    assert (tmp_path / "notes.txt").read_text() == "mine"
    assert not (tmp_path / f"{BASENAME}.c").exists()
    pkg = generate_c_package(PAPER, tmp_path, force=True)
    assert (tmp_path / f"{BASENAME}.c").is_file() and pkg.directory == tmp_path


def test_regenerates_its_own_dir_and_refuses_a_file(tmp_path: Path) -> None:
    out = tmp_path / "c"
    first = generate_c_package(PAPER, out)
    second = generate_c_package(PAPER, out)  # srwnn wrote it: allowed
    assert first.source_hash == second.source_hash
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(FileExistsError, match="not a directory"):
        generate_c_package(PAPER, f)


def test_bad_seed_names_the_field(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="seed"):
        generate_c_package(PAPER, tmp_path / "c", seed=-1)


@pytest.mark.parametrize(("args", "kwargs", "match"), [
    ((ControllerParams(), "c"), {}, "design must be a Design"),
    (("c", PAPER), {}, "design must be a Design"),  # the old (out, params) order is gone
    ((PAPER, None), {}, "out must be a folder path"),
    ((PAPER, ""), {}, "out must be a folder path"),
    ((PAPER, "c"), {"scenario": "paper"}, "scenario must be a Scenario"),
])
def test_bad_arguments_are_value_errors_before_any_work(tmp_path: Path, args: tuple,
                                                        kwargs: dict, match: str) -> None:
    args = tuple(tmp_path / a if isinstance(a, str) and a else a for a in args)
    with pytest.raises(ValueError, match=match):
        generate_c_package(*args, **kwargs)
    assert not (tmp_path / "c").exists()


def test_refuses_to_overwrite_an_edited_generated_file(tmp_path: Path) -> None:
    out = tmp_path / "c"
    generate_c_package(PAPER, out)
    (out / "Makefile").write_text((out / "Makefile").read_text() + "# my tweak\n")
    with pytest.raises(FileExistsError, match="Makefile was edited"):
        generate_c_package(PAPER, out)
    assert (out / "Makefile").read_text().endswith("# my tweak\n")
    generate_c_package(PAPER, out, force=True)
    assert not (out / "Makefile").read_text().endswith("# my tweak\n")


def test_wrappers_reserve_no_unused_work_memory(tmp_path: Path) -> None:
    """The typed wrappers size their work arrays by the generated code's own needs.

    The CasADi VM would need ``sz_w()`` doubles (82 for the N_w = 4 step); the generated SX
    code keeps temporaries in locals, so a wrapper reserving the VM's size wastes that much
    stack on an embedded target. Measured with -fstack-usage at -O0 (nothing optimised away).
    """
    design = paper_design(n_wavelets=4)
    source, header, _, _ = codegen.generate_sources(design, paper_scenario())
    (tmp_path / f"{BASENAME}.c").write_text(source)
    (tmp_path / f"{BASENAME}.h").write_text(header)
    obj = tmp_path / f"{BASENAME}.o"
    try:
        run_compiler([tmp_path / f"{BASENAME}.c"], obj,
                     ["-std=c99", "-O0", "-fstack-usage", "-c"], [tmp_path])
    except CompilationError as exc:
        pytest.skip(f"the compiler has no -fstack-usage: {exc}")
    su = obj.with_suffix(".su")
    if not su.is_file():
        su = Path.cwd() / f"{BASENAME}.su"
    if not su.is_file():
        pytest.skip("the compiler wrote no stack-usage file")
    frames = {}
    for line in su.read_text().splitlines():
        where, size, _ = line.split("\t")
        frames[where.rsplit(":", 1)[-1]] = int(size)
    vm_w = controller_step_function(design).sz_w()
    assert vm_w >= 32  # the waste the check is about is large enough to see
    for name in ("srwnn_step", "srwnn_sample"):
        assert frames[name] < 8 * vm_w, (name, frames[name])


def test_refuses_a_package_whose_manifest_cannot_vouch_for_it(tmp_path: Path) -> None:
    out = tmp_path / "c"
    generate_c_package(PAPER, out)
    (out / "Makefile").write_text("# my build\n")
    (out / MANIFEST).write_text("{not json")
    with pytest.raises(FileExistsError, match="unreadable"):
        generate_c_package(PAPER, out)
    assert (out / "Makefile").read_text() == "# my build\n"
    generate_c_package(PAPER, out, force=True)
    assert (out / "Makefile").read_text() != "# my build\n"
