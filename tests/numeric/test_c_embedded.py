"""Issue 12: single precision, the rounding bound, the Cortex-M4 build, QEMU, check-package."""

from __future__ import annotations

import functools
import json
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from srwnn import cli
from srwnn.numeric.codegen import precision as c_precision
from srwnn.numeric.codegen.compile import run_compiler
from srwnn.numeric.codegen.embedded import (
    arm_toolchain,
    measure_target,
    qemu_available,
    run_host,
    run_qemu,
)
from srwnn.numeric.codegen.load import build_controller
from srwnn.numeric.codegen.package import generate_c_package
from srwnn.numeric.codegen.sources import BASENAME, MANIFEST, generate_sources
from srwnn.symbolic.design import paper_design
from srwnn.verification.certificates import rounding
from srwnn.verification.certificates.rounding import (
    OperatingBox,
    measured_error,
    rounding_bound,
    step_function,
)

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wdouble-promotion", "-O2", "-Werror"]
_ARM, _ARM_WHY = arm_toolchain()
_QEMU, _QEMU_WHY = qemu_available()
needs_arm = pytest.mark.skipif(not _ARM, reason=f"no Cortex-M toolchain: {_ARM_WHY}")
needs_qemu = pytest.mark.skipif(not (_ARM and _QEMU), reason=f"no QEMU: {_QEMU_WHY or _ARM_WHY}")


def test_single_source_is_float_throughout(tmp_path: Path) -> None:
    source, header, _, _ = generate_sources(paper_design(n_wavelets=2), None, "single")
    assert "#define casadi_real float" in source and "typedef float srwnn_real;" in header
    body = source[source.index("static int casadi_f0"):]
    assert not re.search(r"=[-+]?\d+\.\d*(e[-+]?\d+)?;", body), "a double literal is left"
    assert re.search(r"\bexpf\(", body) and not re.search(r"\bexp\(", body)
    (tmp_path / f"{BASENAME}.c").write_text(source)
    (tmp_path / f"{BASENAME}.h").write_text(header)
    assert run_compiler([tmp_path / f"{BASENAME}.c"], tmp_path / "o.o", [*STRICT, "-c"],
                        [tmp_path]).strip() == ""


def test_double_promotion_check_bites_without_the_rewrite(tmp_path: Path,
                                                          monkeypatch: pytest.MonkeyPatch
                                                          ) -> None:
    from srwnn.numeric.codegen import sources as codegen
    from srwnn.symbolic.errors import CompilationError

    monkeypatch.setattr(codegen, "to_single", lambda s: s)
    source, header, _, _ = codegen.generate_sources(paper_design(), None, "single")
    (tmp_path / f"{BASENAME}.c").write_text(source)
    (tmp_path / f"{BASENAME}.h").write_text(header)
    with pytest.raises(CompilationError, match="double"):
        run_compiler([tmp_path / f"{BASENAME}.c"], tmp_path / "o.o", [*STRICT, "-c"])


def test_float_literal_is_exact() -> None:
    for c in (0.1, -0.36974789915966388, 1e-30, 2.0):
        lit = c_precision.float_literal(c)
        assert lit.endswith("f") and np.float32(float(lit[:-1])) == np.float32(c)
    with pytest.raises(ValueError, match="overflows"):
        c_precision.float_literal(1e300)


def _box_points(draw: st.DrawFn, design: object) -> dict[str, np.ndarray]:
    out = {}
    for name, (lo, hi) in OperatingBox().bounds(design).items():
        out[name] = np.array([draw(st.floats(float(a), float(b), allow_nan=False))
                              for a, b in zip(lo, hi, strict=True)])
    return out


DESIGN = paper_design()
BOUND = rounding_bound(DESIGN, "single").outputs
VM_BOUND = rounding_bound(DESIGN, "double").outputs
STEP = step_function(DESIGN)


@functools.lru_cache(maxsize=1)
def _ctrl32() -> object:
    # Compiled on first use, not at collection (a missing compiler fails the test, not pytest).
    return build_controller(DESIGN, precision="single")


@settings(max_examples=1_500, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.data())
def test_rounding_bound_covers_the_error_on_hypothesis_inputs(data: st.DataObject) -> None:
    """Box points from hypothesis: |C float - VM double| <= bound (+ the VM's own bound)."""
    pts = {k: v.astype(np.float32).astype(float) for k, v in _box_points(data.draw,
                                                                           DESIGN).items()}
    vm = [np.asarray(v, dtype=float).reshape(-1) for v in STEP(*pts.values())]
    c = _ctrl32().step(*pts.values())
    for i, name in enumerate(("delta", "A_next", "mem_next", "theta_u_next")):
        err = np.abs(np.asarray(c[i], dtype=float).reshape(-1) - vm[i])
        assert np.all(err <= np.asarray(BOUND[name]) + np.asarray(VM_BOUND[name])), name


def test_bound_is_sound_but_a_too_small_unit_roundoff_fails(monkeypatch: pytest.MonkeyPatch
                                                            ) -> None:
    meas = measured_error(DESIGN, "single", 2000)
    assert all(m <= b for k in BOUND for m, b in zip(meas[k], BOUND[k], strict=True))
    # The test's teeth: with u = 2^-40 (as if the C were near-double) the bound fails.
    monkeypatch.setitem(rounding.UNIT_ROUNDOFF, "single", 2.0 ** -40)
    small = rounding_bound(DESIGN, "single").outputs
    assert any(m > b for k in small for m, b in zip(meas[k], small[k], strict=True))


def test_bound_refuses_a_box_with_a_zero_dilation() -> None:
    with pytest.raises(ValueError, match="d_min"):
        OperatingBox(d_min=0.0)


@needs_arm
@pytest.mark.parametrize("precision", ["single", "double"])
def test_cortex_m4_build_size_stack_and_flops(tmp_path: Path, precision: str) -> None:
    out = tmp_path / "m4"
    generate_c_package(DESIGN, out, precision=precision, target="cortex-m4")
    proc = subprocess.run(["make", "-C", str(out), "cortex-m4"], capture_output=True,
                          text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    assert "warning" not in proc.stderr
    fig = json.loads((out / MANIFEST).read_text())["target_figures"]
    assert fig["step"]["text"] > 0 and fig["step"]["stack"] > 0
    assert fig["flops_per_step"]["total"] > 100
    assert "| step" in (out / "README.md").read_text()
    assert measure_target(out)["step"] == fig["step"]
    # No silent promotion: the single object calls no software double (__aeabi_d*) nor a
    # double libm function; the double one does (the check can see them).
    nm = subprocess.run(["arm-none-eabi-nm", "-u", str(out / f"{BASENAME}_cm4.o")],
                        capture_output=True, text=True, check=True).stdout.split()
    soft_double = {s for s in nm if s.startswith("__aeabi_d")} | ({"exp", "fmin"} & set(nm))
    assert bool(soft_double) == (precision == "double"), soft_double


@needs_qemu
def test_qemu_output_equals_the_host_bit_for_bit(tmp_path: Path) -> None:
    out = tmp_path / "q"
    generate_c_package(DESIGN, out, precision="single", target="cortex-m4")
    target, host = run_qemu(out, timeout=20), run_host(out)
    assert target == host
    assert "srwnn_target: ok" in target
    for name in ("nan_x", "nan_ref", "nan_A", "nan_mem", "nan_theta_u"):
        assert f"{name} 1 00000000" in target  # status 1, delta = +0.0 on the target


@needs_arm
def test_must_show_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    """The issue's sequence: codegen single + cortex-m4, make host and target, check-package."""
    out = tmp_path / "m4"
    assert cli.main(["codegen", "--precision", "single", "--target", "cortex-m4", "--out",
                     str(out), "--json"]) == 0
    capsys.readouterr()
    proc = subprocess.run(["make", "-C", str(out), "all", "cortex-m4",
                           "CFLAGS=-std=c99 -Wall -Wextra -Wdouble-promotion -O3 -Werror"],
                          capture_output=True, text=True, check=False)
    assert proc.returncode == 0 and "warning" not in proc.stderr, proc.stderr
    man = json.loads((out / MANIFEST).read_text())
    cert = man["certificate"]
    assert cert["bound_holds"] and all(c["passed"] for c in cert["checks"])
    assert man["precision"] == "single" and man["graph_sha256"] == cert["graph_sha256"]
    assert cli.main(["check-package", str(out)]) == 0
    src = (out / f"{BASENAME}.c").read_text()
    lit = re.search(r"=(-?\d\.\d{4,}f);", src).group(1)
    edited = lit[:-2] + str((int(lit[-2]) + 1) % 10) + "f"  # one digit of one coefficient
    (out / f"{BASENAME}.c").write_text(src.replace(lit, edited, 1))
    assert cli.main(["check-package", str(out)]) == 1
    assert f"{BASENAME}.c differs" in capsys.readouterr().err


def test_bound_covers_the_recurrent_mode() -> None:
    design = paper_design(n_wavelets=2, gradient="recurrent")
    bound = rounding_bound(design, "single").outputs
    meas = measured_error(design, "single", 1000)
    assert set(meas) == set(bound) and "dmem_dA_next" in meas
    assert all(m <= b for k in bound for m, b in zip(meas[k], bound[k], strict=True))


def _ulps(a: str, b: str) -> int:
    """Largest distance in ulp between two target_main outputs (float bits per value)."""
    worst = 0
    for la, lb in zip(a.splitlines(), b.splitlines(), strict=True):
        assert la.split()[:2] == lb.split()[:2]  # same line, same status
        for x, y in zip(la.split()[2:], lb.split()[2:], strict=True):
            ix, iy = (np.array([int(v, 16)], dtype=np.uint32).view(np.int32)[0] for v in (x, y))
            worst = max(worst, abs(int(ix) - int(iy)))
    return worst


@needs_qemu
def test_qemu_recurrent_step_within_one_ulp_of_the_host(tmp_path: Path) -> None:
    """glibc's and newlib's expf differ by 1 ulp on some arguments; nothing else differs."""
    out = tmp_path / "r"
    generate_c_package(paper_design(n_wavelets=2, gradient="recurrent"), out,
                       precision="single", target="cortex-m4")
    target, host = run_qemu(out, timeout=20), run_host(out)
    steps = [(t, h) for t, h in zip(target.splitlines(), host.splitlines(), strict=True)
             if t.startswith("step_")]
    assert _ulps("\n".join(t for t, _ in steps), "\n".join(h for _, h in steps)) <= 1
    assert _ulps(target.replace("srwnn_target: ok", ""), host.replace("srwnn_target: ok", "")) < 64
