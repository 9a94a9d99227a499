"""Plant families (issue 17, item 1): draws, the parametric plant, physics of the members."""

import math

import numpy as np
import pytest

from srwnn.symbolic.plants.families import FAMILIES, get_family, six_dof_member_state
from srwnn.symbolic.plants.family_draws import (
    INDEPENDENT,
    RANGES,
    draw_member,
    member_coefficients,
)
from srwnn.symbolic.plants.library import get_plant
from srwnn.symbolic.plants.remus_coefficients import PRESTERO
from srwnn.verification.plants.checks import energy_check


def test_registry_and_bad_input():
    assert set(FAMILIES) == {"remus-6dof-perturbed", "sway-yaw-perturbed"}
    for kw, field in (({"size": 0}, "family_size"), ({"seed": -1}, "family_seed"),
                      ({"size": 2.5}, "family_size"), ({"seed": True}, "family_seed")):
        with pytest.raises(ValueError, match=field):
            get_family("sway-yaw-perturbed", **{"size": 2, "seed": 0, **kw})
    with pytest.raises(ValueError, match="plant family"):
        get_family("nowhere")


def test_draws_lie_in_the_issue_ranges_and_are_prefix_stable():
    fam = get_family("remus-6dof-perturbed", 6, 3)
    for d in fam.draws:
        for k in ("rudder_scale", "actuator_tau", "speed", "current_speed"):
            lo, hi = RANGES[k]
            assert lo <= d[k] <= hi
        assert all(0.8 <= s <= 1.2 for s in d["coefficient_scales"].values())
        assert d["trim"]["residual"] < 1e-8
    small = get_family("remus-6dof-perturbed", 2, 3)
    assert [d["speed"] for d in small.draws] == [d["speed"] for d in fam.draws[:2]]
    other = get_family("remus-6dof-perturbed", 2, 4)
    assert other.draws[0]["speed"] != fam.draws[0]["speed"]
    assert fam.describe()["members"][0]["index"] == 0


def _nominal_draw() -> dict:
    return {"coefficient_scales": dict.fromkeys(INDEPENDENT, 1.0), "rudder_scale": 1.0,
            "speed": math.sqrt(PRESTERO["X_prop"] / -PRESTERO["X_uu"]), "actuator_tau": 0.1,
            "current_speed": 0.0, "current_direction": 0.0}


def test_nominal_member_is_the_library_plant():
    fam = get_family("remus-6dof-perturbed", 1, 0)
    draw = _nominal_draw()
    c = member_coefficients(draw)
    assert all(c[k] == pytest.approx(PRESTERO[k], rel=1e-12) for k in PRESTERO)
    state = six_dof_member_state(draw)
    lib = get_plant("6dof")
    rng = np.random.default_rng(0)
    for _ in range(5):
        x = np.array(lib.x0) + rng.normal(scale=0.05, size=13)
        d = rng.uniform(-0.2, 0.2)
        want = np.asarray(lib.rhs(x, d, 0.0)).ravel()
        got = np.asarray(fam.plant.rhs(np.r_[x, state[13:]], d, 0.0)).ravel()
        assert np.allclose(got[:13], want, rtol=1e-10, atol=1e-12)
        assert np.all(got[13:] == 0)  # the parameters never move
    assert np.allclose(state[:13], lib.x0, atol=1e-9)  # the same trim


def test_members_stay_passive():
    # the added-mass cross terms follow their sources: no member gains energy unforced
    for i in range(2):
        c = member_coefficients(draw_member(5, i, INDEPENDENT))
        coef = {k: c[k] for k in PRESTERO}
        assert energy_check("6dof", coef, n_samples=2000).passed


def test_current_moves_the_vehicle_not_its_heading():
    fam = get_family("remus-6dof-perturbed", 1, 0)
    plant = fam.plant
    x = fam.member_state(0)
    idx = {n: i for i, n in enumerate(plant.state_names)}
    still = x.copy()
    still[idx["p[current_n]"]] = still[idx["p[current_e]"]] = 0.0
    a = np.asarray(plant.rhs(x, 0.05, 0.0)).ravel()
    b = np.asarray(plant.rhs(still, 0.05, 0.0)).ravel()
    diff = np.flatnonzero(a != b)
    assert set(diff) <= {idx["x_n"], idx["y_e"]}  # only the position rates


def test_sway_yaw_family_has_an_actuator_and_no_current():
    fam = get_family("sway-yaw-perturbed", 3, 1)
    assert fam.plant.state_names[:4] == ("v", "r", "psi", "delta_act")
    assert all(d["current_speed"] == 0.0 for d in fam.draws)
    assert fam.plant.nominal_F.serialize() == get_plant("sway-yaw").nominal_F.serialize()
    with pytest.raises(ValueError, match="member"):
        fam.member_state(3)
