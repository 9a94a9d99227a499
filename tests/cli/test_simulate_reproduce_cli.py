"""`srwnn simulate` and `srwnn reproduce` end to end (in-process, small seed counts)."""

from __future__ import annotations

import json
import re

import pytest

from srwnn.cli import main
from srwnn.commands import reproduce as report
from srwnn.numeric import diagnostics
from srwnn.numeric.simulate.run import monte_carlo, simulate
from srwnn.symbolic.scenarios.catalog import paper_scenario


def test_simulate_json_has_the_issue_keys(capsys) -> None:
    assert main(["simulate", "--scenario", "paper", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("mse", "max_abs_delta", "saturated_fraction", "seed", "disturbance", "A0"):
        assert key in data
    assert data["disturbance"] is True and data["seed"] == 0 and len(data["A0"]) == 9
    assert data["mse"] == pytest.approx(simulate(seed=0).mse, rel=1e-12)


def test_simulate_seeds_json_band(capsys) -> None:
    assert main(["simulate", "--seeds", "6", "--no-disturbance", "--json",
                 "--no-progress"]) == 0
    data = json.loads(capsys.readouterr().out)
    mc = monte_carlo(None, paper_scenario(False), 6)
    assert data["disturbance"] is False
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
    mc = monte_carlo(None, paper_scenario(True), 8)
    assert summary["table1"]["with"]["median"] == pytest.approx(mc.mse_median, rel=1e-12)
    assert "Theorem 1" in text and summary["failed"] == []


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


def test_reproduce_reports_a_failed_check_and_exits_1(tmp_path, monkeypatch, capsys) -> None:
    from srwnn.verification.trajectory import lyapunov as trajectory

    real = trajectory.check_boundary_layer_bound

    def broken(params=None, **kw):  # the design under test is wrong: flipped eq. (25)
        kw.setdefault("design", trajectory.flipped_adaptation_graph)
        return real(params, **kw)

    monkeypatch.setattr(trajectory, "check_boundary_layer_bound", broken)
    text = _small_reproduction_failing(tmp_path, monkeypatch)
    assert "FAILED" in text and "boundary-layer bound" in text
    assert "failed checks" in capsys.readouterr().err


def test_reproduce_reports_a_crashing_proof_module(tmp_path, monkeypatch, capsys) -> None:
    from srwnn.verification.proofs import theorem1 as proofs

    def crash(params=None):
        raise RuntimeError("boom in the proofs")

    monkeypatch.setattr(proofs, "theorem1_verdict", crash)
    text = _small_reproduction_failing(tmp_path, monkeypatch)
    assert "FAILED to run" in text and "boom in the proofs" in text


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
    """Another design (not the REMUS plant object): its own numbers, no REMUS diagnostics."""
    from srwnn.numeric.simulate.run import simulate
    from srwnn.symbolic.design import paper_design
    from srwnn.symbolic.plants.model import remus_yaw_plant

    monkeypatch.setattr(diagnostics, "SWEEP_LAMBDA1", (1e-3,))
    monkeypatch.setattr(report, "_external_checks",
                        lambda design, quick: {"errors": {}, "checks": [], "theorem1": None})
    design = paper_design(k1=0.8).replace(plant=remus_yaw_plant("exact").replace(name="own"))
    summary = report.reproduce(tmp_path / "r", design, seeds=2, sweep_seeds=1, quick=True)
    assert summary["params"]["k1"] == 0.8 and summary["physics"] is None
    assert summary["ideal"] == [] and {r["plant_split"] for r in summary["sweep"]} == {"linear"}
    assert summary["table1"]["with"]["seed0"] == simulate(design).mse
    assert "Theorem 1" in (tmp_path / "r" / "report.md").read_text()
