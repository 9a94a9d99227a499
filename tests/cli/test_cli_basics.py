import os
import subprocess
import sys
from pathlib import Path

import pytest

from srwnn import cli

SCRIPT = Path(sys.executable).with_name("srwnn")


def test_help_lists_the_six_subcommands(capsys):
    with pytest.raises(SystemExit) as ex:
        cli.main(["--help"])
    assert ex.value.code == 0
    out = capsys.readouterr().out
    for name in ("derive", "verify", "simulate", "codegen", "bench", "reproduce"):
        assert name in out


def test_version(capsys):
    with pytest.raises(SystemExit):
        cli.main(["--version"])
    assert capsys.readouterr().out.startswith("srwnn ")


def test_unknown_option_is_one_line_exit_2(capsys):
    with pytest.raises(SystemExit) as ex:
        cli.main(["--bogus"])
    assert ex.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "--bogus" in err


def test_value_error_in_a_command_is_one_line_exit_2(monkeypatch, capsys):
    from srwnn.commands import reproduce

    def boom(args):
        from srwnn.symbolic.params import ControllerParams

        ControllerParams(k1=-1.0)

    monkeypatch.setattr(reproduce, "run", boom)
    assert cli.main(["reproduce"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "k1" in err and "-1.0" in err


@pytest.mark.skipif(not SCRIPT.exists(), reason="console script not installed next to python")
def test_installed_entry_point_works_outside_the_checkout(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run([str(SCRIPT), "--help"], cwd=tmp_path, capture_output=True, text=True,
                         env=env, check=True).stdout
    assert "reproduce" in out
    subprocess.run(
        [sys.executable, "-c", "import srwnn.symbolic, srwnn.numeric, srwnn.verification"],
        cwd=tmp_path, check=True, env=env,
    )
