"""`srwnn derive` and `srwnn verify` from the command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import sympy as sp

from srwnn.cli import main
from srwnn.symbolic.design import paper_design

ROOT = Path(__file__).resolve().parents[2]


def test_derive_json_parses(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["derive", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert set(obj) == {"design", "vdot3", "residual", "adaptation_laws", "theorem1",
                        "symbols"}
    assert obj["design"] == paper_design().identity()
    assert set(obj["adaptation_laws"]) == {"A_hat_dot", "theta_u_hat_dot"}
    assert set(obj["theorem1"]) == {"beta_zero", "beta_positive", "bound", "proved",
                                    "applies"}
    assert obj["theorem1"]["proved"] is True and obj["theorem1"]["applies"].startswith(
        "beta = 0.7 > 0")
    vdot = sp.sympify(obj["vdot3"])
    assert sp.Symbol("alpha", real=True) in vdot.free_symbols
    assert sp.sympify(obj["adaptation_laws"]["A_hat_dot"]).shape == (9, 1)
    assert "E2" in obj["symbols"] and "meaning" not in obj["symbols"]


def test_derive_text_and_two_wavelets(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["derive", "--wavelets", "2"]) == 0
    out = capsys.readouterr().out
    assert "dOmega_hat/dA_hat" in out and "d/dw_2" in out
    assert "16/16 identically 0" in out
    assert "Residual" in out


def test_derive_latex_is_the_document(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["derive", "--latex"]) == 0
    assert capsys.readouterr().out == (ROOT / "docs" / "derivation.md").read_text()


def test_verify_passes_and_lists_every_check(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["verify", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["passed"] is True
    names = [c["name"] for c in obj["checks"]]
    assert obj["design"] == paper_design().identity()
    assert all({"name", "passed", "figure", "detail", "source"} <= set(c)
               for c in obj["checks"])
    assert all(c["figure"] is None or isinstance(c["figure"], (int, float))
               for c in obj["checks"])
    for needle in ("A_tilde and theta_tilde terms cancel (N_w = 1",
                   "A_tilde and theta_tilde terms cancel (N_w = 2",
                   "rejects wrong laws", "derived laws", "finite differences",
                   "sympy SRWNN", "region certificate", "attribution", "Theorem 1 verdict",
                   "sampled update", "(case a)", "(case b)", "(case c)"):
        assert any(needle in n for n in names), needle
    assert {s["name"] for s in obj["skipped"]} >= {
        "eq. (25) with the network's own dy_dA", "network dy_dA vs finite differences",
        "ultimate bound of the robust modification (issue 9)"}
    assert all(s["reason"] for s in obj["skipped"])
    assert main(["verify", "--quick"]) == 0
    table = capsys.readouterr().out
    assert table.splitlines()[0].split() == ["check", "verdict", "figure"]
    assert "checks passed" in table.splitlines()[-1]


def test_verify_exits_1_for_a_wrong_design(tmp_path, capsys: pytest.CaptureFixture[str]
                                           ) -> None:
    """A user network whose dy_dA is negated (examples/your_own_design.py) must fail."""
    (tmp_path / "wrong.toml").write_text(
        'design = "wrong_design:wrong"\n')
    (tmp_path / "wrong_design.py").write_text(
        "import sys\n"
        f"sys.path.insert(0, {str(ROOT / 'examples')!r})\n"
        "from your_own_design import user_design\n"
        "from srwnn.symbolic.design import Design\n\n\n"
        "def wrong() -> Design:\n"
        "    return user_design(negate_gradient=True).replace(name='negated dy_dA')\n")
    assert main(["verify", "--quick", "--json", "--design", str(tmp_path / "wrong.toml")]) == 1
    obj = json.loads(capsys.readouterr().out)
    assert obj["passed"] is False and obj["design"]["name"] == "negated dy_dA"
    assert any(not c["passed"] for c in obj["checks"])


@pytest.mark.parametrize("argv", [["derive", "--wavelets", "0"], ["verify", "--beta", "-1"]])
def test_bad_input_exits_2(argv, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert "n_wavelets" in err or "beta" in err


# ---- a design of another law, and networks that read more than [psi, r] -----------------

def test_derive_names_a_law_structure_and_says_theorem1_is_not_about_it(
        capsys: pytest.CaptureFixture[str]) -> None:
    """derive --json printed Theorem 1's statements for a command-filtered design without
    saying they are eq. (24)'s, and the laws against eq. (14)'s E2 ('NOT equal')."""
    argv = ["derive", "--law", "command-filtered", "--filter-omega", "4"]
    assert main([*argv, "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["law"]["name"] == "command-filtered" and obj["law"]["filter_omega"] == 4.0
    assert obj["theorem1"]["proved"] is False
    assert obj["theorem1"]["applies"].startswith("not to this design")
    assert "aux_0" in obj["symbols"] and "x2c" in obj["symbols"]["aux_0"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "law: command-filtered backstepping" in out
    assert "A_hat_dot = lambda1 e2 (the law's error) dOmega_hat/dA_hat  (entrywise: equal" in out


@pytest.mark.parametrize("extra", [["--latex"], ["--modification", "sigma", "--bounds",
                                                 "2,1,3,1.3"]])
def test_derive_refuses_eq24s_document_and_bound_for_another_law(
        extra: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["derive", "--law", "integral", *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "eq. (24)'s" in err, err


def test_derive_prints_no_eq24_bound_for_a_modified_law_structure(
        capsys: pytest.CaptureFixture[str]) -> None:
    """It printed eq. (24)'s sigma bound (c = 1e-4, b = 3.85) for an integral design."""
    assert main(["derive", "--json", "--law", "integral", "--modification", "sigma"]) == 0
    assert "ultimate_bound" not in json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("inputs", ["r-delta_prev", "v-r"])
def test_derive_a_network_that_reads_more_than_psi_r(
        inputs: str, tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    """It raised (a traceback for the kept command, 'inputs[0] must have 3 values' for v)."""
    path = tmp_path / "d.toml"
    path.write_text(f'[plant]\nname = "sway-yaw"\n[approximator]\ninputs = "{inputs}"\n')
    assert main(["derive", "--json", "--design", str(path)]) == 0
    obj = json.loads(capsys.readouterr().out)
    key = "aux_0" if inputs == "r-delta_prev" else "v"
    assert key in obj["symbols"], sorted(obj["symbols"])
    assert obj["theorem1"]["proved"] is True
