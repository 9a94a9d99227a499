"""Issue 8 (C part): a non-finite input never becomes a rudder command; every status is read."""

from __future__ import annotations

import ctypes
import subprocess
from pathlib import Path

import numpy as np
import pytest

from srwnn.numeric.codegen.compile import run_compiler
from srwnn.numeric.codegen.load import build_controller
from srwnn.numeric.codegen.package import generate_c_package
from srwnn.numeric.codegen.sources import BASENAME
from srwnn.numeric.codegen.status import ControllerFaultError
from srwnn.numeric.simulate.run import simulate
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.errors import CompilationError, DivergenceError, SrwnnError
from srwnn.symbolic.params import ControllerParams

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wdouble-promotion", "-O2", "-Werror"]
PAPER = paper_design()


def _inputs(ctrl) -> dict[str, np.ndarray]:
    s = ctrl.sizes
    A = np.zeros(s["N_A"])
    A[4:6] = 0.5  # the two dilations of N_w = 1 (eq. 9 order: a, m, d, theta, w)
    return {"x": np.array([0.3, 0.1]), "ref": np.array([0.5, 0.0, 0.0]), "A": A,
            "mem": np.zeros(s["N_MEM"]), "theta_u": np.zeros(3)}


@pytest.mark.parametrize("precision", ["double", "single"])
@pytest.mark.parametrize("name", ["x", "ref", "A", "mem", "theta_u"])
@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_nonfinite_input_raises_in_the_binding(precision: str, name: str, bad: float) -> None:
    ctrl = build_controller(PAPER, precision=precision)
    ins = _inputs(ctrl)
    delta = ctrl.step(*ins.values())[0]
    assert np.isfinite(delta)
    ins[name] = ins[name].copy()
    ins[name][0] = bad
    with pytest.raises(ValueError, match=rf"{name}\[0\] = (nan|inf)"):
        ctrl.step(*ins.values())


def test_the_c_writes_the_safe_output_on_nan() -> None:
    """Call the C directly (no binding): status 1, delta = 0, the state held."""
    ctrl = build_controller(PAPER)
    ins = [np.ascontiguousarray(v) for v in _inputs(ctrl).values()]
    ins[0][0] = np.nan
    outs = [np.full(1, 7.0), np.full(9, 7.0), np.full(2, 7.0), np.full(3, 7.0)]
    lib = ctypes.CDLL(str(ctrl.library))
    lib.srwnn_step.argtypes = [ctypes.c_void_p] * 9
    lib.srwnn_step.restype = ctypes.c_int
    status = lib.srwnn_step(*[a.ctypes.data for a in ins + outs])
    assert status == 1
    assert outs[0][0] == 0.0
    assert np.array_equal(outs[1], ins[2]) and np.array_equal(outs[3], ins[4])


def test_nonfinite_output_raises_a_fault() -> None:
    ctrl = build_controller(PAPER)
    ins = _inputs(ctrl)
    ins["A"][4] = 5e-324  # in range, but a subnormal dilation overflows the wavelet's argument
    with pytest.raises(ControllerFaultError, match="SRWNN_ERR_NONFINITE_OUTPUT") as err:
        ctrl.step(*ins.values())
    assert isinstance(err.value, SrwnnError)


def _raw_step(ctrl, ins: list[np.ndarray]) -> tuple[int, list[np.ndarray]]:
    """srwnn_step called directly (no binding): its status and outputs."""
    ins = [np.ascontiguousarray(v, dtype=ctrl.dtype) for v in ins]
    s = ctrl.sizes
    outs = [np.full(n, 7, ctrl.dtype) for n in (1, s["N_A"], s["N_MEM"], s["N_THETA_U"])]
    status = ctrl._lib.srwnn_step(*[a.ctypes.data for a in ins + outs])
    return status, outs


def _held(ins: list[np.ndarray], outs: list[np.ndarray]) -> bool:
    return outs[0][0] == 0 and all(np.array_equal(o, i) for o, i in
                                   zip(outs[1:], ins[2:], strict=True))


def test_one_finite_outlier_is_refused_and_does_not_poison_the_weights() -> None:
    """Issue 15 item 8: r = 1e150 once. Without the range A_hat went to ~1e296 and every
    later step commanded full rudder with status 0; now the sample is refused (status 3),
    the state held, and the next good sample goes on as if the outlier had not come."""
    ctrl = build_controller(PAPER)
    good = list(_inputs(ctrl).values())
    bad = [np.array([0.3, 1e150]), *good[1:]]
    status, outs = _raw_step(ctrl, bad)
    assert status == 3 and _held(bad, outs)
    with pytest.raises(ValueError, match=r"input range \|v\| <= 1e\+06, got x\[1\] = 1e\+150"):
        ctrl.step(*bad)
    clean = ctrl.step(*good)
    after = ctrl.step(*good[:2], *outs[1:])  # the caller kept the held state
    assert after[0] == clean[0] and all(np.array_equal(a, b) for a, b in
                                        zip(after[1:], clean[1:], strict=True))


def test_without_the_range_the_outlier_poisons_every_later_step() -> None:
    """The range is what stops it: a package whose range admits 1e150 takes the outlier
    with status 0 and then commands full rudder, with status 0, on good inputs."""
    ctrl = build_controller(PAPER, input_max=1e300)
    good = list(_inputs(ctrl).values())
    status, outs = _raw_step(ctrl, [np.array([0.3, 1e150]), *good[1:]])
    assert status == 0 and np.max(np.abs(outs[1])) > 1e290
    status, later = _raw_step(ctrl, [*good[:2], *outs[1:]])
    assert status == 0 and abs(later[0][0]) == PAPER.params.delta_max


@pytest.mark.parametrize("precision", ["double", "single"])
def test_a_result_outside_the_range_is_refused(precision: str) -> None:
    ctrl = build_controller(PAPER, precision=precision)
    ins = list(_inputs(ctrl).values())
    ins[0] = np.array([1e6, 1e6])  # at the edge of the range: admitted, but A_next leaves it
    status, outs = _raw_step(ctrl, ins)
    assert status == 4 and _held([np.asarray(v, ctrl.dtype) for v in ins], outs)
    with pytest.raises(ControllerFaultError, match="SRWNN_ERR_OUTPUT_RANGE"):
        ctrl.step(*ins)


@pytest.mark.parametrize("precision", ["double", "single"])
def test_a_saturated_command_passes_the_command_check(precision: str) -> None:
    """|delta| = delta_max exactly is a command, also for a limit float cannot hold."""
    for limit in (0.5, 0.3):
        ctrl = build_controller(paper_design(delta_max=limit), precision=precision)
        ins = list(_inputs(ctrl).values())
        ins[0], ins[1] = np.array([3.0, 0.0]), np.array([-3.0, 0.0, 0.0])
        delta = ctrl.step(*ins)[0]
        want = float(np.float32(limit)) if precision == "single" else limit
        assert abs(delta) == want


@pytest.mark.parametrize("flags", [["-ffast-math"], ["-Ofast"], ["-ffinite-math-only"]])
def test_a_fast_math_build_fails_to_compile(tmp_path: Path, flags: list[str]) -> None:
    """-ffast-math lets the compiler drop the NaN checks silently: the header refuses it."""
    out = tmp_path / "c"
    generate_c_package(PAPER, out)
    for src in (f"{BASENAME}.c", "example_main.c"):
        with pytest.raises(CompilationError, match="fast-math"):
            run_compiler([out / src], tmp_path / "x.o", ["-std=c99", "-O2", *flags, "-c"],
                         [out])
    run_compiler([out / f"{BASENAME}.c"], tmp_path / "x.o", ["-std=c99", "-O2", "-c"], [out])


def test_the_range_is_documented_and_validated(tmp_path: Path) -> None:
    out = tmp_path / "c"
    generate_c_package(PAPER, out, input_max=2.5e4)
    header = (out / f"{BASENAME}.h").read_text()
    assert "#define SRWNN_INPUT_MAX ((srwnn_real)25000.0)" in header
    assert "#define SRWNN_ERR_INPUT_RANGE 3" in header and "__FAST_MATH__" in header
    readme = (out / "README.md").read_text()
    assert "## Input range" in readme and "25000" in readme
    doc = (Path(__file__).resolve().parents[2] / "docs" / "c-controller.md").read_text()
    assert "## Input range" in doc and "SRWNN_ERR_INPUT_RANGE" in doc
    for bad in (0.0, -1.0, float("nan"), float("inf"), "1e6", True):
        with pytest.raises(ValueError, match="input_max"):
            generate_c_package(PAPER, tmp_path / "bad", input_max=bad)
    with pytest.raises(ValueError, match="input_max"):
        generate_c_package(PAPER, tmp_path / "bad", input_max=1e39,
                           precision="single")


def test_sample_and_rollout_read_their_status() -> None:
    ctrl = build_controller(PAPER)
    z = np.zeros(ctrl.n_z)
    z[2 + 4:2 + 6] = 0.5
    with pytest.raises(ValueError, match=r"z\[1\] = nan"):
        ctrl.sample(np.where(np.arange(ctrl.n_z) == 1, np.nan, z), 0.0)
    with pytest.raises(ValueError, match="t"):
        ctrl.sample(z, np.nan)
    with pytest.raises(ValueError, match=r"z0\[0\] = nan"):
        ctrl.rollout(np.where(np.arange(ctrl.n_z) == 0, np.nan, z), np.arange(3) * 0.1)
    bad = z.copy()
    bad[1] = 1e200  # finite; r|r| overflows in the first RK4 stage
    with pytest.raises(DivergenceError):
        ctrl.rollout(bad, np.arange(5) * 0.1)
    with pytest.raises(ValueError, match="z0"):
        ctrl.rollout_batch(np.vstack([z, np.full(ctrl.n_z, np.nan)]), np.arange(3) * 0.1)


def test_build_controller_takes_a_design_only() -> None:
    for bad in (None, ControllerParams()):
        with pytest.raises(ValueError, match="design must be a Design"):
            build_controller(bad)
    with pytest.raises(ValueError, match="scenario must be a Scenario"):
        build_controller(PAPER, "paper")


def test_simulate_c_backend_raises_on_a_nan_weight() -> None:
    A0 = np.full(9, 0.5)
    A0[0] = np.nan
    with pytest.raises((ValueError, SrwnnError)):
        simulate(PAPER, A0=A0, backend="c")


@pytest.mark.parametrize("precision", ["double", "single"])
def test_example_main_refuses_nan_on_the_host(tmp_path: Path, precision: str) -> None:
    out = tmp_path / "c"
    generate_c_package(PAPER, out, precision=precision)
    exe = tmp_path / "ex"
    err = run_compiler([out / "example_main.c", out / f"{BASENAME}.c"], exe, STRICT, [out])
    assert err.strip() == ""
    proc = subprocess.run([str(exe)], capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    assert '"nan_input_refused": true' in proc.stdout
