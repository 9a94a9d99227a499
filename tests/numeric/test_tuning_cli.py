"""`srwnn tune` end to end on a tiny budget, its refusals, and Ctrl-C."""

import importlib.util
import json
import math

import pytest
import tomllib

from srwnn.cli import main
from srwnn.design_file import load_design_file
from srwnn.numeric.tuning import search as tuning

TINY = ["tune", "--budget", "8", "--train-seeds", "2", "--holdout-seeds", "2", "--horizon",
        "10", "--long-horizon", "30", "--workers", "1", "--no-progress"]


def test_tune_writes_a_verified_design_or_says_why(tmp_path, capsys):
    rc = main([*TINY, "--wavelets", "1,2", "--out", str(tmp_path), "--json"])
    out = json.loads(capsys.readouterr().out)  # strict JSON: json.loads refuses NaN
    assert rc in (0, 1)
    per = out["n_wavelets_searched"]  # the outer loop: one search per N_w, best kept
    assert [r["n_wavelets"] for r in per] == [1, 2] and out["evaluations"] == 16
    best = min((r for r in per if r["feasible"]), key=lambda r: r["cost_train"])
    assert out["n_wavelets"] == best["n_wavelets"] and out["gains"] == best["gains"]
    assert out["status"] == ("verified" if rc == 0 else "failed verification")
    assert "RMS(E1) [rad]" in out["objective"]
    assert out["max_bound"]["status"] == "not requested"  # no --max-bound
    assert [r["set"] for r in out["held_out"]][:2] == [
        "held-out seeds", "held-out starts (psi0 +/- 0.5 rad)"]
    for row in out["held_out"]:
        assert row["tuned"]["n_runs"] == row["n_runs"] == row["table1"]["n_runs"]
    ver = out["verification"]
    assert ver["checks"] > 0 and "passed" in ver["long_horizon"]
    name = "design.toml" if rc == 0 else "rejected-design.toml"
    assert out["design_file"].endswith(name)
    data = tomllib.loads((tmp_path / name).read_text())
    assert {k: data["params"][k] for k in out["gains"]} == out["gains"]
    # tune's own output loads as --design FILE, as the design it names (issue 15 item 8)
    loaded = load_design_file(tmp_path / name)
    assert loaded.identity() == data["tune"]["design"]
    assert loaded.approximator.options["n_wavelets"] == out["n_wavelets"]
    assert json.loads((tmp_path / "tune.json").read_text())["seed"] == 0
    # an existing result is not overwritten silently
    assert main([*TINY, "--out", str(tmp_path)]) == 2
    assert "exists" in capsys.readouterr().err


@pytest.mark.parametrize("extra,needle", [
    (["--budget", "0"], "--budget"),
    (["--scenarios", "nowhere"], "scenario"),
    (["--plant", "nowhere"], "plant"),
    (["--tv-weight", "nan"], "--tv-weight"),
    (["--scheduler", "localhost:1"], "scheduler"),
    (["--seed", "-1"], "--seed"),
    (["--wavelets", "1,x"], "--wavelets"),
    (["--wavelets", "0"], "--wavelets"),
])
def test_bad_input_is_one_line_exit_2(extra, needle, capsys):
    assert main([*TINY, *extra]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1


def test_missing_machinery_is_said_not_faked(capsys):
    if importlib.util.find_spec("srwnn.verification.proofs.ultimate_bound") is None:
        assert main([*TINY, "--max-bound", "0.5"]) == 2
        assert "not available" in capsys.readouterr().err


def test_ctrl_c_writes_the_best_so_far(tmp_path, capsys, monkeypatch):
    real = tuning.search

    def interrupted(base, runs, evaluate, **kw):
        calls = {"n": 0}

        def ev(rs, P):
            calls["n"] += 1
            if calls["n"] > 4:  # start point (+ guard), one generation (+ guard)
                raise KeyboardInterrupt
            return evaluate(rs, P)

        return real(base, runs, ev, **kw)

    monkeypatch.setattr(tuning, "search", interrupted)
    rc = main([*TINY, "--budget", "40", "--out", str(tmp_path), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 130 and out["interrupted"] and out["generations"] == 1
    assert out["status"].startswith("interrupted")
    assert not (tmp_path / "design.toml").exists()
    data = tomllib.loads((tmp_path / "best-so-far.toml").read_text())
    assert all(math.isfinite(data["params"][k]) for k in out["gains"])
    assert load_design_file(tmp_path / "best-so-far.toml").identity() == data["tune"]["design"]


def test_tune_is_listed(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "tune" in capsys.readouterr().out


def test_max_bound_rejects_through_the_proof_machinery(capsys, tmp_path):
    """Near Table 1 the sampled certificate (verification/certificates/sampled.py) proves no
    bound (the network's linear weights can destabilise the loop): every candidate is
    infeasible under --max-bound, however loose."""
    rc = main([*TINY, "--max-bound", "1e9", "--json", "--out", str(tmp_path)])
    out = json.loads(capsys.readouterr().out)
    assert rc == 1 and out["status"] == "failed verification"
    assert out["max_bound"]["status"] == "checked"
    # no bound: inf, written as null in strict JSON
    assert out["max_bound"]["bounds_checked_deg"]
    assert all(v is None for v in out["max_bound"]["bounds_checked_deg"])
    assert not out["feasibility"]["feasible_found"]
    assert (tmp_path / "rejected-design.toml").exists()
    assert not (tmp_path / "design.toml").exists()


def test_max_bound_on_a_design_the_certificate_is_not_of_is_refused_first(capsys):
    """A command-filtered design: every candidate would be 'not proved' (the certificate is
    of eq. 24's loop), so --max-bound made every candidate infeasible after the search."""
    rc = main([*TINY, "--law", "command-filtered", "--max-bound", "30"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and err[0].startswith("srwnn tune: error: --max-bound:")
    assert "command-filtered backstepping" in err[0]
