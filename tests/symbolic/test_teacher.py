"""The matched-case plant (the design's own network as Omega) against a hand-written NumPy
SRWNN (eqs. 6-8)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.controller import controller_graph
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.plants.matched import (
    matched_omega,
    matched_plant,
    taylor_remainder,
    teacher_weights,
)
from srwnn.symbolic.plants.remus_yaw import split_plant

DESIGN = paper_design()


def _numpy_wnn(x: np.ndarray, A: np.ndarray) -> float:
    """Eqs. (6)-(8) with zero memory, N_i = 2, N_w = 1, typed by hand."""
    a, m, d, w = A[0:2], A[2:4], A[4:6], A[8]
    z = (x - m) / d
    phi = -z * np.exp(-(z**2) / 2)
    return float(a @ x + w * np.prod(phi))


def test_teacher_output_matches_hand_written_network() -> None:
    A_star = teacher_weights(DESIGN, 7)
    for x in ([0.3, -0.2], [2.0, 1.1], [-1.0, 0.0]):
        got = float(ca.evalf(matched_omega(DESIGN, A_star, ca.DM(x), 0.0)))
        assert got == pytest.approx(_numpy_wnn(np.array(x), A_star), rel=1e-12)


def test_teacher_weights_are_the_networks_draw() -> None:
    np.testing.assert_array_equal(
        teacher_weights(DESIGN, 3), DESIGN.approximator.init(np.random.default_rng(3)))
    no_draw = DESIGN.replace(approximator=DESIGN.approximator.replace(init=None))
    with pytest.raises(ValueError, match="A_star"):
        teacher_weights(no_draw, 0)


def test_matched_plant_is_nominal_plus_teacher() -> None:
    A_star = teacher_weights(DESIGN, 3)
    plant = matched_plant(DESIGN, A_star)
    nominal = split_plant("linear").nominal
    x, delta = np.array([0.5, -0.4]), 0.2
    rhs = np.asarray(ca.evalf(plant.rhs(ca.DM(x), delta, 0.1))).ravel()
    expected = nominal.f_linear * x[1] + nominal.b * delta + _numpy_wnn(x, A_star)
    assert rhs[0] == pytest.approx(x[1])
    assert rhs[1] == pytest.approx(expected, rel=1e-12)
    assert plant.kind == "matched" and plant.n_states == 2
    # F_bar = F, B_bar = B: the known part is the design's own nominal model
    assert plant.nominal_F is DESIGN.plant.nominal_F and plant.nominal_B is DESIGN.plant.nominal_B


@pytest.mark.parametrize(("change", "match"),
                         [(lambda A: A[:5], "A_star"),
                          (lambda A: np.where(np.arange(9) == 0, np.nan, A), "A_star")])
def test_matched_plant_rejects_bad_weights(change, match: str) -> None:
    A = teacher_weights(DESIGN, 1)
    with pytest.raises(ValueError, match=match):
        matched_plant(DESIGN, change(A))


def test_taylor_remainder_is_second_order() -> None:
    """alpha of eq. (22) vanishes at A_hat = A* and shrinks like |A~|^2."""
    g = controller_graph(DESIGN)
    s = g.symbols
    A_star = teacher_weights(DESIGN, 5)
    omega = matched_omega(DESIGN, A_star, s.x, 0.0)
    alpha = ca.Function("alpha", [s.x, s.mem, s.A],
                        [taylor_remainder(omega, g.omega_hat, g.domega_dA, s.A,
                                          ca.DM(A_star))])
    x, mem = [0.4, -0.3], [0.0, 0.0]
    assert abs(float(alpha(x, mem, A_star))) < 1e-14
    direction = np.random.default_rng(0).normal(size=9)
    direction[6:8] = 0  # keep theta at 0, as the estimator starts
    errs = [abs(float(alpha(x, mem, A_star + eps * direction))) for eps in (1e-3, 5e-4)]
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.05)
