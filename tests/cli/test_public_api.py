import importlib

import srwnn


def test_every_public_name_resolves():
    for name in srwnn.__all__:
        assert getattr(srwnn, name) is not None, name


def test_lazy_names_are_the_subpackage_objects():
    for name, module in srwnn._LAZY.items():
        assert getattr(srwnn, name) is getattr(importlib.import_module(module), name)
    for name, module in srwnn._FORWARDED.items():  # forwarders name the real function
        assert getattr(srwnn, name).__srwnn_target__ == f"{module}:{name}"
        assert callable(getattr(importlib.import_module(module), name))


def test_dir_is_the_public_api():
    assert dir(srwnn) == sorted(srwnn.__all__)
    assert not [n for n in dir(srwnn) if n.startswith("_") and n != "__version__"]
    for name in ("Design", "PlantModel", "Approximator", "paper_design", "as_design",
                 "remus_yaw_plant", "get_plant", "state_layout", "simulate",
                 "derive_adaptation_laws", "run_checks", "generate_c_package"):
        assert name in srwnn.__all__, name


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
    for sub, banned in forbidden.items():
        folder = here.parent / sub if (here.parent / sub).is_dir() else here / sub
        files = list(folder.rglob("*.py"))
        assert files, folder
        for path in files:
            for mod in imported_modules(path):
                assert mod != "srwnn" and not mod.startswith(
                    ("srwnn.cli", "srwnn.commands", "srwnn.reproduction.report")), (path, mod)
                assert not mod.startswith(banned), (path, mod)


def test_the_design_contract_through_the_front_door(tmp_path, monkeypatch):
    """The calls an outside check makes, each with a Design (not the paper's params)."""
    import numpy as np

    monkeypatch.setenv("SRWNN_CACHE_DIR", str(tmp_path / "cache"))
    design = srwnn.Design(params=srwnn.ControllerParams(k1=0.8, n_wavelets=2),
                          plant=srwnn.remus_yaw_plant("exact"), name="contract")
    scenario = srwnn.paper_scenario(True)
    A0 = design.network.init(np.random.default_rng(5))
    vm = srwnn.simulate(design, scenario, A0=A0)
    c = srwnn.simulate(design, scenario, A0=A0, backend="c")
    assert vm.A0.tolist() == A0.tolist() and vm.seed is None
    np.testing.assert_allclose(c.E1, vm.E1, rtol=1e-9, atol=1e-12)
    laws = srwnn.derive_adaptation_laws(design)
    assert laws is not None
    pkg = srwnn.generate_c_package(design, tmp_path / "c")
    assert pkg.sizes["N_A"] == design.network.n_A == 16
    assert srwnn.state_layout(design).n_A == 16


def test_run_checks_takes_a_design():
    results = srwnn.run_checks(srwnn.paper_design(), quick=True, trajectory=False)
    assert results and all(hasattr(r, "passed") for r in results)
    assert all(r.passed for r in results)
