"""The design's own graphs must be finite on its operating box (issue 15 item 8: a plant with
``r sqrt(-1 - psi^2)`` passed ``srwnn verify --quick`` 20/20)."""

from __future__ import annotations

import json

import casadi as ca
import pytest

from srwnn.cli import main
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.plants.library import get_plant
from srwnn.symbolic.plants.model import PlantModel
from srwnn.verification.checks import run_checks
from srwnn.verification.oracles.finite_graphs import finite_graphs_check

NAN_PLANT = '''
import casadi as ca
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.plants.model import PlantModel


def nan_design() -> Design:
    x, delta, t = ca.SX.sym("x", 2), ca.SX.sym("delta"), ca.SX.sym("t")
    psi, r = x[0], x[1]
    r_dot = -r + delta + r * ca.sqrt(-1 - psi**2)  # NaN for every real psi
    rhs = ca.Function("rhs", [x, delta, t], [ca.vertcat(r, r_dot)])
    y = ca.SX.sym("y", 2)
    plant = PlantModel(rhs=rhs, heading=ca.Function("heading", [x], [x]),
                       nominal_F=ca.Function("F", [y], [-y[1]]),
                       nominal_B=ca.Function("B", [y], [ca.SX(1.0)]), x0=(0.0, 0.0),
                       heading_index=(0, 1), name="nan plant")
    return paper_design().replace(plant=plant, name="nan plant")
'''


def _nan_design() -> Design:
    scope: dict[str, object] = {}
    exec(NAN_PLANT, scope)  # noqa: S102 - the very module the CLI test loads
    return scope["nan_design"]()


@pytest.mark.parametrize("plant", ["remus-yaw", "sway-yaw", "6dof"])
def test_the_library_designs_are_finite(plant: str) -> None:
    r = finite_graphs_check(paper_design().replace(plant=get_plant(plant)), quick=True)
    assert r.passed and r.figure == 0, r.detail


def test_a_nan_plant_fails_and_is_named() -> None:
    r = finite_graphs_check(_nan_design(), quick=True)
    assert not r.passed and r.data["first"]["graph"] == "plant rhs", r.detail
    assert "nan" in r.detail


def test_a_nan_nominal_model_fails_too() -> None:
    d = paper_design()
    y = ca.SX.sym("y", 2)
    bad_F = ca.Function("F", [y], [ca.log(y[0] - 10)])  # NaN on the whole box
    plant = d.plant.replace(nominal_F=bad_F)
    assert isinstance(plant, PlantModel)
    r = finite_graphs_check(d.replace(plant=plant), quick=True)
    assert not r.passed and "nominal F_bar" in r.data["non_finite"], r.detail


def test_verify_quick_exits_1_on_the_nan_plant(tmp_path, capsys: pytest.CaptureFixture[str]
                                               ) -> None:
    (tmp_path / "nan_plant.py").write_text(NAN_PLANT)
    (tmp_path / "nan.toml").write_text('design = "nan_plant:nan_design"\n')
    assert main(["verify", "--quick", "--json", "--design", str(tmp_path / "nan.toml")]) == 1
    obj = json.loads(capsys.readouterr().out)
    failed = [c["name"] for c in obj["checks"] if not c["passed"]]
    assert "the design's graphs are finite on its operating box" in failed, failed


def test_every_check_of_the_nan_design_that_has_a_figure_is_finite_or_failed() -> None:
    """A non-finite figure is never a pass (CheckResult)."""
    for r in run_checks(_nan_design(), quick=True, trajectory=False):
        if r.figure is not None and r.figure != r.figure:
            assert not r.passed, r.name


# ---- every law's graphs (the unified law object: law states, measured extras, order n) --

def _with_input_map(name: str) -> Design:
    from srwnn.symbolic.networks.inputs import with_input_map

    return with_input_map(paper_design().replace(plant=get_plant("sway-yaw")), name)


@pytest.mark.parametrize("build", [
    lambda: paper_design().replace(law="command-filtered"),  # five controller states
    lambda: paper_design().replace(law="integral"),  # the integral state
    lambda: _with_input_map("r-delta_prev"),  # the kept previous command
    lambda: _with_input_map("v-r"),  # a measured extra (the sway velocity)
], ids=["command-filtered", "integral", "r-delta_prev", "v-r"])
def test_designs_with_controller_states_or_extras_are_checked(build) -> None:
    """These raised (the box fed [psi, r] and no aux), which failed verify and every tune."""
    design = build()
    r = finite_graphs_check(design, quick=True)
    assert r.passed and "controller sample" in r.data["graphs"], r.detail
    [res] = [c for c in run_checks(design, quick=True, trajectory=False,
                                   checks=[_registry_entry()])]
    assert res.passed, res.detail


def _registry_entry():
    from srwnn.verification.checks import registry

    [entry] = [c for c in registry() if c.name == "the design's graphs are finite"]
    return entry


def _chain_design(f3):
    import srwnn
    from srwnn.symbolic.networks.approximator import srwnn_approximator

    f = [lambda x: -0.5 * ca.sin(x[0]), lambda x: 0.0, f3]
    g = [lambda x: 1.0, lambda x: 1.0, lambda x: 2.0]
    nominal = [f[0], f[1], lambda x: -x[2]]
    plant = srwnn.StrictFeedbackPlant(f, g, nominal_f=nominal, x0=[0.4, 0.0, 0.0], u_max=1.5)
    return srwnn.backstepping_design(plant, [2.0, 2.0, 2.0],
                                     {3: srwnn_approximator(1, n_inputs=3)})


def test_a_strict_feedback_design_is_checked_and_its_nan_plant_fails() -> None:
    """The check was scoped to the heading law: a strict-feedback plant with a NaN f_3 passed
    verify --quick 22/22."""
    good = _chain_design(lambda x: -x[2] + 0.8 * x[0] * x[1])
    r = finite_graphs_check(good, quick=True)
    assert r.passed and "plant f" in r.data["graphs"], r.detail
    bad = _chain_design(lambda x: -x[2] + x[0] * ca.sqrt(-1 - x[1] ** 2))
    r = finite_graphs_check(bad, quick=True)
    assert not r.passed and r.data["first"]["graph"] == "plant rhs", r.detail
    assert _registry_entry().scope.reason(bad) == ""
