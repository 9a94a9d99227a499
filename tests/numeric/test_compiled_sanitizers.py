"""Memory safety: the generated code under AddressSanitizer and UBSan, 10^5 random inputs."""

from __future__ import annotations

import subprocess
from importlib import resources
from pathlib import Path

import pytest

from srwnn.numeric.codegen.compile import (
    SANITIZE_FLAGS,
    build_flags,
    run_compiler,
    sanitizers_available,
)
from srwnn.numeric.codegen.package import generate_c_package
from srwnn.numeric.codegen.sources import BASENAME
from srwnn.symbolic.design import paper_design

N_INPUTS = 100_000

_OK, _WHY = sanitizers_available()
pytestmark = pytest.mark.skipif(not _OK, reason=f"no sanitizer runtime: {_WHY}")

FUZZ = Path(str(resources.files("srwnn.numeric.codegen").joinpath("csrc", "srwnn_fuzz.c")))


def _build(pkg: Path, main: Path, exe: Path, defines: tuple[str, ...] = ()) -> Path:
    flags = build_flags(shared=False, opt=(), extra=(*SANITIZE_FLAGS, *defines))
    run_compiler([main, pkg / f"{BASENAME}.c"], exe, flags, [pkg])
    return exe


def _run(exe: Path, *args: str) -> subprocess.CompletedProcess:
    # halt_on_error: the first report aborts with a non-zero status.
    env = {"ASAN_OPTIONS": "detect_leaks=1:halt_on_error=1",
           "UBSAN_OPTIONS": "halt_on_error=1:print_stacktrace=1"}
    return subprocess.run([str(exe), *args], capture_output=True, text=True, check=False,
                          env=env, timeout=300)


@pytest.fixture(scope="module")
def packages(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("san")
    out = {}
    for key, design in (("paper", paper_design()),
                        ("recurrent", paper_design(n_wavelets=2, gradient="recurrent"))):
        generate_c_package(design, root / key)
        out[key] = root / key
    return out


@pytest.mark.parametrize("key", ["paper", "recurrent"])
def test_step_sample_rollout_clean_over_random_inputs(packages: dict[str, Path], key: str,
                                                      tmp_path: Path) -> None:
    n = N_INPUTS
    exe = _build(packages[key], FUZZ, tmp_path / "fuzz")
    proc = _run(exe, str(n), "1")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert f"{n} iterations" in proc.stdout
    assert "runtime error" not in proc.stderr and "Sanitizer" not in proc.stderr


def test_example_main_clean(packages: dict[str, Path], tmp_path: Path) -> None:
    exe = _build(packages["paper"], packages["paper"] / "example_main.c", tmp_path / "ex")
    proc = _run(exe)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert '"mse"' in proc.stdout and "Sanitizer" not in proc.stderr


def test_sanitizer_catches_a_short_buffer(packages: dict[str, Path], tmp_path: Path) -> None:
    """Handing srwnn_step a weight buffer one element short must abort (the test's teeth)."""
    exe = _build(packages["paper"], FUZZ, tmp_path / "fuzz_short", ("-DSRWNN_FUZZ_SHORT_A",))
    proc = _run(exe, "10")
    assert proc.returncode != 0
    assert "heap-buffer-overflow" in proc.stderr
