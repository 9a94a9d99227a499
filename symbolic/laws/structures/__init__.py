"""Law structures (the Design's ``law`` part): the registry.

Each entry is one module of this package: a frozen :class:`Law` whose settings are its
fields. ``backstepping`` is the paper's eq. (24) (the default); ``command-filtered`` is
Farrell et al.'s command-filtered backstepping with magnitude- and rate-limited filters and
compensated tracking errors; ``integral`` adds integral action by an augmented error. Adding
one is a module here plus one line in :data:`LAWS`; the CLI options (``--law``, ``--NAME``
per setting) and the design file's ``[law]`` table pick it up from the registry.
"""

from __future__ import annotations

from srwnn.symbolic.laws.strict_feedback.law import StrictFeedbackBackstepping
from srwnn.symbolic.laws.structures.backstepping import Backstepping
from srwnn.symbolic.laws.structures.base import Law, LawContext, LawSignals
from srwnn.symbolic.laws.structures.command_filtered import CommandFiltered
from srwnn.symbolic.laws.structures.integral import IntegralLaw

#: The registry: name -> law class (its defaults are the documented ones).
LAWS: dict[str, type[Law]] = {
    "backstepping": Backstepping,
    "command-filtered": CommandFiltered,
    "integral": IntegralLaw,
}

#: The paper's law (eq. 24); a design's description names its law only when it is another.
DEFAULT_LAW = "backstepping"


def as_law(spec: object = DEFAULT_LAW, **settings: object) -> Law:
    """A :class:`Law` from one (``settings`` applied) or from a registry name.

    The order-n strict-feedback law (built by ``srwnn.backstepping_design``, not by name)
    passes through as it is.

    Raises
    ------
    ValueError
        An unknown name, or a setting the law does not have or out of range.
    """
    if isinstance(spec, Law):
        return spec.replace(**settings) if settings else spec
    if isinstance(spec, StrictFeedbackBackstepping) and not settings:
        return spec
    if not isinstance(spec, str) or spec not in LAWS:
        raise ValueError(f"law must be one of {tuple(LAWS)} or a Law, got {spec!r}")
    cls = LAWS[spec]
    return cls().replace(**settings) if settings else cls()


def law_setting_names() -> tuple[str, ...]:
    """Every setting of every registered law, once each, in registry order."""
    names: dict[str, None] = {}
    for cls in LAWS.values():
        names.update(dict.fromkeys(cls().settings()))
    return tuple(names)


__all__ = ["DEFAULT_LAW", "LAWS", "Law", "LawContext", "LawSignals", "as_law",
           "law_setting_names"]
