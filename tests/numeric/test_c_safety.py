"""Issue 8 (C part): a non-finite input never becomes a rudder command; every status is read."""

from __future__ import annotations

import ctypes
import subprocess
from pathlib import Path

import numpy as np
import pytest

from srwnn.numeric.codegen.binding import ControllerFaultError
from srwnn.numeric.codegen.compile import run_compiler
from srwnn.numeric.codegen.load import build_controller
from srwnn.numeric.codegen.package import generate_c_package
from srwnn.numeric.codegen.sources import BASENAME
from srwnn.numeric.simulate.run import simulate
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.errors import DivergenceError, SrwnnError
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
    ins["x"] = np.array([1e308, 1e308])  # finite, but the law overflows
    with pytest.raises(ControllerFaultError) as err:
        ctrl.step(*ins.values())
    assert isinstance(err.value, SrwnnError)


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
