"""The one helper for a package's lazy public names (PEP 562).

A room's ``__init__`` names what it offers and the module that holds each name; a name loads
its module on first use, so importing one module of a room does not import the others and
no import cycle runs through the package's ``__init__``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from importlib import import_module


def lazy_exports(package: str, public: Mapping[str, str]
                 ) -> tuple[Callable[[str], object], Callable[[], list[str]], list[str]]:
    """``(__getattr__, __dir__, __all__)`` for ``package``, serving ``public``.

    Parameters
    ----------
    package : str
        The package's ``__name__`` (for the error message).
    public : mapping
        Public name -> the full name of the module that defines it.
    """
    table = dict(public)

    def getattr_(name: str) -> object:
        if name in table:
            return getattr(import_module(table[name]), name)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def dir_() -> list[str]:
        return sorted(table)

    return getattr_, dir_, sorted(table)
