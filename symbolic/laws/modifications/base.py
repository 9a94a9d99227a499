"""What a robust modification is: a stated term on the adaptation laws solved from V3.

A modification is a frozen, validated object (its settings are its fields) with two methods:

- :meth:`Modification.rates` gives the modified laws from the solved ones (eqs. 25-26 for the
  SRWNN): what the controller runs;
- :meth:`Modification.stated_change` states, written independently, how much the modified
  laws differ from the solved ones. The check of ``srwnn verify`` that the A_tilde and
  theta_tilde terms of V3_dot are "exactly the modification's stated terms" compares the two
  (:mod:`srwnn.verification.proofs.cancellation`), so a sign flipped in either fails it.

``bound`` names the ultimate-bound argument of :mod:`srwnn.verification.proofs.ultimate_bound`
that applies (``""``: none is known, and the check says so instead of failing).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import ClassVar

import casadi as ca

from srwnn.symbolic.params import FIELDS, MAX_GAIN
from srwnn.symbolic.validate import require_nonnegative, require_positive


@dataclass(frozen=True)
class RateContext:
    """Where a modification is evaluated: the weights, the error E2, the gains, the network.

    Attributes
    ----------
    A_hat, theta_u_hat, E2 : casadi.SX
    lambda1, lambda2 : float or casadi.SX
        The adaptation gains (symbols in the proofs).
    positive : tuple of int
        Entries of A_hat the network needs positive (the SRWNN's dilations).
    overrides : mapping
        Settings given as CasADi symbols (the proofs keep them free).
    """

    A_hat: ca.SX
    theta_u_hat: ca.SX
    E2: ca.SX
    lambda1: object
    lambda2: object
    positive: tuple[int, ...] = ()
    overrides: Mapping[str, object] = field(default_factory=dict)


@dataclass(frozen=True)
class Modification:
    """Base of the registry entries (:data:`srwnn.symbolic.laws.modifications.MODIFICATIONS`).

    Subclasses set ``name``, ``title``, ``reference``, ``bound`` and ``help`` (one line per
    setting, for the CLI options), declare their settings as float fields, and implement
    :meth:`rates` and :meth:`stated_change`.
    """

    name: ClassVar[str] = ""
    title: ClassVar[str] = ""
    reference: ClassVar[str] = ""
    #: The ultimate-bound argument that applies (verification/proofs/ultimate_bound.py).
    bound: ClassVar[str] = ""
    #: ``{setting: help}`` of the CLI option ``--setting`` (underscores become dashes).
    help: ClassVar[dict[str, str]] = {}
    #: Settings that must be > 0 (the others must be >= 0).
    positive_settings: ClassVar[tuple[str, ...]] = ()
    #: ``{setting: low}``: a setting validated to exceed ``low`` (> 0); the exact proofs
    #: keep the setting symbolic on that domain (srwnn verify's stated-term check).
    lower_bounds: ClassVar[dict[str, float]] = {}

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            check = require_positive if f.name in self.positive_settings else require_nonnegative
            value = check(f.name, getattr(self, f.name))
            if value > MAX_GAIN:
                raise ValueError(f"{f.name} must be at most {MAX_GAIN:g}, got {value!r}")
            object.__setattr__(self, f.name, value)

    def setting(self, name: str, ctx: RateContext) -> object:
        """The setting ``name``: the context's symbolic override, else the field's value."""
        return ctx.overrides.get(name, getattr(self, name))

    def settings(self) -> dict[str, float]:
        """The settings as ``{name: value}``."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def describe(self) -> dict[str, object]:
        """JSON-friendly description: the name and the settings."""
        return {"name": self.name, **self.settings()}

    def replace(self, **changes: object) -> Modification:
        """Return a copy with ``changes`` applied (and validated).

        Raises
        ------
        ValueError
            For a name that is not one of this modification's settings.
        """
        own = set(self.settings())
        for key in changes:
            if key not in own:  # Design.replace and paper_design send unknown keys here
                raise ValueError(f"{key} is neither a ControllerParams field ({', '.join(FIELDS)})"
                                 f" nor a setting of the {self.name!r} modification (settings: "
                                 f"{', '.join(sorted(own)) or 'none'}), got {key}="
                                 f"{changes[key]!r}")
        return dataclasses.replace(self, **changes)

    def rates(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
              ) -> tuple[ca.SX, ca.SX]:
        """The modified laws ``(A_hat_dot, theta_u_hat_dot)`` from the solved ones."""
        raise NotImplementedError

    def stated_change(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
                      ) -> tuple[ca.SX, ca.SX]:
        """The stated change ``modified - solved`` of each law, written independently."""
        raise NotImplementedError
