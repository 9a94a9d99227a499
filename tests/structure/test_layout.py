"""The house's structure (issue 15 item 6): no import cycles, no private names across modules,
modules of a readable size, one-way dependencies between the subpackages.

Imports inside functions count: an import cycle held apart only by a function-level import is
still a cycle.
"""

from __future__ import annotations

import ast
from pathlib import Path

#: The checkout: the tests read the source folders, not an installed copy (CI installs the
#: package non-editable, where ``symbolic/`` sits inside ``srwnn/``).
ROOT = Path(__file__).resolve().parents[2]
PACKAGES = {"srwnn": "srwnn", "symbolic": "srwnn.symbolic", "numeric": "srwnn.numeric",
            "verification": "srwnn.verification"}

#: Modules allowed past the size signal, each with the reason its docstring gives.
LONG_MODULES_OK_LINES = 450


def _modules() -> dict[str, Path]:
    out = {}
    for folder, pkg in PACKAGES.items():
        for path in sorted((ROOT / folder).rglob("*.py")):
            rel = path.relative_to(ROOT / folder).with_suffix("")
            parts = [p for p in rel.parts if p != "__init__"]
            out[".".join([pkg, *parts])] = path
    return out


MODULES = _modules()


def _imports(path: Path) -> list[tuple[str, list[str], bool]]:
    """``(module, names, inside_function)`` of every srwnn import in ``path``."""
    tree = ast.parse(path.read_text())
    inner: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            inner.update(id(n) for n in ast.walk(node) if n is not node)
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("srwnn"):
            out.append((node.module, [a.name for a in node.names], id(node) in inner))
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("srwnn"):
                    out.append((a.name, [], id(node) in inner))
    return out


def _edges() -> dict[str, set[str]]:
    edges: dict[str, set[str]] = {m: set() for m in MODULES}
    for mod, path in MODULES.items():
        for target, names, _ in _imports(path):
            for name in names or [None]:
                sub = f"{target}.{name}" if name else None
                edges[mod].add(sub if sub in MODULES else target)
    return edges


def _cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in MODULES:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in MODULES:
        if v not in index:
            visit(v)
    return found


def test_no_import_cycles_function_level_imports_counted():
    edges = _edges()
    # a package's own __init__ importing its submodules is not a cycle of concepts
    for mod in MODULES:
        edges[mod] = {t for t in edges[mod] if not (mod.startswith(t + ".")
                                                   and MODULES[t].name == "__init__.py")}
    assert _cycles(edges) == []


def test_no_private_name_imported_from_another_module():
    bad = []
    for mod, path in MODULES.items():
        for target, names, _ in _imports(path):
            bad += [f"{mod} imports {target}.{n}" for n in names
                    if n.startswith("_") and n != "__version__"]
    assert bad == []


def test_modules_stay_readable():
    long = []
    for mod, path in MODULES.items():
        lines = path.read_text().count("\n")
        if lines > 400:
            doc = ast.get_docstring(ast.parse(path.read_text())) or ""
            if lines > LONG_MODULES_OK_LINES or "long because" not in doc.lower():
                long.append(f"{mod}: {lines} lines")
    assert long == []


def test_subpackages_import_only_downwards():
    order = {"srwnn.symbolic": 0, "srwnn.numeric": 1, "srwnn.verification": 2}
    bad = []
    for mod, path in MODULES.items():
        here = next((p for p in order if mod == p or mod.startswith(p + ".")), None)
        if here is None:
            continue  # the front door may import anything below it
        for target, _, _ in _imports(path):
            there = next((p for p in order if target == p or target.startswith(p + ".")), None)
            if there is None or order[there] > order[here]:
                bad.append(f"{mod} imports {target}")
    assert bad == []
