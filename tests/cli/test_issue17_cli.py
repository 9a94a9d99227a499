"""The command line of issue 17: identify (a simulated manoeuvre and a CSV), --plant-family on
simulate, compare and tune, --law and its settings, --pareto, the refusals (one line, exit 2)."""

import csv
import json

import numpy as np
import pytest

from srwnn.cli import main
from srwnn.design_file import load_design_file


def test_identify_writes_a_nominal_design(tmp_path, capsys):
    rc = main(["identify", "--plant", "remus-yaw", "--nonlinear", "quadratic", "--horizon",
               "60", "--out", str(tmp_path), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    fit = out["fit"]
    assert fit["K"] == pytest.approx(out["model_figures"]["K"], rel=1e-3)
    assert fit["T"] == pytest.approx(out["nominal_before"]["T"], rel=1e-3)
    assert out["omega_rms"]["identified"] < out["omega_rms"]["before"]
    d = load_design_file(tmp_path / "design.toml")
    assert d.identity() == out["identified_design"]
    assert main(["identify", "--plant", "remus-yaw", "--out", str(tmp_path)]) == 2
    assert "exists" in capsys.readouterr().err


@pytest.mark.parametrize("argv,needle", [
    (["identify", "--csv", "/nonexistent.csv"], "--csv"),
    (["identify", "--window", "0"], "window"),
    (["identify", "--horizon", "1"], "samples"),
    (["compare", "--family-size", "3"], "--plant-family"),
    (["simulate", "--plant-family", "sway-yaw-perturbed", "--family-size", "0"],
     "--family-size"),
    (["simulate", "--plant-family", "sway-yaw-perturbed", "--sensor-noise", "-1"],
     "--sensor-noise"),
    (["compare", "--plant-family", "sway-yaw-perturbed", "--plant", "6dof"],
     "--plant-family"),
    (["compare", "--plant-family", "sway-yaw-perturbed", "--controllers", "nope"],
     "--controllers"),
    (["simulate", "--law", "integral", "--integral-gain", "-1"], "integral"),
    (["simulate", "--filter-omega", "4"], "--filter-omega"),  # not a setting of eq. (24)
    (["simulate", "--law", "integral", "--rudder-rate", "1"], "--rudder-rate"),
    (["simulate", "--law", "command-filtered", "--filter-zeta", "-1"], "--filter-zeta"),
    (["simulate", "--law", "command-filtered", "--filter-omega", "30"], "--filter-omega"),
    (["simulate", "--actuator-rate", "1"], "--actuator-rate"),
    (["tune", "--plant-family", "sway-yaw-perturbed", "--train-family-seed", "0"],
     "--train-family-seed"),
    (["tune", "--pareto", "1,x"], "--pareto"),
    (["tune", "--decile-weight", "2"], "--decile-weight"),
])
def test_bad_input_is_one_line_exit_2(argv, needle, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1


def test_simulate_and_compare_on_a_family(capsys):
    base = ["--plant-family", "sway-yaw-perturbed", "--family-size", "2", "--family-seed",
            "4", "--scenario", "zigzag", "--json", "--no-progress"]
    assert main(["simulate", *base, "--horizon", "20", "--seeds", "2"]) == 0
    sim = json.loads(capsys.readouterr().out)
    assert len(sim["runs"]) == 4 and sim["plant_family"]["seed"] == 4
    assert len(sim["plant_family"]["members"]) == 2 and sim["measurement"]["delay_samples"] == 1
    assert main(["compare", *base, "--controllers", "srwnn,backstepping,ismc"]) == 0
    cmp_ = json.loads(capsys.readouterr().out)
    row = next(r for r in cmp_["rows"] if r["controller"] == "ismc" and r["scenario"] == "all")
    assert {"rms_deg", "rms_deg_worst_decile", "rms_deg_max", "rudder_tv_deg",
            "saturated_fraction", "n_diverged", "family_seed"} <= set(row)
    assert "met" in cmp_["goal"]


def test_tune_on_a_training_family_with_a_front(tmp_path, capsys):
    rc = main(["tune", "--plant", "sway-yaw", "--plant-family", "sway-yaw-perturbed",
               "--family-size", "2", "--train-family-size", "2", "--scenarios", "zigzag",
               "--family-scenarios", "zigzag", "--horizon", "20", "--budget", "4",
               "--popsize", "2", "--train-seeds", "1", "--holdout-seeds", "1",
               "--family-seeds", "1", "--long-horizon", "30", "--workers", "1",
               "--pareto", "0,1", "--decile-weight", "0.5", "--out", str(tmp_path),
               "--json", "--no-progress"])
    out = json.loads(capsys.readouterr().out)
    assert rc in (0, 1)
    assert out["training_family"]["seed"] == 1 and out["held_out_family"]["family"]["seed"] == 0
    table = out["held_out_family"]["training_vs_held_out"]
    assert [r["design"] for r in table] == ["tuned", "start", "tuned", "start"]
    par = out["pareto"]
    assert par["front"] and sum(r["chosen"] for r in par["front"]) == 1
    assert out["gains"] == next(r["gains"] for r in par["front"] if r["chosen"])
    assert (tmp_path / "pareto.png").is_file()
    assert "worst decile" in out["objective"]


def _zigzag_csv(path, rows=None):
    """A logged zigzag of the sway-yaw plant as a CSV in degrees (or ``rows`` as given)."""
    from srwnn.numeric.identify.data import zigzag_data
    from srwnn.symbolic.plants.library import get_plant

    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["time", "heading", "yaw_rate", "rudder"])
        if rows is None:
            data = zigzag_data(get_plant("sway-yaw"), horizon=30.0)
            rows = zip(data.t, *(np.degrees(v) for v in (data.psi, data.r, data.delta)),
                       strict=True)
            rows = [[repr(float(v)) for v in row] for row in rows]
        w.writerows(rows)
    return path


def test_identify_a_logged_csv(tmp_path, capsys):
    path = _zigzag_csv(tmp_path / "log.csv")
    rc = main(["identify", "--plant", "sway-yaw", "--csv", str(path), "--degrees",
               "--out", str(tmp_path / "ident"), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    assert str(path) in out["data"]["source"] and out["data"]["samples"] == 300
    fit = out["fit"]
    assert fit["T"] < 0 and fit["r2"] > 0.99  # the directionally unstable vehicle, fitted
    d = load_design_file(tmp_path / "ident" / "design.toml")
    assert d.identity() == out["identified_design"]
    assert d.plant.nominal_B([0.0, 0.0]) == pytest.approx(fit["K"] / fit["T"])


@pytest.mark.parametrize("rows,needle", [
    ([["0", "0", "0"]], "delta"),  # a row short of the header
    ([[str(0.1 * i), "0", "0", "x" if i == 5 else "0"] for i in range(30)], "line 7"),
    ([[str(0.1 * i), "0", "nan", "0"] for i in range(30)], "finite"),
    ([["0", "0", "0", "0"]] * 30, "increasing"),
    ([[str(0.1 * i), "0", "0", "0"] for i in range(5)], "samples"),
])
def test_a_bad_csv_is_one_line_exit_2(tmp_path, rows, needle, capsys):
    path = _zigzag_csv(tmp_path / "bad.csv", rows)
    assert main(["identify", "--csv", str(path)]) == 2
    err = capsys.readouterr().err
    assert "--csv" in err and needle in err and err.count("\n") == 1, err


def test_law_and_its_settings_reach_the_design(tmp_path, capsys):
    argv = ["--law", "command-filtered", "--filter-omega", "4", "--rudder-rate", "0.5"]
    assert main(["simulate", *argv, "--horizon", "10", "--json"]) == 0
    cfb = json.loads(capsys.readouterr().out)
    assert main(["simulate", "--horizon", "10", "--json"]) == 0
    paper = json.loads(capsys.readouterr().out)
    assert cfb["design"]["fingerprint"] != paper["design"]["fingerprint"]
    assert cfb["mse"] != paper["mse"] and "--law command-filtered" in cfb["design"]["name"]
    # the settings are written into, and read back from, the design file
    assert main(["identify", "--plant", "remus-yaw", "--nonlinear", "quadratic", "--horizon",
                 "60", "--law", "integral", "--integral-gain", "0.2", "--out",
                 str(tmp_path)]) == 0
    capsys.readouterr()
    law = load_design_file(tmp_path / "design.toml").law
    assert law.name == "integral" and law.settings() == {"integral_gain": 0.2}
