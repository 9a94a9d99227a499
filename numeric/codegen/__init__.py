"""The C controller: code generation (sources), the package and its files, single
precision, compilation, loading, and the Cortex-M4 target.

This room's package is also a contract path (issue 8): ``from srwnn.numeric.codegen import
generate_c_package`` works.
The names load their module on first use, so importing one module of the room does not
import the others (and no import cycle runs through this file).
"""

from importlib import import_module

#: Public name -> the module of this room that holds it.
_PUBLIC = {
    "generate_c_package": "srwnn.numeric.codegen.package",
    "generate_sources": "srwnn.numeric.codegen.sources",
}


def __getattr__(name: str) -> object:
    if name in _PUBLIC:
        return getattr(import_module(_PUBLIC[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(_PUBLIC)


__all__ = sorted(_PUBLIC)
