"""`srwnn codegen` and `srwnn bench` from the command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from srwnn import cli
from srwnn.symbolic.design import paper_design

BENCH_KEYS = ("step_ns", "floor_ns", "casadi_call_ns", "casadi_buffer_ns", "rollout_s",
              "python_control_s", "compile_s")


@pytest.fixture(autouse=True)
def _private_cache(tmp_path_factory: pytest.TempPathFactory,
                   monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SRWNN_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "cli-cache"))


def test_codegen_writes_the_package(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "c"
    assert cli.main(["codegen", "--out", str(out), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["design"] == info["manifest_design"] == paper_design().identity()
    assert set(info["files"]) >= {"srwnn_controller.c", "srwnn_controller.h", "example_main.c",
                                  "Makefile", "README.md"}
    assert all((out / name).is_file() for name in info["files"])
    assert info["sizes"]["N_A"] == 9
    # Its own directory may be regenerated; two wavelets give a bigger network.
    assert cli.main(["codegen", "--out", str(out), "--wavelets", "2", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["sizes"]["N_A"] == 16
    assert info["manifest_design"] == {"fingerprint": paper_design(n_wavelets=2).fingerprint(),
                                       "name": "paper --wavelets 2"}


def test_codegen_refuses_a_foreign_directory(tmp_path: Path,
                                             capsys: pytest.CaptureFixture) -> None:
    (tmp_path / "keep.txt").write_text("user data")
    assert cli.main(["codegen", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--force" in err
    assert not (tmp_path / "srwnn_controller.c").exists()
    assert cli.main(["codegen", "--out", str(tmp_path), "--force"]) == 0
    assert (tmp_path / "keep.txt").read_text() == "user data"


def test_codegen_bad_wavelets_is_one_line_exit_2(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture) -> None:
    assert cli.main(["codegen", "--out", str(tmp_path / "c"), "--wavelets", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "n_wavelets" in err and "0" in err


@pytest.mark.parametrize(("argv", "needle"), [
    (["--input-max", "-1"], "--input-max"), (["--input-max", "nan"], "--input-max"),
    (["--seed", "-1"], "--seed"),
])
def test_codegen_bad_options_fail_before_any_work(tmp_path: Path, capsys: pytest.CaptureFixture,
                                                  monkeypatch: pytest.MonkeyPatch,
                                                  argv: list[str], needle: str) -> None:
    from srwnn.verification.certificates import package

    def no_work(*args: object, **kw: object) -> None:
        raise AssertionError("the certificate (20 s) ran before the bad option was refused")

    monkeypatch.setattr(package, "certificate", no_work)
    base = ["codegen", "--out", str(tmp_path / "c")]
    assert cli.main(base + argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0], err
    (tmp_path / "afile").write_text("x")
    assert cli.main(["codegen", "--out", str(tmp_path / "afile")]) == 2
    assert "not a folder" in capsys.readouterr().err
    with pytest.raises(SystemExit) as ex:  # argparse refuses an empty --out
        cli.main(["codegen", "--out", ""])
    assert ex.value.code == 2 and "--out" in capsys.readouterr().err


def test_bench_quick_json_has_the_issue_keys(capsys: pytest.CaptureFixture) -> None:
    assert cli.main(["bench", "--quick", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["design"] == paper_design().identity()
    for key in BENCH_KEYS:
        assert key in res
    assert set(res["step_ns"]) == {"1", "2", "4"} == set(res["compile_s"])
    assert all(v > 0 for v in res["step_ns"].values())
    assert res["floor_ns"] > 0 and res["rollout_s"] > 0 and res["python_control_s"] > 0
    assert res["floor_rel_error"] < 1e-12  # the hand-fused floor computes the same step
    assert set(res["targets"]) >= {"step_within_1.5x_floor", "step_within_1.3x_floor",
                                   "compile_nw64_within_10s"}
    ir = res["step_instructions"]  # callgrind's counts, or why they are not there
    assert "not_measured" in ir or ir["step"] > ir["floor"] > 0
    assert res["targets"]["compile_nw64_within_10s"] is None  # N_w = 64 not run
    mods = res["modifications"]  # the quick run keeps the robust-law section only
    assert set(mods) == {"none", "sigma", "e", "projection", "deadzone"}
    assert mods["none"]["ratio"] == 1.0 and "plants" not in res and "tune" not in res


def test_bench_bad_options_exit_2(capsys: pytest.CaptureFixture) -> None:
    assert cli.main(["bench", "--repeats", "0"]) == 2
    assert "repeats" in capsys.readouterr().err
    with pytest.raises(SystemExit) as ex:
        cli.main(["bench", "--wavelets", "1,x"])
    assert ex.value.code == 2
    assert "wavelets" in capsys.readouterr().err


def test_example_main_mse_equals_srwnn_simulate(tmp_path: Path,
                                                capsys: pytest.CaptureFixture) -> None:
    import subprocess

    from srwnn.numeric.codegen.compile import build_flags, run_compiler

    out = tmp_path / "c"
    assert cli.main(["codegen", "--out", str(out), "--seed", "3"]) == 0
    exe = tmp_path / "example_main"
    run_compiler([out / "example_main.c", out / "srwnn_controller.c"], exe,
                 build_flags(shared=False), [out])
    c_mse = json.loads(subprocess.run([str(exe)], capture_output=True, text=True,
                                      check=True).stdout)["mse"]
    capsys.readouterr()
    assert cli.main(["simulate", "--json", "--seed", "3", "--no-progress"]) == 0
    sim_mse = json.loads(capsys.readouterr().out)["mse"]
    assert c_mse == pytest.approx(sim_mse, rel=1e-12, abs=0)


def test_bench_sections_are_named_and_checked(capsys) -> None:
    """--sections picks the extra sections; an unknown one is one line, exit 2."""
    with pytest.raises(SystemExit) as exc:
        cli.main(["bench", "--quick", "--sections", "warp"])
    assert exc.value.code == 2
    assert "sections" in capsys.readouterr().err
