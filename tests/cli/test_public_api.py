import importlib

import srwnn


def test_every_public_name_resolves():
    for name in srwnn.__all__:
        assert getattr(srwnn, name) is not None, name


def test_lazy_names_are_the_subpackage_objects():
    for name, module in srwnn._LAZY.items():
        assert getattr(srwnn, name) is getattr(importlib.import_module(module), name)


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
        files = list(folder.glob("*.py"))
        assert files, folder
        for path in files:
            for mod in imported_modules(path):
                assert mod != "srwnn" and not mod.startswith(("srwnn.cli", "srwnn.commands",
                                                              "srwnn.report")), (path, mod)
                assert not mod.startswith(banned), (path, mod)
