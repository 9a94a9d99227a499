"""Nominal models from data (issue 17, item 3): the fit, the model's own figures, the CSV
reader, the [nominal] table."""

import csv
import math

import numpy as np
import pytest

from srwnn.design_file import load_design_file
from srwnn.numeric.identify.data import IdentData, read_csv, zigzag_data
from srwnn.numeric.identify.fit import fit_nomoto, linear_nomoto, nominal_nomoto
from srwnn.numeric.tuning.files import write_design
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.plants.library import get_plant
from srwnn.symbolic.plants.nominal import NomotoModel, identified_nominal, with_nominal
from srwnn.symbolic.plants.remus_yaw import remus_yaw_model


def test_quadratic_fit_recovers_the_yaw_plant():
    # the yaw-only plant is exactly r_dot = a r + c r|r| + b delta: the fit must return it
    # (with the data's own RK4 substeps the prediction is the data's integrator)
    true = remus_yaw_model()
    data = zigzag_data(get_plant("remus-yaw"), horizon=60.0)
    fit = fit_nomoto(data, nonlinear="quadratic", substeps=10)
    T = -1.0 / true.f_linear
    assert fit.T == pytest.approx(T, rel=1e-8)
    assert fit.K == pytest.approx(true.b * T, rel=1e-8)
    assert fit.n2 == pytest.approx(-true.f_quadratic * T, rel=1e-8)
    assert fit.residual_rms < 1e-9 and fit.r2 > 0.999999
    cubic = fit_nomoto(data)  # the wrong nonlinear term leaves a residual
    assert cubic.residual_rms > 100 * fit.residual_rms


def test_linear_figures_of_the_models():
    yaw = linear_nomoto(get_plant("remus-yaw"))
    nom = nominal_nomoto(get_plant("remus-yaw"))
    assert yaw["K"] == pytest.approx(nom["K"]) and yaw["T"] == pytest.approx(nom["T"])
    # sway-yaw: G(s) = C (sI - A)^-1 B of the 2x2 linearisation (docs/plants.md), the
    # rudder command delta = -dr
    A = np.array([[-0.80277, -0.60448], [-4.62297, -0.50980]])
    B = -np.array([0.29730, -1.68206])
    C = np.array([0.0, 1.0])
    g0 = -C @ np.linalg.solve(A, B)
    g1 = -C @ np.linalg.solve(A, np.linalg.solve(A, B))
    sy = linear_nomoto(get_plant("sway-yaw"))
    assert sy["K"] == pytest.approx(g0, rel=1e-3) and sy["T"] == pytest.approx(-g1 / g0,
                                                                               rel=1e-3)
    assert sy["unstable_poles"] == 1 and sy["T"] < 0


def test_csv_round_trip_and_errors(tmp_path):
    data = zigzag_data(get_plant("sway-yaw"), horizon=30.0)
    path = tmp_path / "log.csv"
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["time", "rudder", "heading", "yaw_rate"])
        for row in zip(data.t, np.degrees(data.delta), np.degrees(data.psi),
                       np.degrees(data.r), strict=True):
            w.writerow([repr(float(v)) for v in row])
    back = read_csv(path, degrees=True)
    assert np.allclose(back.r, data.r) and np.allclose(back.delta, data.delta)
    assert fit_nomoto(back).T == pytest.approx(fit_nomoto(data).T, rel=1e-6)
    bad = tmp_path / "bad.csv"
    bad.write_text("time,heading,yaw_rate\n0,0,0\n")
    with pytest.raises(ValueError, match="delta"):
        read_csv(bad)
    bad.write_text("t,psi,r,delta\n0,0,0,x\n")
    with pytest.raises(ValueError, match="line 2"):
        read_csv(bad)
    with pytest.raises(ValueError, match="increasing"):
        IdentData(t=np.zeros(30), psi=np.zeros(30), r=np.zeros(30), delta=np.zeros(30))


def test_nominal_model_validation_and_design_file(tmp_path):
    with pytest.raises(ValueError, match="B_bar"):
        NomotoModel(K=1.0, T=-1.0)
    with pytest.raises(ValueError, match="T must be non-zero"):
        NomotoModel(K=1.0, T=0.0)
    model = NomotoModel(K=-0.9, T=-1.7, n3=-30.0, bias=0.02)
    plant = get_plant("6dof")
    ident = with_nominal(plant, model)
    assert ident.rhs is plant.rhs and identified_nominal(ident) == model
    assert float(ident.nominal_B([0, 0])) == pytest.approx(model.K / model.T)
    assert float(ident.nominal_F([0, 0.1])) == pytest.approx(
        (0.02 - 0.1 + 30.0 * 0.1**3) / -1.7)
    d = paper_design().replace(plant=ident, delta_max=math.radians(15))
    write_design(tmp_path / "d.toml", d, {"source": "test"}, record="identify")
    text = (tmp_path / "d.toml").read_text()
    assert "[nominal]" in text and "[identify]" in text
    assert load_design_file(tmp_path / "d.toml").fingerprint() == d.fingerprint()
    (tmp_path / "e.toml").write_text('[plant]\nname = "6dof"\n[nominal]\nK = 1.0\n')
    with pytest.raises(ValueError, match="nominal"):
        load_design_file(tmp_path / "e.toml")
