"""The matched-case teacher plant against a hand-written NumPy SRWNN (eqs. 6-8)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from srwnn.numeric.initial import initial_weights
from srwnn.symbolic.controller import controller_graph, controller_layout
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.matched import TeacherPlant, taylor_remainder, teacher_plant
from srwnn.symbolic.plants.remus_yaw import split_plant

PARAMS = ControllerParams()
LAYOUT = controller_layout(PARAMS)


def _numpy_wnn(x: np.ndarray, A: np.ndarray) -> float:
    """Eqs. (6)-(8) with zero memory, N_i = 2, N_w = 1, typed by hand."""
    a, m, d, w = A[0:2], A[2:4], A[4:6], A[8]
    z = (x - m) / d
    phi = -z * np.exp(-(z**2) / 2)
    return float(a @ x + w * np.prod(phi))


def test_teacher_output_matches_hand_written_network() -> None:
    A_star = initial_weights(LAYOUT, 7)
    plant = teacher_plant(PARAMS, A_star)
    for x in ([0.3, -0.2], [2.0, 1.1], [-1.0, 0.0]):
        got = float(ca.evalf(plant.omega(ca.DM(x))))
        assert got == pytest.approx(_numpy_wnn(np.array(x), A_star), rel=1e-12)


def test_teacher_plant_is_nominal_plus_teacher() -> None:
    A_star = initial_weights(LAYOUT, 3)
    plant = teacher_plant(PARAMS, A_star)
    nominal = split_plant("linear").nominal
    x, delta = np.array([0.5, -0.4]), 0.2
    rhs = np.asarray(ca.evalf(plant.rhs(ca.DM(x), delta, 0.1))).ravel()
    expected = nominal.f_linear * x[1] + nominal.b * delta + _numpy_wnn(x, A_star) + 0.1
    assert rhs[0] == pytest.approx(x[1])
    assert rhs[1] == pytest.approx(expected, rel=1e-12)
    assert plant.actual == plant.nominal  # F_bar = F, B_bar = B


@pytest.mark.parametrize(
    ("change", "match"),
    [(lambda A: A[:5], "A_star"), (lambda A: np.where(np.arange(9) == 6, 0.3, A), "theta"),
     (lambda A: np.where(np.arange(9) == 4, 0.0, A), "d"),
     (lambda A: np.where(np.arange(9) == 0, np.nan, A), "A_star")],
)
def test_teacher_rejects_bad_weights(change, match: str) -> None:
    A = initial_weights(LAYOUT, 1)
    with pytest.raises(ValueError, match=match):
        TeacherPlant(split_plant().nominal, tuple(change(A)), LAYOUT)


def test_taylor_remainder_is_second_order() -> None:
    """alpha of eq. (22) vanishes at A_hat = A* and shrinks like |A~|^2."""
    g = controller_graph(PARAMS)
    s = g.symbols
    A_star = initial_weights(LAYOUT, 5)
    plant = teacher_plant(PARAMS, A_star)
    alpha = ca.Function("alpha", [s.x, s.mem, s.A],
                        [taylor_remainder(plant.omega(s.x), g.omega_hat, g.domega_dA, s.A,
                                          ca.DM(A_star))])
    x, mem = [0.4, -0.3], [0.0, 0.0]
    assert abs(float(alpha(x, mem, A_star))) < 1e-14
    direction = np.random.default_rng(0).normal(size=9)
    direction[6:8] = 0  # keep theta at 0, as the estimator starts
    errs = [abs(float(alpha(x, mem, A_star + eps * direction))) for eps in (1e-3, 5e-4)]
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.05)
