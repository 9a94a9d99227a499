"""The package the CI installs is the package in the checkout (a non-editable install).

``pyproject.toml`` lists the packages by hand (three top-level folders map into ``srwnn``
through ``package-dir``, which setuptools' discovery does not follow), so a new room's
``__init__.py`` that is not listed installs nothing: the editable checkout works and a
``pip install .`` fails at import. These tests make that a failure here, not in CI.
"""

from __future__ import annotations

import fnmatch
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[2]
CONFIG = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
FOLDERS = {"srwnn": "srwnn", "symbolic": "srwnn.symbolic", "numeric": "srwnn.numeric",
           "verification": "srwnn.verification"}


def _source_packages() -> dict[str, Path]:
    out = {}
    for folder, pkg in FOLDERS.items():
        for init in sorted((ROOT / folder).rglob("__init__.py")):
            rel = init.parent.relative_to(ROOT / folder)
            out[".".join([pkg, *rel.parts])] = init.parent
    return out


def test_every_package_in_the_checkout_is_installed():
    listed = set(CONFIG["packages"])
    missing = sorted(set(_source_packages()) - listed)
    assert not missing, f"add to [tool.setuptools] packages in pyproject.toml: {missing}"


def test_every_listed_package_exists():
    stale = sorted(set(CONFIG["packages"]) - set(_source_packages()))
    assert not stale, stale


def test_every_data_file_is_package_data():
    # C sources, headers and templates the code reads at run time ship with the wheel.
    data = CONFIG.get("package-data", {})
    unlisted = []
    for pkg, folder in _source_packages().items():
        for path in folder.iterdir():
            if path.is_dir() and not (path / "__init__.py").exists() \
                    and path.name != "__pycache__":
                for f in path.rglob("*"):
                    if f.is_file() and f.suffix != ".pyc":
                        rel = str(f.relative_to(folder))
                        if not any(fnmatch.fnmatch(rel, pat) for pat in data.get(pkg, [])):
                            unlisted.append(f"{pkg}: {rel}")
    assert not unlisted, unlisted
