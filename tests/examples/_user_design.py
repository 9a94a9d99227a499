"""Load examples/your_own_design.py as a module (its plant, network and design builders)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

PATH = Path(__file__).resolve().parents[2] / "examples" / "your_own_design.py"


def load():
    """The example module (imported once)."""
    name = "srwnn_example_your_own_design"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, PATH)
        mod = importlib.util.module_from_spec(spec)
        sys.modules[name] = mod
        spec.loader.exec_module(mod)
    return sys.modules[name]
