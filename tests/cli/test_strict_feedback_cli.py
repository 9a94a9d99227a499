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
