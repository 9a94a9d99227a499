"""`srwnn simulate` and `srwnn reproduce` end to end (in-process, small seed counts)."""

from __future__ import annotations

import json
import re

import pytest

from srwnn.cli import main
from srwnn.numeric import diagnostics
from srwnn.numeric.simulate.run import monte_carlo, simulate
from srwnn.reproduction import run as report
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.scenarios.catalog import paper_scenario

PAPER = paper_design()


def test_simulate_json_has_the_issue_keys(capsys) -> None:
    assert main(["simulate", "--scenario", "paper", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("mse", "max_abs_delta", "saturated_fraction", "seed", "disturbance", "A0"):
        assert key in data
    assert data["disturbance"] is True and data["seed"] == 0 and len(data["A0"]) == 9
    assert data["mse"] == pytest.approx(simulate(PAPER, seed=0).mse, rel=1e-12)
    assert data["design"] == PAPER.identity()


def test_simulate_seeds_json_band(capsys) -> None:
    assert main(["simulate", "--seeds", "6", "--no-disturbance", "--json",
                 "--no-progress"]) == 0
    data = json.loads(capsys.readouterr().out)
    mc = monte_carlo(PAPER, paper_scenario(False), 6)
    assert data["disturbance"] is False and data["design"] == PAPER.identity()
    assert data["seed"] == list(range(6)) and len(data["A0"]) == 6
    assert data["mse_median"] == pytest.approx(mc.mse_median, rel=1e-12)
    assert data["mse_p05"] <= data["mse_median"] <= data["mse_p95"]


def test_simulate_progress_bar_on_stderr(capsys) -> None:
    assert main(["simulate", "--seeds", "3"]) == 0
    cap = capsys.readouterr()
    assert "median" in cap.out
    assert "monte carlo" in cap.err


def test_simulate_out_refuses_overwrite(tmp_path, capsys) -> None:
    out = tmp_path / "s"
    assert main(["simulate", "--seed", "2", "--out", str(out)]) == 0
    assert (out / "run.csv").exists() and json.loads((out / "run.json").read_text())["seed"] == 2
    assert main(["simulate", "--seed", "2", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "exists" in err[0]
    assert main(["simulate", "--seed", "2", "--out", str(out), "--force"]) == 0


@pytest.mark.parametrize(
    ("argv", "word"),
    [(["simulate", "--seed", "-3"], "seed"), (["simulate", "--scenario", "moon"], "scenario"),
     (["simulate", "--seeds", "0"], "seeds")],
)
def test_simulate_bad_input_exits_2(argv, word, capsys) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and word in err[0]


def test_simulate_seed_and_seeds_are_exclusive(capsys) -> None:
    with pytest.raises(SystemExit) as info:
        main(["simulate", "--seed", "1", "--seeds", "3"])
    assert info.value.code == 2


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "results"
    code = main(["reproduce", "--out", str(out), "--seeds", "8", "--sweep-seeds", "2",
                 "--quick"])
    return code, out


def test_reproduce_writes_report_with_table1_and_eight_panels(reproduced) -> None:
    code, out = reproduced
    assert code == 0
    text = (out / "report.md").read_text()
    assert "0.0071" in text and "0.0079" in text
    for n in (4, 5, 6, 7):
        for p in "ab":
            assert f"](fig{n}{p}.png)" in text
            assert (out / f"fig{n}{p}.png").read_bytes()[:4] == b"\x89PNG"
    for name in re.findall(r"\]\(([^)]+\.png)\)", text):
        assert (out / name).exists(), name
    summary = json.loads((out / "summary.json").read_text())
    mc = monte_carlo(PAPER, paper_scenario(True), 8)
    assert summary["table1"]["with"]["median"] == pytest.approx(mc.mse_median, rel=1e-12)
    assert "Theorem 1" in text and summary["failed"] == []
    assert summary["design"] == PAPER.identity() and PAPER.fingerprint() in text


def test_reproduce_refuses_a_foreign_folder(tmp_path, capsys) -> None:
    (tmp_path / "mine.txt").write_text("do not touch")
    assert main(["reproduce", "--out", str(tmp_path)]) == 2
    assert "--force" in capsys.readouterr().err
    assert (tmp_path / "mine.txt").read_text() == "do not touch"
    assert not (tmp_path / "report.md").exists()


def test_prepare_output_accepts_own_or_forced(tmp_path, reproduced) -> None:
    import shutil

    out = tmp_path / "copy"
    shutil.copytree(reproduced[1], out)  # the shared reproduction stays as it is
    assert report.prepare_output(out, force=False) == out  # marker present
    foreign = tmp_path / "f"
    foreign.mkdir()
    (foreign / "x").write_text("x")
    with pytest.raises(FileExistsError):
        report.prepare_output(foreign, force=False)
    assert report.prepare_output(foreign, force=True) == foreign
    (tmp_path / "file").write_text("x")
    with pytest.raises(FileExistsError):
        report.prepare_output(tmp_path / "file", force=True)


def _small_reproduction_failing(tmp_path, monkeypatch) -> str:
    """A minimal `srwnn reproduce` that must exit 1; returns its report."""
    monkeypatch.setattr(diagnostics, "SWEEP_LAMBDA1", (1e-3,))
    monkeypatch.setattr(diagnostics, "SWEEP_SPLITS", ("linear",))
    out = tmp_path / "r"
    assert main(["reproduce", "--out", str(out), "--seeds", "2", "--sweep-seeds", "1",
                 "--quick"]) == 1
    return (out / "report.md").read_text()


def test_reproduce_reports_a_failed_check_and_a_crashing_module(tmp_path, monkeypatch,
                                                                capsys) -> None:
    """One small reproduction with two faults planted (a failed check, a proof module that
    raises): each is reported in the report and the run exits 1. (One run for both: a
    reproduction is the suite's slowest step.)"""
    from srwnn.verification import checks
    from srwnn.verification.proofs import theorem1 as proofs

    real = checks.run_checks

    def wrong(design, **kw):  # the design under test is wrong: flipped eq. (25)
        from srwnn.verification.checks import CheckResult

        return checks.CheckList([*real(design, **kw), CheckResult(
            "V3 decreases along a flipped eq. (25)", False, 1.0, "it does not", "test")],
            [])

    def crash(design):
        raise RuntimeError("boom in the proofs")

    monkeypatch.setattr(checks, "run_checks", wrong)
    monkeypatch.setattr(proofs, "theorem1_verdict", crash)
    text = _small_reproduction_failing(tmp_path, monkeypatch)
    assert "FAILED" in text and "flipped eq. (25)" in text
    assert "FAILED to run" in text and "boom in the proofs" in text
    assert "failed checks" in capsys.readouterr().err


def test_report_table_rows_have_their_columns(reproduced) -> None:
    """Every row of every Markdown table has its header's columns: cells holding |E2| or
    |alpha| must not split a row."""
    _, out = reproduced
    bars = re.compile(r"(?<!\\)\|")
    tables, current = [], []
    for ln in (out / "report.md").read_text().splitlines():
        if ln.startswith("|"):
            current.append(ln)
        elif current:
            tables.append(current)
            current = []
    if current:
        tables.append(current)
    assert len(tables) >= 5
    for table in tables:
        n = len(bars.findall(table[0]))
        assert all(len(bars.findall(ln)) == n for ln in table), table
    # check figures are numbers now (CheckResult.figure), so no table cell need hold a
    # pipe; the escaping that keeps such a cell whole:
    from srwnn.reproduction.report import _esc

    assert _esc("|E2| <= 1") == "\\|E2\\| <= 1"


def test_reproduce_json_files_are_strict(reproduced) -> None:
    """summary.json held NaN (a figure of no number); every JSON file is strict now."""
    _, out = reproduced

    def refuse(name: str) -> None:
        raise ValueError(f"non-strict JSON constant {name}")

    files = sorted(out.glob("*.json"))
    assert {p.name for p in files} >= {"summary.json", "montecarlo_with.json"}
    for path in files:
        json.loads(path.read_text(), parse_constant=refuse)
    assert not (out / "INCOMPLETE").exists()


def test_reproduce_takes_a_design(tmp_path, monkeypatch) -> None:
    """Another design (not the REMUS plant): its own numbers, its own checks, no REMUS
    diagnostics; every check is run on the design given, not on its params."""
    from srwnn.symbolic.plants.remus_yaw import remus_yaw_plant
    from srwnn.verification import checks
    from srwnn.verification.proofs import theorem1

    monkeypatch.setattr(diagnostics, "SWEEP_LAMBDA1", (1e-3,))
    seen: list[str] = []
    monkeypatch.setattr(checks, "run_checks",
                        lambda design, **kw: seen.append(design.fingerprint())
                        or checks.CheckList([], []))
    monkeypatch.setattr(theorem1, "theorem1_verdict",
                        lambda design: seen.append(design.fingerprint()) or None)
    own = remus_yaw_plant("exact").replace(name="own", kind="user", options={})
    design = paper_design(k1=0.8).replace(plant=own, name="own plant")
    summary = report.reproduce(tmp_path / "r", design, seeds=2, sweep_seeds=1, quick=True)
    assert seen == [design.fingerprint()] * 2
    assert summary["design"] == design.identity() and summary["parts"]["plant"] == "own"
    assert summary["params"]["k1"] == 0.8 and summary["physics"] is None
    assert summary["ideal"] == [] and len({r["plant_split"] for r in summary["sweep"]}) == 1
    assert summary["table1"]["with"]["seed0"] == simulate(design).mse
    assert summary["extras"]["skipped"]  # the robust and 6-DOF sections say why not
    text = (tmp_path / "r" / "report.md").read_text()
    assert "Theorem 1" in text and design.fingerprint() in text


def test_reproduce_command_is_thin() -> None:
    """The body lives in srwnn/reproduction/; the command parses, calls and prints."""
    import inspect

    from srwnn.commands import reproduce as command

    assert len(inspect.getsource(command).splitlines()) < 150
    assert not hasattr(command, "reproduce") and not hasattr(command, "prepare_output")
