"""The plant library: sway-yaw and 6-DOF REMUS 100 as PlantModels (issue 10, item 1)."""

import dataclasses
import math

import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.design import Design
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.library import PLANTS, get_plant
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.remus6dof import (
    PSI_INDEX,
    R_INDEX,
    RUDDER_LIMIT,
    DepthLoop,
    mass_matrix,
    remus_6dof_plant,
)
from srwnn.symbolic.plants.remus_coefficients import PRESTERO, remus_coefficients
from srwnn.symbolic.plants.remus_yaw import remus_yaw_model
from srwnn.symbolic.plants.sway_yaw import linearisation, sway_yaw_plant
from srwnn.symbolic.scenarios.catalog import get_scenario


def _rate(plant: PlantModel, x, delta) -> np.ndarray:
    return np.asarray(plant.rhs(np.asarray(x, dtype=float), float(delta), 0.0)).reshape(-1)


def test_registry_names_the_three_plants() -> None:
    assert set(PLANTS) == {"remus-yaw", "sway-yaw", "6dof"}
    for name in PLANTS:
        plant = get_plant(name)
        assert isinstance(plant, PlantModel)
        assert plant.disturbance_gain() is not None
    with pytest.raises(ValueError, match="plant must be one of"):
        get_plant("titanic")


def test_sway_yaw_structure_and_sign_convention() -> None:
    plant = sway_yaw_plant()
    assert plant.n_states == 3 and plant.heading_index == (2, 1) and plant.wrap_heading
    assert plant.disturbance_input == (0.0, 1.0, 0.0)
    # a positive command raises the yaw rate (delta = -dr)
    assert _rate(plant, [0, 0, 0], 0.1)[1] > 0
    # the nominal model is the yaw-only linear model of the paper's plant
    yaw = remus_yaw_model(1.54)
    assert float(plant.nominal_B([0, 0])) == pytest.approx(yaw.b)
    assert float(plant.nominal_F([0, 0.2])) == pytest.approx(yaw.f_linear * 0.2)
    assert float(sway_yaw_plant(nominal="zero").nominal_F([0, 0.2])) == 0.0


def test_sway_yaw_matches_the_printed_equations() -> None:
    # oracle: the reference file's equations, solved by numpy at one state
    c = remus_coefficients()
    m, u = c["m"], 1.54
    v, r, dr = 0.1, -0.2, math.radians(5)
    Y = (c["Y_uv"] * u * v + (c["Y_ur"] - m) * u * r + c["Y_vv"] * v * abs(v)
         + c["Y_rr"] * r * abs(r) + c["Y_uudr"] * u * u * dr)
    N = (c["N_uv"] * u * v + c["N_ur"] * u * r + c["N_vv"] * v * abs(v) + c["N_rr"] * r * abs(r)
         + c["N_uudr"] * u * u * dr)
    M = [[m - c["Y_vdot"], -c["Y_rdot"]], [-c["N_vdot"], c["I_zz"] - c["N_rdot"]]]
    acc = np.linalg.solve(M, [Y, N])
    np.testing.assert_allclose(_rate(sway_yaw_plant(), [v, r, 0.3], -dr), [*acc, r], rtol=1e-12)


def test_sway_yaw_linearisation_reproduces_the_reference() -> None:
    A, B = linearisation(sway_yaw_plant())
    np.testing.assert_allclose(A[:2, :2], [[-0.8028, -0.6045], [-4.6230, -0.5098]], atol=5e-5)
    np.testing.assert_allclose(-B[:2], [0.2973, -1.6821], atol=5e-5)
    ev = np.sort(np.linalg.eigvals(A[:2, :2]).real)
    np.testing.assert_allclose(ev, [-2.334, 1.022], atol=5e-4)


def test_coefficient_overrides_are_validated() -> None:
    assert remus_coefficients({"Y_vv": -1310})["Y_vv"] == -1310.0
    assert remus_coefficients()["m"] == pytest.approx(30.48, abs=5e-3)
    with pytest.raises(ValueError, match="unknown coefficient 'N_foo'"):
        sway_yaw_plant(coefficients={"N_foo": 1.0})
    with pytest.raises(ValueError, match="N_rr"):
        remus_6dof_plant(coefficients={"N_rr": float("nan")})
    with pytest.raises(ValueError, match="u0"):
        sway_yaw_plant(u0=0.0)
    with pytest.raises(ValueError, match="nominal"):
        sway_yaw_plant(nominal="exact")
    with pytest.raises(ValueError, match="current"):
        remus_6dof_plant(current=(-1.0, 0.0))
    with pytest.raises(ValueError, match="current"):
        remus_6dof_plant(current="north")
    with pytest.raises(ValueError, match="depth_loop"):
        remus_6dof_plant(depth_loop={"k_z": 1.0})
    with pytest.raises(ValueError, match="depth_loop.k_q"):
        DepthLoop(k_q=math.inf)
    assert set(PRESTERO) <= set(remus_coefficients())


def test_6dof_mass_matrix_is_symmetric_positive_definite() -> None:
    M = mass_matrix(remus_coefficients())
    np.testing.assert_allclose(M, M.T, atol=0)
    assert np.all(np.linalg.eigvalsh(M) > 0)


def test_6dof_structure_trim_and_rudder_sign() -> None:
    plant = remus_6dof_plant()
    assert plant.n_states == 13 and plant.heading_index == (PSI_INDEX, R_INDEX)
    assert plant.wrap_heading
    x0 = np.array(plant.x0)
    # x0 is the straight, level trim: steady at its own rudder
    xdot = _rate(plant, x0, x0[12])
    np.testing.assert_allclose(xdot[[0, 1, 2, 3, 4, 5, 8, 9, 10, 12]], 0, atol=1e-9)
    assert 1.3 < x0[0] < 1.6 and abs(x0[10]) < math.radians(5)
    # a positive command drives the actuator up and, through it, raises the yaw rate
    x = x0.copy()
    x[12] = x0[12] + math.radians(5)
    assert _rate(plant, x0, 0.2)[12] > 0
    assert _rate(plant, x, x[12])[R_INDEX] > _rate(plant, x0, x0[12])[R_INDEX]


def test_6dof_actuator_saturates_the_command() -> None:
    plant = remus_6dof_plant()
    x = np.array(plant.x0)
    x[12] = 0.0
    big, limit = _rate(plant, x, 1.0)[12], _rate(plant, x, RUDDER_LIMIT)[12]
    assert big == pytest.approx(limit) == pytest.approx(RUDDER_LIMIT / 0.1)
    assert _rate(plant, x, -1.0)[12] == pytest.approx(-RUDDER_LIMIT / 0.1)


def test_6dof_current_adds_to_the_ground_velocity_only() -> None:
    still, moving = remus_6dof_plant(), remus_6dof_plant(current=(0.5, math.pi / 2))
    x = np.array(still.x0)
    d = _rate(moving, x, 0.0) - _rate(still, x, 0.0)
    expected = np.zeros(13)
    expected[7] = 0.5  # flowing east
    np.testing.assert_allclose(d, expected, atol=1e-12)


def test_6dof_depth_loop_keeps_level_and_can_be_switched_off() -> None:
    plant = remus_6dof_plant()
    x = np.array(plant.x0)
    x[10] += 0.1  # nose up: the loop pitches it down
    assert _rate(plant, x, x[12])[4] < _rate(remus_6dof_plant(
        depth_loop=DepthLoop(enabled=False)), x, x[12])[4]


def test_compass_heading_wraps_the_measurement() -> None:
    x = np.zeros(13)
    x[PSI_INDEX] = 3 * math.pi / 2
    assert float(remus_6dof_plant(compass=True).heading(x)[0]) == pytest.approx(-math.pi / 2)
    assert float(remus_6dof_plant().heading(x)[0]) == pytest.approx(3 * math.pi / 2)


def test_plants_are_pure_sx_for_the_c_export() -> None:
    for name in ("sway-yaw", "6dof"):
        rhs = get_plant(name).rhs
        x = ca.SX.sym("x", rhs.numel_in(0))
        assert isinstance(rhs(x, ca.SX.sym("d"), ca.SX.sym("t")), ca.SX)
        src = ca.CodeGenerator("p.c")
        src.add(rhs)  # raises for anything that cannot be generated


@pytest.mark.parametrize("name", ["sway-yaw", "6dof"])
def test_compiled_rollout_equals_casadi(name: str) -> None:
    from srwnn.numeric.simulate.run import simulate

    design = Design(params=ControllerParams(delta_max=RUDDER_LIMIT), plant=get_plant(name))
    scenario = dataclasses.replace(get_scenario("steps"), horizon=8.0)
    a = simulate(design, scenario, backend="casadi")
    b = simulate(design, scenario, backend="c")
    np.testing.assert_allclose(b.final_state, a.final_state, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(b.delta, a.delta, rtol=1e-10, atol=1e-12)


def _prestero_oracle(c: dict, nu: np.ndarray, eta: np.ndarray, dr: float, ds: float
                     ) -> np.ndarray:
    """The reference file's X..N, typed again from remus-prestero-6dof.md (the oracle)."""
    u, v, w, p, q, r = nu
    phi, th = eta[3], eta[4]
    m, W, B = c["m"], c["W"], c["B"]
    xg, yg, zg, xb, yb, zb = c["x_g"], c["y_g"], c["z_g"], c["x_b"], c["y_b"], c["z_b"]
    Ixx, Iyy, Izz = c["I_xx"], c["I_yy"], c["I_zz"]
    g = c.get
    X = (-(W - B) * np.sin(th) + g("X_uu") * u * abs(u) + (g("X_wq") - m) * w * q
         + (g("X_qq") + m * xg) * q * q + (g("X_vr") + m) * v * r + (g("X_rr") + m * xg) * r * r
         - m * yg * p * q - m * zg * p * r + g("X_prop"))
    Y = ((W - B) * np.cos(th) * np.sin(phi) + g("Y_vv") * v * abs(v) + g("Y_rr") * r * abs(r)
         + g("Y_uv") * u * v + (g("Y_wp") + m) * w * p + (g("Y_ur") - m) * u * r
         - m * zg * q * r + (g("Y_pq") - m * xg) * p * q + g("Y_uudr") * u * u * dr)
    Z = ((W - B) * np.cos(th) * np.cos(phi) + g("Z_ww") * w * abs(w) + g("Z_qq") * q * abs(q)
         + g("Z_uw") * u * w + (g("Z_uq") + m) * u * q + (g("Z_vp") - m) * v * p
         + m * zg * (p * p + q * q) + (g("Z_rp") - m * xg) * r * p + g("Z_uuds") * u * u * ds)
    K = (-(yg * W - yb * B) * np.cos(th) * np.cos(phi)
         - (zg * W - zb * B) * np.cos(th) * np.sin(phi) + g("K_pp") * p * abs(p)
         - (Izz - Iyy) * q * r - m * zg * w * p + m * zg * u * r + g("K_prop"))
    M = (-(zg * W - zb * B) * np.sin(th) - (xg * W - xb * B) * np.cos(th) * np.cos(phi)
         + g("M_ww") * w * abs(w) + g("M_qq") * q * abs(q) + (g("M_rp") - (Ixx - Izz)) * r * p
         + m * zg * v * r - m * zg * w * q + (g("M_uq") - m * xg) * u * q + g("M_uw") * u * w
         + (g("M_vp") + m * xg) * v * p + g("M_uuds") * u * u * ds)
    N = (-(xg * W - xb * B) * np.cos(th) * np.sin(phi) - (yg * W - yb * B) * np.sin(th)
         + g("N_vv") * v * abs(v) + g("N_rr") * r * abs(r) + g("N_uv") * u * v
         + (g("N_pq") - (Iyy - Ixx)) * p * q + (g("N_wp") - m * xg) * w * p
         + (g("N_ur") + m * xg) * u * r + g("N_uudr") * u * u * dr)
    return np.array([X, Y, Z, K, M, N])


def test_6dof_matches_the_printed_equations_and_kinematics() -> None:
    c = remus_coefficients()
    plant = remus_6dof_plant(depth_loop=DepthLoop(enabled=False))
    rng = np.random.default_rng(3)
    for _ in range(5):
        x = rng.uniform(-0.5, 0.5, 13)
        x[0] = 1.5
        nu, eta = x[:6], x[6:12]
        xdot = _rate(plant, x, x[12])
        Ma = mass_matrix(c)
        np.testing.assert_allclose(Ma @ xdot[:6], _prestero_oracle(c, nu, eta, -x[12], 0.0),
                                   rtol=1e-10, atol=1e-10)
        # Fossen (2021) eqs. (2.18), (2.29): R = Rz Ry Rx and the Euler-angle rates
        f, t, s = eta[3], eta[4], eta[5]
        Rz = np.array([[np.cos(s), -np.sin(s), 0], [np.sin(s), np.cos(s), 0], [0, 0, 1]])
        Ry = np.array([[np.cos(t), 0, np.sin(t)], [0, 1, 0], [-np.sin(t), 0, np.cos(t)]])
        Rx = np.array([[1, 0, 0], [0, np.cos(f), -np.sin(f)], [0, np.sin(f), np.cos(f)]])
        np.testing.assert_allclose(xdot[6:9], Rz @ Ry @ Rx @ nu[:3], rtol=1e-12, atol=1e-14)
        T = np.array([[1, np.sin(f) * np.tan(t), np.cos(f) * np.tan(t)],
                      [0, np.cos(f), -np.sin(f)],
                      [0, np.sin(f) / np.cos(t), np.cos(f) / np.cos(t)]])
        np.testing.assert_allclose(xdot[9:12], T @ nu[3:], rtol=1e-12, atol=1e-14)
