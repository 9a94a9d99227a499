"""The interval certificate of dissipation: proves Prestero's plants, refutes flipped drag."""

import numpy as np
import pytest
import sympy as sp

from srwnn.verification.plants.certificate import (
    certify_dissipation,
    power_function,
    split_power,
)


@pytest.mark.parametrize("plant", ["sway-yaw", "6dof"])
def test_prestero_plants_are_certified_dissipative(plant: str) -> None:
    cert = certify_dissipation(plant)
    assert cert.passed and cert.status == "certified" and cert.max_upper < 0


@pytest.mark.parametrize(
    ("plant", "flip"),
    [("6dof", {"Y_vv": 131.0}), ("6dof", {"K_pp": 0.13}), ("6dof", {"X_uu": 1.62}),
     ("6dof", {"M_qq": 188.0}), ("sway-yaw", {"N_rr": 94.0})],
)
def test_flipped_drag_gives_a_real_counterexample(plant: str, flip: dict) -> None:
    cert = certify_dissipation(plant, flip)
    assert not cert.passed and cert.status == "counterexample"
    assert float(power_function(plant, flip)(cert.counterexample)) >= 0


def test_power_is_positively_homogeneous_of_degree_three() -> None:
    # the certificate's reduction to the faces rests on this
    f = power_function("6dof")
    rng = np.random.default_rng(1)
    for _ in range(20):
        nu = rng.uniform(-1, 1, 6)
        nu[0] = abs(nu[0])
        assert float(f(2.5 * nu)) == pytest.approx(2.5**3 * float(f(nu)), rel=1e-12, abs=1e-12)


def test_split_keeps_the_sum_and_separates_velocities() -> None:
    u = sp.Symbol("u", nonnegative=True)
    a, b, c = sp.symbols("a b c", real=True)
    expr = -u**3 - a**2 * sp.Abs(a) + u * a * b - c**2 * sp.Abs(c)
    parts = split_power(expr, u)
    assert sp.simplify(sum(parts) - expr) == 0
    assert sorted(len(p.free_symbols) for p in parts) == [1, 3]


def test_budget_exhaustion_is_not_a_pass() -> None:
    cert = certify_dissipation("6dof", max_boxes=3)
    assert not cert.passed and cert.status == "exhausted"
