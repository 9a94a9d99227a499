"""The front door: every public name, the public edge (a Design once, at the edge), the
checked controller step, and the lazy imports."""

import importlib
import inspect
import math

import casadi as ca
import numpy as np
import pytest

import srwnn
from srwnn import public


def test_every_public_name_resolves():
    for name in srwnn.__all__:
        assert getattr(srwnn, name) is not None, name


def test_lazy_names_are_the_subpackage_objects():
    for name, module in srwnn._LAZY.items():
        assert getattr(srwnn, name) is getattr(importlib.import_module(module), name)


def test_each_edge_function_calls_a_function_that_takes_a_design():
    for name, module in public.TARGETS.items():
        assert getattr(srwnn, name) is getattr(public, name), name
        target = getattr(importlib.import_module(module), name)
        params = list(inspect.signature(target).parameters)
        first = "plant" if name == "plant_report" else "design"
        assert first in params[:2], (name, params)  # reproduce(out, design, ...)


def test_dir_is_the_public_api():
    assert dir(srwnn) == sorted(srwnn.__all__)
    assert not [n for n in dir(srwnn) if n.startswith("_") and n != "__version__"]
    for name in ("Design", "PlantModel", "Approximator", "paper_design", "as_design",
                 "remus_yaw_plant", "get_plant", "state_layout", "simulate",
                 "derive_adaptation_laws", "run_checks", "generate_c_package",
                 "matched_plant", "srwnn_approximator", "MODIFICATIONS", "as_modification",
                 "sampled_loop_nlsys", "CheckedStep"):
        assert name in srwnn.__all__, name
    for gone in ("closed_loop_nlsys", "teacher_plant", "TeacherPlant", "initial_weights"):
        assert gone not in srwnn.__all__ and not hasattr(srwnn, gone), gone


def test_the_edge_reads_params_or_nothing_as_the_paper_design():
    paper = srwnn.paper_design()
    for given in (None, srwnn.ControllerParams(), paper):
        assert srwnn.state_layout(given).n_A == 9
        f = srwnn.vdot3_function(given)
        assert f.name_out() == ["v3", "vdot3"]
    k = srwnn.ControllerParams(k1=0.9)
    assert srwnn.controller_step_function(k).design.params.k1 == 0.9
    with pytest.raises(ValueError, match="design"):
        srwnn.simulate("paper")
    with pytest.raises(ValueError, match="design"):  # the old argument order, refused
        srwnn.generate_c_package("out", srwnn.paper_design())


def test_derive_adaptation_laws_folds_an_approximator_in_at_the_edge():
    """``derive_adaptation_laws(params, approximator=rbf)`` (the example's spelling)."""
    x, mem, A = ca.SX.sym("x", 2), ca.SX.sym("mem", 0), ca.SX.sym("A", 2)
    y = A[0] * ca.exp(-(x[0] ** 2)) + A[1] * x[1]
    rbf = ca.Function("rbf", [x, mem, A], [y, mem, ca.jacobian(y, A).T])
    laws = srwnn.derive_adaptation_laws(srwnn.ControllerParams(), approximator=rbf)
    assert laws.A_hat_dot.numel() == 2
    same = srwnn.derive_adaptation_laws(srwnn.paper_design().replace(approximator=rbf))
    args = [np.array([0.3, 0.1]), np.array([0.0, 0.2, 0.0]), np.array([0.5, -0.2]),
            np.zeros(0), np.zeros(3)]
    np.testing.assert_array_equal(np.asarray(laws.function()(*args)[0]),
                                  np.asarray(same.function()(*args)[0]))


def _inputs(design):
    net = design.approximator
    A = net.init(np.random.default_rng(0))
    return {"x": np.array([2.0, 0.1]), "ref": np.array([2.0, 0.7, -0.18]), "A": A,
            "mem": np.zeros(net.n_mem), "theta_u": np.array([0.1, 0.0, 0.05])}


def test_the_public_step_is_checked():
    """Issue 15 item 5: a non-finite input raises ValueError naming it; ``.function`` is the
    raw (unchecked) CasADi Function."""
    design = srwnn.paper_design()
    step = srwnn.controller_step_function(design)
    assert isinstance(step, srwnn.CheckedStep) and isinstance(step.function, ca.Function)
    args = _inputs(design)
    out = step(*args.values())
    raw = step.function(*args.values())
    assert len(out) == 4 and isinstance(out[0], float)
    for a, b in zip(out, raw, strict=True):
        np.testing.assert_array_equal(np.ravel(a), np.asarray(b).ravel())
    for name in args:
        for bad in (math.nan, math.inf, -math.inf):
            broken = dict(args)
            broken[name] = np.array(args[name], dtype=float)
            broken[name][0] = bad
            with pytest.raises(ValueError, match=rf"^{name} must be finite"):
                step(*broken.values())
    with pytest.raises(ValueError, match="x must have 2 entries"):
        step(np.array([2.0]), *list(args.values())[1:])
    # the raw graph is unchecked, as documented: a NaN heading is a finite rudder command
    nan_x = dict(args, x=np.array([math.nan, 0.0]))
    assert math.isfinite(float(step.function(*nan_x.values())[0]))


def test_the_public_step_of_the_recurrent_mode_carries_the_sensitivity():
    design = srwnn.paper_design(gradient="recurrent")
    step = srwnn.controller_step_function(design)
    args = _inputs(design)
    net = design.approximator
    out = step(*args.values(), np.zeros((net.n_mem, net.n_A)))
    assert len(out) == 5 and out[4].shape == (net.n_mem, net.n_A)
    with pytest.raises(ValueError, match="dmem_dA"):
        step(*args.values())
    with pytest.raises(ValueError, match="dmem_dA must be finite"):
        step(*args.values(), np.full((net.n_mem, net.n_A), math.nan))


def test_star_import_loads_no_heavy_library(tmp_path):
    import subprocess
    import sys

    code = ("import sys\nfrom srwnn import *\n"
            "print([m for m in ('sympy', 'flint', 'matplotlib', 'control') if m in sys.modules])")
    # outside the checkout: there ``python -c`` would find the front-door folder srwnn/
    # before the installed package (whose subpackages live in other folders)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=tmp_path).stdout.strip()
    assert out == "[]"


def imported_modules(path):
    import ast

    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            yield node.module
        elif isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)


def test_subpackages_import_only_downwards():
    # The arrows run verification -> numeric -> symbolic; nothing imports the front door.
    import pathlib

    here = pathlib.Path(srwnn.__file__).resolve().parent
    forbidden = {
        "symbolic": ("srwnn.numeric", "srwnn.verification"),
        "numeric": ("srwnn.verification",),
        "verification": (),
    }
    subpackages = ("symbolic", "numeric", "verification")

    def front(mod: str) -> bool:  # the front door: srwnn itself and its own modules
        return mod == "srwnn" or (mod.startswith("srwnn.")
                                  and mod.split(".")[1] not in subpackages)

    for sub, banned in forbidden.items():
        folder = here.parent / sub if (here.parent / sub).is_dir() else here / sub
        files = list(folder.rglob("*.py"))
        assert files, folder
        for path in files:
            for mod in imported_modules(path):
                assert not front(mod), (path, mod)
                assert not mod.startswith(banned), (path, mod)


def test_the_design_contract_through_the_front_door(tmp_path, monkeypatch):
    """The calls an outside check makes, each with a Design (not the paper's params)."""
    monkeypatch.setenv("SRWNN_CACHE_DIR", str(tmp_path / "cache"))
    design = srwnn.paper_design("exact", n_wavelets=2, k1=0.8).replace(name="contract")
    scenario = srwnn.paper_scenario(True)
    A0 = design.approximator.init(np.random.default_rng(5))
    vm = srwnn.simulate(design, scenario, A0=A0)
    c = srwnn.simulate(design, scenario, A0=A0, backend="c")
    assert vm.A0.tolist() == A0.tolist() and vm.seed is None
    np.testing.assert_allclose(c.E1, vm.E1, rtol=1e-9, atol=1e-12)
    laws = srwnn.derive_adaptation_laws(design)
    assert laws is not None
    pkg = srwnn.generate_c_package(design, tmp_path / "c")
    assert pkg.sizes["N_A"] == design.approximator.n_A == 16
    assert srwnn.state_layout(design).n_A == 16


def test_run_checks_takes_a_design():
    results = srwnn.run_checks(srwnn.paper_design(), quick=True, trajectory=False)
    assert results and all(hasattr(r, "passed") for r in results)
    assert all(r.passed for r in results)
