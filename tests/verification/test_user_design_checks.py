"""run_checks on a user's design (examples/your_own_design.py): what applies, and that a
wrong user gradient fails."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
from _user_design import load  # noqa: E402

from srwnn.verification.checks import all_passed, run_checks  # noqa: E402


@pytest.fixture(scope="module")
def example():
    return load()


def test_the_users_design_passes_and_lists_what_does_not_apply(example) -> None:
    out = run_checks(example.user_design(), quick=True)
    assert all_passed(out), [(r.name, r.detail) for r in out if not r.passed]
    names = " | ".join(r.name for r in out)
    assert "network's own dy_dA" in names and "finite differences of its y" in names
    assert "sampled update" in names and "region certificate" in names
    assert "sympy SRWNN" not in names  # the SRWNN's oracles do not apply here
    # the matched case on the user's own network: its nominal model plus the RBF with A*
    for case in ("(case a)", "(case b)", "(case c)"):
        assert case in names, case
    skipped = dict(out.skipped)
    assert any("sympy" in n for n in skipped)
    assert all(reason for reason in skipped.values())


def test_the_users_trajectory_checks_fail_on_a_flipped_law(example) -> None:
    """The user's design runs the trajectory checks through the paper's code path: its own
    matched plant (its nominal model plus its network with A*)."""
    from srwnn.verification.trajectory.lyapunov import (
        check_continuous_decrease,
        flipped_adaptation_graph,
    )
    from srwnn.verification.trajectory.sampled import check_sampling_remainder

    design = example.user_design()
    ok = check_continuous_decrease(design, horizon=5.0)
    assert ok.passed, ok.detail
    a = check_continuous_decrease(design, horizon=5.0, controller=flipped_adaptation_graph)
    c = check_sampling_remainder(design, controller=flipped_adaptation_graph)
    assert not a.passed and a.figure > a.data["allowed"]
    assert not c.passed and c.figure < c.data["min_ratio"]


def test_a_negated_user_gradient_fails_the_checks(example) -> None:
    out = run_checks(example.user_design(negate_gradient=True), quick=True)
    assert not all_passed(out)
    failed = {r.name: r for r in out if not r.passed}
    own = [r for n, r in failed.items() if "network's own dy_dA" in n]
    assert len(own) == 2
    n_A = example.CENTRES.size
    assert all(r.figure == n_A for r in own)  # every A_tilde coefficient left
    assert all(f"{n_A}/{n_A} A_tilde terms left" in r.detail and "A[0]" in r.detail
               for r in own)
    assert any(n.startswith("derived laws") for n in failed)
    assert any("finite differences of its y" in n for n in failed)
    # the controller that runs uses CasADi's own Jacobian: its proofs still hold
    assert not any(n.startswith("A_tilde cancellation (") for n in failed)


def test_designs_strategy_keeps_the_users_plant_and_network(example) -> None:
    import numpy as np
    from hypothesis import given, settings

    from srwnn.symbolic.controller import controller_rates_function
    from srwnn.verification.trajectory.strategies import designs

    base = example.user_design()

    @settings(max_examples=10, deadline=None)
    @given(designs(base, beta=None))
    def prop(design) -> None:
        assert design.plant is base.plant and design.approximator is base.approximator
        f = controller_rates_function(design)
        x, ref = np.array([0.1, 0.05]), np.array([0.0, 0.1, 0.0])
        A = np.linspace(-0.1, 0.1, design.approximator.n_A)
        out = dict(zip(f.name_out(), f(x, ref, A, np.zeros(0), np.zeros(3)), strict=True))
        p = design.params
        E2 = x[1] + p.k1 * (x[0] - ref[0]) - ref[1]
        phi = np.asarray(design.approximator.function(x[1], np.zeros(0), A)[2]).ravel()
        np.testing.assert_allclose(np.asarray(out["A_dot"]).ravel(), p.lambda1 * E2 * phi,
                                   rtol=1e-12, atol=1e-15)

    prop()
