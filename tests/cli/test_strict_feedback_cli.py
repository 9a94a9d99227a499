"""A strict-feedback design through the CLI (issue 18): `srwnn derive` prints its V_n proofs,
`srwnn simulate` runs it from its x0, the heading law's options refuse it with one line."""

from __future__ import annotations

import json
import sys
import textwrap

import pytest

from srwnn import cli

MODULE = textwrap.dedent('''
    import srwnn
    from srwnn.symbolic.plants.strict_feedback import chain_plant
    from srwnn.verification.proofs.strict_feedback import proof_chain_design

    def design() -> srwnn.Design:
        return proof_chain_design(2)

    def runnable() -> srwnn.Design:
        return srwnn.backstepping_design(chain_plant(2, x0=[0.3, 0.0]), [1.0, 1.0],
                                         {2: srwnn.srwnn_approximator(1)}, name="sf run")
''')


@pytest.fixture()
def design_file(tmp_path, monkeypatch):
    (tmp_path / "sfchain.py").write_text(MODULE)
    path = tmp_path / "sf.toml"
    path.write_text('design = "sfchain:design"\n')
    (tmp_path / "run.toml").write_text('design = "sfchain:runnable"\n')
    monkeypatch.syspath_prepend(str(tmp_path))
    yield path
    sys.modules.pop("sfchain", None)


def test_derive_prints_the_vn_proofs(design_file, capsys) -> None:
    assert cli.main(["derive", "--design", str(design_file), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["proved"] and out["law"]["order"] == 2 and len(out["proofs"]) == 4
    assert out["design"]["fingerprint"]


def test_derive_latex_is_one_line_exit_2(design_file, capsys) -> None:
    assert cli.main(["derive", "--design", str(design_file), "--latex"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "heading law" in err[0]


def test_simulate_runs_it(design_file, capsys) -> None:
    run = design_file.parent / "run.toml"
    assert cli.main(["simulate", "--design", str(run), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["design"]["name"] == "sf run" and out["mse"] >= 0


@pytest.mark.parametrize("argv, needle", [
    (["tune", "--budget", "4", "--workers", "1"], "tune: built for the heading law"),
    (["compare", "--seeds", "2"], "compare: built for the heading law"),
    (["export-fmu", "--out", "x.fmu"], "export-fmu: built for the heading law"),
    (["certify", "--quick"], "certify: built for the heading law"),
])
def test_the_heading_law_tools_refuse_it_by_its_law(design_file, tmp_path, monkeypatch,
                                                    capsys, argv, needle) -> None:
    """tune said 'the Lyapunov candidate <function vn at 0x...> is not V3 of eq. (27)';
    certify raised an AttributeError (nominal_F); export-fmu ran the loop first."""
    monkeypatch.chdir(tmp_path)
    run = design_file.parent / "run.toml"
    assert cli.main([*argv, "--design", str(run)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0] and "'strict-feedback'" in err[0], err


@pytest.mark.parametrize("argv, needle", [
    (["--k1", "3"], "--k1: the strict-feedback law does not read params.k1"),
    (["--k2", "3"], "--k2: the strict-feedback law does not read params.k2"),
    (["--filter-omega", "3"], "--filter-omega: filter_omega is not a setting of the "
                              "'strict-feedback' law"),
    (["--integral-gain", "0.2"], "--integral-gain: integral_gain is not a setting"),
])
def test_heading_gains_and_law_settings_are_refused_not_ignored(design_file, capsys, argv,
                                                                needle) -> None:
    """--k1 changed the fingerprint and nothing else (the law reads K_1..K_n); a law
    setting was an AttributeError traceback."""
    assert cli.main(["design", "--show", "--design", str(design_file), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0], err


def test_codegen_on_a_named_scenario_then_check_package(design_file, tmp_path,
                                                        capsys) -> None:
    """codegen ran the paper's heading scenario only: a chain whose loop diverges on it (the
    worked example's) could not be exported from the command line."""
    run, out = design_file.parent / "run.toml", tmp_path / "c"
    assert cli.main(["codegen", "--design", str(run), "--scenario", "zigzag", "--out",
                     str(out)]) == 0
    manifest = json.loads((out / "srwnn_manifest.json").read_text())
    assert manifest["scenario"]["name"] == "zigzag"
    capsys.readouterr()
    assert cli.main(["check-package", str(out)]) == 0
    assert "check-package: all hold" in capsys.readouterr().out
    assert cli.main(["codegen", "--design", str(run), "--scenario", "nope", "--out",
                     str(tmp_path / "d")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("srwnn codegen: error: --scenario:"), err
