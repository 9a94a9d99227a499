"""Robust modifications of the adaptation laws: the registry.

Each entry is one module of this package: a frozen :class:`Modification` whose settings are
its fields. Adding a modification is one new module here plus one line in
:data:`MODIFICATIONS`; the CLI options (``--NAME`` per setting), ``srwnn verify``'s stated-term
check and the manifest pick it up from the registry (docs/architecture.md, "where to add").
"""

from __future__ import annotations

from srwnn.symbolic.laws.modifications.base import Modification, RateContext
from srwnn.symbolic.laws.modifications.deadzone import DeadZone
from srwnn.symbolic.laws.modifications.e_modification import EModification
from srwnn.symbolic.laws.modifications.none import NoModification
from srwnn.symbolic.laws.modifications.projection import Projection
from srwnn.symbolic.laws.modifications.sigma import SigmaModification

#: The registry: name -> modification class (its defaults are the documented ones).
MODIFICATIONS: dict[str, type[Modification]] = {
    "none": NoModification,
    "sigma": SigmaModification,
    "e": EModification,
    "projection": Projection,
    "deadzone": DeadZone,
}


def as_modification(spec: object = "none", **settings: object) -> Modification:
    """A :class:`Modification` from one (``settings`` applied) or from a registry name.

    Raises
    ------
    ValueError
        An unknown name, or a setting the modification does not have or out of range.
    """
    if isinstance(spec, Modification):
        return spec.replace(**settings) if settings else spec
    if not isinstance(spec, str) or spec not in MODIFICATIONS:
        raise ValueError(f"modification must be one of {tuple(MODIFICATIONS)} or a "
                         f"Modification, got {spec!r}")
    cls = MODIFICATIONS[spec]
    return cls().replace(**settings) if settings else cls()


def setting_names() -> tuple[str, ...]:
    """Every setting of every registered modification, once each, in registry order."""
    names: dict[str, None] = {}
    for cls in MODIFICATIONS.values():
        names.update(dict.fromkeys(cls().settings()))
    return tuple(names)


__all__ = ["MODIFICATIONS", "Modification", "RateContext", "as_modification", "setting_names"]
