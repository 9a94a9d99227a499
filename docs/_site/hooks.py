"""MkDocs hooks of the srwnn site: pages generated from the code at build time.

* ``reference/api.md``: one mkdocstrings entry per name of ``srwnn.__all__`` (the public
  API), pointing at the module that defines it, so the reference follows ``__all__``;
* ``reference/cli.md``: ``srwnn --help`` and every subcommand's ``--help``;
* ``examples.md``: each ``examples/*.py`` with its docstring and how to run it (script or
  paired notebook).

Nothing is written into ``docs/``: the pages exist only in the build. External links are
not fetched (no network in CI); :func:`on_page_content` refuses a plain ``http://`` link and
counts the ``https://`` ones, which the build log reports.
"""

from __future__ import annotations

import ast
import logging
import re
import shutil
from pathlib import Path

from mkdocs.structure.files import File, Files

LOG = logging.getLogger("mkdocs.plugins.srwnn")
ROOT = Path(__file__).resolve().parents[2]
_EXTERNAL: set[str] = set()


def _target(name: str, obj: object) -> str | None:
    """The dotted path mkdocstrings documents for public name ``name`` (None: data)."""
    forwarded = getattr(obj, "__srwnn_target__", None)
    if forwarded:  # srwnn forwards some names to modules it does not import eagerly
        module, attr = forwarded.split(":")
        return f"{module}.{attr}"
    # classes, functions and wrapped functions (functools.lru_cache keeps the name)
    if callable(obj) and hasattr(obj, "__qualname__") and hasattr(obj, "__module__"):
        return f"{obj.__module__}.{obj.__qualname__}"
    return None


def api_page() -> str:
    """``reference/api.md``: the public API grouped by defining module."""
    import srwnn

    groups: dict[str, list[tuple[str, str]]] = {}
    data = []
    for name in sorted(srwnn.__all__):
        obj = getattr(srwnn, name)
        target = _target(name, obj)
        if target is None:
            data.append(name)
            continue
        groups.setdefault(target.rsplit(".", 1)[0], []).append((name, target))
    lines = ["# API reference", "",
             "Every name of `srwnn.__all__` (the public API: `from srwnn import *`), from the "
             "docstrings of the module that defines it. Generated at build time by "
             "`docs/_site/hooks.py`.", ""]
    if data:
        lines += ["Data: " + ", ".join(f"`srwnn.{n}`" for n in data) + ".", ""]
    for module in sorted(groups):
        lines += [f"## `{module}`", ""]
        for name, target in groups[module]:
            # headed by the public name (srwnn.simulate), documented where it is defined
            lines += [f"::: {target}", "    options:", "      heading_level: 3",
                      f'      heading: "srwnn.{name}"', f'      toc_label: "srwnn.{name}"', ""]
    return "\n".join(lines)


def cli_page() -> str:
    """``reference/cli.md``: the help of ``srwnn`` and of every subcommand."""
    import argparse
    import importlib

    from srwnn.cli import SUBCOMMANDS, build_parser

    lines = ["# Command line", "", "`srwnn --help` and `srwnn COMMAND --help`, as installed.",
             "", "```text", build_parser().format_help().rstrip(), "```", ""]
    for name in SUBCOMMANDS:
        # each subcommand's parser as srwnn.cli builds it: HELP, DESCRIPTION, add_arguments
        mod = importlib.import_module(f"srwnn.commands.{name.replace('-', '_')}")
        sub = argparse.ArgumentParser(prog=f"srwnn {name}", description=mod.DESCRIPTION,
                                      formatter_class=argparse.RawDescriptionHelpFormatter)
        mod.add_arguments(sub)
        lines += [f"## `srwnn {name}`", "", mod.HELP, "", "```text",
                  sub.format_help().rstrip(), "```", ""]
    return "\n".join(lines)


def examples_page() -> str:
    """``examples.md``: each example's docstring and how to run it."""
    lines = ["# Examples", "",
             "Each example is a script in `examples/` paired with a Jupyter notebook "
             "(jupytext, percent format): `jupytext --to notebook examples/NAME.py` writes "
             "`NAME.ipynb`; the test suite runs every script and executes every notebook.", ""]
    for path in sorted((ROOT / "examples").glob("*.py")):
        doc = ast.get_docstring(ast.parse(path.read_text())) or ""
        lines += [f"## `{path.name}`", "", doc, "", "```bash",
                  f"python examples/{path.name}", "```", ""]
    return "\n".join(lines)


#: Where :func:`package_tree` lays out the package for mkdocstrings (``paths`` in mkdocs.yml).
TREE = ROOT / "build" / "docs-src"

#: srwnn's subpackages and the folders that hold them (pyproject's package-dir).
SUBPACKAGES = {"symbolic": "symbolic", "numeric": "numeric", "verification": "verification"}


def package_tree() -> Path:
    """``build/docs-src/srwnn``: the installed layout of srwnn, copied (Python files only).

    The subpackages live in ``symbolic/``, ``numeric/``, ``verification/`` beside ``srwnn/``
    (setuptools package-dir), which griffe's static analysis cannot map (nor follow as
    symbolic links out of the package); in one ``srwnn/`` tree it reads the sources as
    installed, without importing them (or running ``srwnn/__main__.py``).
    """
    pkg = TREE / "srwnn"
    if pkg.exists():
        shutil.rmtree(pkg)
    keep = shutil.ignore_patterns("__pycache__", "*.pyc")
    shutil.copytree(ROOT / "srwnn", pkg, ignore=keep)
    for name, folder in SUBPACKAGES.items():
        shutil.copytree(ROOT / folder, pkg / name, ignore=keep)
    return TREE


def on_startup(command: str, dirty: bool) -> None:
    """Lay out the package tree first: mkdocstrings keeps only search paths that exist when
    it reads its configuration (a fresh checkout has no ``build/`` yet)."""
    package_tree()


def on_files(files: Files, config: object) -> Files:
    """Add the generated pages."""
    for uri, text in (("reference/api.md", api_page()), ("reference/cli.md", cli_page()),
                      ("examples.md", examples_page())):
        files.append(File.generated(config, uri, content=text))
    return files


def on_page_content(html: str, page: object, config: object, files: object) -> str:
    """Refuse insecure external links; collect the rest for the log."""
    for url in re.findall(r'href="(https?://[^"]+)"', html):
        if url.startswith("http://"):
            raise ValueError(f"{page.file.src_uri}: use https for external link {url}")
        _EXTERNAL.add(url)
    return html


def on_post_build(config: object) -> None:
    """Report the external links (not fetched: no network here or in CI)."""
    LOG.info("srwnn docs: %d external https links (not fetched)", len(_EXTERNAL))
