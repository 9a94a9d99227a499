"""What a law structure is: how the control law is formed from the errors (a Design part).

A :class:`Law` is the design's ``law`` part: a frozen, validated object whose settings are
its fields (as the robust modifications' are). It builds, at the controller's measured
signals, the command and the errors the Lyapunov candidate is written in
(:meth:`Law.build`), declares the controller states it needs beyond the network's
(:attr:`Law.states`, carried in ``z``'s ``aux`` part and the C interface) with their
continuous rates and their sampled update.

Why a Design part of its own and not a modification: a modification (``design.modification``)
changes only the adaptation rates given the laws solved from V3. Command-filtered
backstepping changes the command itself, the errors V3 is written in (the compensated
errors), what drives the adaptation, and adds controller states with dynamics of their own
(the command filter and the compensating signals); an integral law adds the integral state
and an augmented error. The derivation of the adaptation laws and the proofs take the
structure's errors and states from here.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import ClassVar

import casadi as ca
import numpy as np

from srwnn.symbolic.laws.control_law import ControlLaw
from srwnn.symbolic.laws.law import HeadingLaw
from srwnn.symbolic.params import MAX_GAIN
from srwnn.symbolic.validate import require_finite


@dataclass(frozen=True)
class LawContext:
    """Where a law is built: the measured signals, the network's output, gains, the model.

    Attributes
    ----------
    x : casadi.SX
        The measured vector ``[psi, r(, extras)]``.
    ref : casadi.SX
        ``[psi_d, psi_d_dot, psi_d_ddot]``.
    omega_hat, theta_u : casadi.SX
        The network's estimate of Omega and the error-bound weights.
    aux : casadi.SX
        The law's own states, in :attr:`Law.states` order (empty for eq. 24).
    k1, k2, beta : float or casadi.SX
    F_bar, B_bar : casadi.SX
        The nominal model at the measured state.
    delta_max : float
        The rudder limit applied to the command (``inf``: none, as in the proofs).
    wrap : bool
        Wrap the heading error to (-pi, pi].
    T : float
        The sampling period (the sampled rate limits use it).
    overrides : mapping
        Settings given as CasADi symbols (the proofs keep them free).
    """

    x: ca.SX
    ref: ca.SX
    omega_hat: ca.SX
    theta_u: ca.SX
    aux: ca.SX
    k1: object
    k2: object
    beta: object
    F_bar: ca.SX
    B_bar: ca.SX
    delta_max: float
    wrap: bool
    T: float
    overrides: Mapping[str, object] = field(default_factory=dict)


@dataclass(frozen=True)
class LawSignals:
    """What :meth:`Law.build` returns.

    Attributes
    ----------
    law : ControlLaw
        The signals: ``E1`` the tracking error (what is logged and scored), ``e1, e2`` the
        errors of V3, ``delta_unsat`` the designed command, ``delta`` the command the
        controller applies at a sample (saturated, and rate-limited where the law says so).
    rates : callable
        ``delta -> aux_dot``: the continuous rates of the law's states when the plant is fed
        ``delta`` (the proofs give it the applied command).
    windup : casadi.SX or None
        A flag (0/1): hold the integral states at this sample (conditional integration);
        ``None``: never.
    """

    law: ControlLaw
    rates: Callable[[ca.SX], ca.SX]
    windup: ca.SX | None = None


@dataclass(frozen=True)
class Law(HeadingLaw):
    """Base of the registry entries (:data:`srwnn.symbolic.laws.structures.LAWS`).

    Every structure is a heading law (:class:`srwnn.symbolic.laws.law.HeadingLaw`: the
    paper's plant, measurement, reference and parts); it says how the command is formed.

    Subclasses set ``name``, ``title``, ``citation`` (where the law is from), ``help`` (one
    line per setting, for the CLI options) and ``states``, declare their settings as float
    fields, and implement :meth:`build`.
    """

    name: ClassVar[str] = ""
    title: ClassVar[str] = ""
    citation: ClassVar[str] = ""
    #: ``{setting: help}`` of the CLI option ``--setting`` (underscores become dashes).
    help: ClassVar[dict[str, str]] = {}
    #: The controller states of this law (``z``'s ``aux`` part), in order.
    states: ClassVar[tuple[str, ...]] = ()
    #: Settings that may be ``inf`` (a limit switched off); the others must be finite.
    unbounded_settings: ClassVar[tuple[str, ...]] = ()
    #: Whether the continuous proof feeds the plant a free command (any saturation or rate
    #: limit): the law claims V3_dot does not depend on it.
    free_command: ClassVar[bool] = False
    #: The states that are integrals of an error (held by conditional integration).
    integrals: ClassVar[tuple[str, ...]] = ()

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.name in self.unbounded_settings and isinstance(value, (int, float)) and \
                    not isinstance(value, bool) and value == math.inf:
                object.__setattr__(self, f.name, math.inf)
                continue
            value = require_finite(f.name, value)
            if value <= 0:
                raise ValueError(f"{f.name} must be positive, got {value!r}")
            if value > MAX_GAIN:
                raise ValueError(f"{f.name} must be at most {MAX_GAIN:g}, got {value!r}")
            object.__setattr__(self, f.name, value)

    def setting(self, name: str, ctx: LawContext) -> object:
        """The setting ``name``: the context's symbolic override, else the field's value."""
        return ctx.overrides.get(name, getattr(self, name))

    def settings(self) -> dict[str, float]:
        """The settings as ``{name: value}``."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def describe(self) -> dict[str, object]:
        """JSON-friendly description: the name and the settings (``inf`` as ``"inf"``)."""
        return {"name": self.name, **{k: ("inf" if v == math.inf else v)
                                      for k, v in self.settings().items()}}

    def key(self) -> tuple:
        """A hashable identity for in-process caches: the name and the settings."""
        return (self.name, *sorted(self.settings().items()))

    def replace(self, **changes: object) -> Law:
        """Return a copy with ``changes`` applied (and validated).

        Raises
        ------
        ValueError
            For a name that is not one of this law's settings.
        """
        own = set(self.settings())
        for key in changes:
            if key not in own:
                raise ValueError(f"{key} is not a setting of the {self.name!r} law "
                                 f"(settings: {', '.join(sorted(own)) or 'none'})")
        return dataclasses.replace(self, **changes)

    def build(self, ctx: LawContext) -> LawSignals:
        """The command, the errors of V3 and the states' rates at ``ctx``."""
        raise NotImplementedError

    def sampled_next(self, ctx: LawContext, signals: LawSignals) -> ca.SX:
        """The law's states after one sample: an explicit Euler step of :attr:`LawSignals.rates`
        with the applied command over ``ctx.T``, integrals held where ``windup``."""
        aux = ctx.aux
        nxt = aux + ctx.T * signals.rates(signals.law.delta)
        if signals.windup is None or not self.integrals:
            return nxt
        rows = [ca.if_else(signals.windup, aux[i], nxt[i]) if name in self.integrals
                else nxt[i] for i, name in enumerate(self.states)]
        return ca.vertcat(*rows)

    def start(self, y0: np.ndarray) -> np.ndarray:
        """The law's states at the start of a run, given the first measurement ``y0``."""
        return np.zeros(len(self.states))


def rate_limited(target: ca.SX, previous: ca.SX, rate: object, T: float) -> ca.SX:
    """``previous`` moved towards ``target`` by at most ``rate T`` (a sampled rate limit)."""
    if isinstance(rate, (int, float)) and rate == math.inf:
        return target
    step = rate * T
    return previous + ca.fmin(ca.fmax(target - previous, -step), step)


__all__ = ["Law", "LawContext", "LawSignals", "rate_limited"]
