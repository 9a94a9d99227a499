"""`srwnn export-fmu` from the command line."""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import pytest

from srwnn import cli
from srwnn.options import option_of

fmpy = pytest.importorskip("fmpy")


@pytest.fixture(autouse=True)
def _private_cache(tmp_path_factory: pytest.TempPathFactory,
                   monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SRWNN_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "cli-cache"))


def _one_line_error(capsys: pytest.CaptureFixture) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("srwnn export-fmu: error:"), err
    return err


def test_export_fmu_writes_a_valid_certified_fmu(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "ctrl.fmu"
    assert cli.main(["export-fmu", "--out", str(out), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["kind"] == "controller" and info["fmi_version"] == "2.0"
    assert info["certified"] is True and info["design"]["name"] == "paper"
    assert info["binary"] == "binaries/linux64/srwnn_controller_fmu.so"
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(out)) == []
    with zipfile.ZipFile(out) as zf:
        meta = json.loads(zf.read("resources/srwnn_fmu.json"))
    assert meta["certificate"]["graph_sha256"] == meta["graph_sha256"]
    assert meta["design"]["fingerprint"] == info["design"]["fingerprint"]


def test_closed_loop_and_design_options(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    from fmpy.model_description import read_model_description

    out = tmp_path / "loop.fmu"
    assert cli.main(["export-fmu", "--out", str(out), "--closed-loop", "--k1", "0.6",
                     "--wavelets", "2", "--seed", "3", "--no-certificate", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["kind"] == "closed-loop" and info["certified"] is False
    md = read_model_description(str(out))
    by = {v.name: v for v in md.modelVariables}
    assert float(by["k1"].start) == 0.6 and float(by["psi_0"].start) == 2.0
    assert sum(n.startswith("A0[") for n in by) == 16
    assert not [v for v in md.modelVariables if v.causality == "input"]
    # the text output lists the archive
    assert cli.main(["export-fmu", "--out", str(out), "--force", "--no-certificate"]) == 0
    text = capsys.readouterr().out
    assert str(out) in text and "modelDescription.xml" in text


@pytest.mark.parametrize("argv, needle", [
    (["--fmi", "1"], "--fmi must be 2 (FMI 2.0) or 3 (FMI 3.0)"),
    (["--period", "-1"], "--period"),
    (["--seed", "-2"], "--seed"),
    (["--scenario", "nope"], "--scenario"),
])
def test_bad_input_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture,
                                      argv: list[str], needle: str) -> None:
    out = tmp_path / "x.fmu"
    assert cli.main(["export-fmu", "--out", str(out), "--no-certificate", *argv]) == 2
    assert needle in _one_line_error(capsys)
    assert not out.exists()


def test_an_existing_file_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "mine.fmu"
    out.write_text("not srwnn's")
    assert cli.main(["export-fmu", "--out", str(out), "--no-certificate"]) == 2
    assert "--force" in _one_line_error(capsys)
    assert out.read_text() == "not srwnn's"
    assert cli.main(["export-fmu", "--out", str(tmp_path / "x.zip")]) == 2
    assert ".fmu" in _one_line_error(capsys)


def test_fmi_3(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    from fmpy.validation import validate_fmu

    out = tmp_path / "c3.fmu"
    assert cli.main(["export-fmu", "--out", str(out), "--fmi", "3", "--no-certificate",
                     "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["fmi_version"] == "3.0"
    assert info["binary"] == "binaries/x86_64-linux/srwnn_controller_fmu.so"
    assert validate_fmu(str(out)) == []


def test_help_lists_export_fmu(capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    assert "export-fmu" in capsys.readouterr().out


def test_the_refusal_names_the_option_that_changes_a_gain() -> None:
    from srwnn.numeric.fmu.model_description import GAINS

    for field, option, _, _ in GAINS:
        assert option == option_of(field), field


@pytest.mark.parametrize("design_text, argv, needle", [
    ("", ["--law", "command-filtered"],
     "the states of the command-filtered backstepping (x2c, x2c_dot, xi1, xi2, delta)"),
    ("", ["--law", "integral"], "the states of the backstepping with integral action"),
    ('[plant]\nname = "sway-yaw"\n[approximator]\ninputs = "r-delta_prev"\n', [],
     "the input map's kept rudder command (delta_prev)"),
    ('[plant]\nname = "sway-yaw"\n[approximator]\ninputs = "v-r"\n', [],
     "the input map's measured v"),
])
def test_what_the_fmu_cannot_carry_is_refused_by_name_first(
        tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch,
        design_text: str, argv: list[str], needle: str) -> None:
    """Before the closed-loop run and the certificate: the (v, r) design exited 2 with the
    certificate's 'inputs[0] (x) must have 3 values, got 2'; delta_prev was called a law
    structure's state."""
    import srwnn.verification.certificates.package as package

    def no_certificate(*args, **kwargs):
        raise AssertionError("the certificate is computed before the refusal")

    monkeypatch.setattr(package, "certificate", no_certificate)
    path = tmp_path / "d.toml"
    path.write_text(design_text)
    code = cli.main(["export-fmu", "--out", str(tmp_path / "x.fmu"), "--design", str(path),
                     *argv])
    err = _one_line_error(capsys)
    assert code == 2 and needle in err, err
    assert not (tmp_path / "x.fmu").exists()
