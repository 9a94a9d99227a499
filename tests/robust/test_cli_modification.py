"""`srwnn derive|verify|simulate --modification` (issue 9)."""

from __future__ import annotations

import json

import pytest

from srwnn.cli import main


def test_derive_prints_the_bound(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["derive", "--modification", "sigma", "--json"]) == 0
    ub = json.loads(capsys.readouterr().out)["ultimate_bound"]
    assert {"c", "b", "E1_max", "E2_max", "weight_error_max", "proved"} <= set(ub)
    assert ub["proved"] and ub["c"] > 0
    assert main(["derive", "--modification", "e"]) == 0
    out = capsys.readouterr().out
    assert "no bound V3_dot <= -c V3 + b" in out and "counterexample" in out
    assert main(["derive", "--modification", "deadzone"]) == 0  # no argument: said, not failed
    assert "no proved bound for modification 'deadzone'" in capsys.readouterr().out
    assert main(["derive", "--modification", "projection", "--latex"]) == 0
    assert r"\dot V_3 \le -c V_3 + b" in capsys.readouterr().out


def test_bad_modification_is_one_line_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--modification", "leaky"])
    assert exc.value.code == 2
    rc = main(["simulate", "--modification", "sigma", "--sigma1", "-1", "--json"])
    err = capsys.readouterr().err
    assert rc == 2 and "sigma1" in err and "Traceback" not in err


def test_derive_bounds_option(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["derive", "--modification", "sigma", "--bounds", "1,0.5,3,1.3",
                 "--json"]) == 0
    ub = json.loads(capsys.readouterr().out)["ultimate_bound"]
    assert ub["assumptions"]["A_star_max"] == 1.0 and ub["b"] < 3.85
    assert main(["derive", "--modification", "sigma", "--bounds", "1,x"]) == 2
    assert "bounds" in capsys.readouterr().err
