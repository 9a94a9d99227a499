"""The design file `srwnn tune` writes: every part named in a table, loadable by --design FILE."""

import math

import pytest
import tomllib
from designs import actuator_design, actuator_plant, rbf_approximator

from srwnn.design_file import load_design_file
from srwnn.numeric.tuning.files import design_toml, toml_value, write_design
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.plants.library import get_plant
from srwnn.symbolic.plants.remus_yaw import remus_yaw_plant

PAPER = paper_design()


def test_the_paper_design_in_tables():
    data = tomllib.loads(design_toml(PAPER, {"seed": 3}, header="a\nb"))
    assert data["name"] == "paper" and "disturbance" not in data
    assert data["params"] == PAPER.params.to_dict()
    assert data["approximator"] == {"wavelets": 1, "gradient": "truncated"}
    assert data["plant"] == {"name": "remus-yaw", "split": "linear"}
    assert data["modification"] == {"name": "none"}
    assert data["tune"] == {"seed": 3, "design": PAPER.identity()}


def test_tune_metadata_round_trips():
    text = design_toml(PAPER, {"seed": 3, "objective": 'say "why"', "cost": math.inf,
                               "skip": None, "bounds": {"k1": [0.05, 20.0]}}, header="a\nb")
    assert text.startswith("# a\n# b\n")
    tune = tomllib.loads(text)["tune"]
    assert tune["cost"] == math.inf and tune["bounds"]["k1"] == [0.05, 20.0]
    assert tune["objective"] == 'say "why"' and "skip" not in tune
    with pytest.raises(ValueError, match="TOML"):
        toml_value(object())
    with pytest.raises(ValueError, match="TOML"):
        toml_value(None)


DESIGNS = {
    "paper": lambda: PAPER,
    "tuned-gains": lambda: paper_design(k1=0.1 + 0.2, lambda1=0.0, delta_max=math.inf),
    "sigma": lambda: paper_design(modification="sigma", sigma1=0.02, sigma2=0.7),
    "projection": lambda: paper_design(modification="projection", weight_bound=2.5),
    "recurrent-nw3-exact": lambda: paper_design("exact", n_wavelets=3, gradient="recurrent"),
    "sway-yaw": lambda: paper_design().replace(plant=get_plant("sway-yaw"), name="sway"),
    "no-disturbance": lambda: paper_design(k2=0.6).replace(disturbance=None, name="calm"),
}


@pytest.mark.parametrize("key", list(DESIGNS))
def test_the_written_file_loads_as_the_same_design(key, tmp_path):
    """Issue 15 item 8: tune's output loads with --design FILE, as the design it names."""
    design = DESIGNS[key]()
    path = write_design(tmp_path / "design.toml", design, {"status": "verified"})
    loaded = load_design_file(path)
    assert loaded.fingerprint() == design.fingerprint()
    assert loaded.identity() == design.identity() == tomllib.loads(
        path.read_text())["tune"]["design"]


def test_a_different_design_loads_as_a_different_fingerprint(tmp_path):
    # the test of the test: the comparison above tells designs apart
    path = write_design(tmp_path / "d.toml", paper_design(modification="sigma"), {})
    assert load_design_file(path).fingerprint() != paper_design(modification="e").fingerprint()


@pytest.mark.parametrize(("make", "match"), [
    (lambda: actuator_design(rbf_approximator()), "network 'RBF \\(5\\)'"),
    (lambda: PAPER.replace(plant=actuator_plant()), "plant 'yaw\\+actuator'"),
    (lambda: PAPER.replace(plant=remus_yaw_plant("linear", 1.2)), "plant 'remus-yaw"),
    (lambda: PAPER.replace(disturbance=lambda t, x: 0.1 * t), "disturbance"),
    (lambda: PAPER.replace(lyapunov=lambda E1, E2, At, tt, lambda1, lambda2: E1**2),
     "Lyapunov"),
])
def test_a_part_no_table_states_is_refused_not_written(make, match, tmp_path):
    with pytest.raises(ValueError, match=match):
        write_design(tmp_path / "d.toml", make(), {})
    assert not (tmp_path / "d.toml").exists()


def test_an_existing_file_is_not_overwritten_silently(tmp_path):
    path = write_design(tmp_path / "d.toml", PAPER, {})
    with pytest.raises(FileExistsError, match="--force"):
        write_design(path, paper_design(k1=2.0), {})
    assert tomllib.loads(path.read_text())["params"]["k1"] == 0.5
    write_design(path, paper_design(k1=2.0), {}, overwrite=True)
    assert tomllib.loads(path.read_text())["params"]["k1"] == 2.0
