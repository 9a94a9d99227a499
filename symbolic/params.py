"""The controller's design parameters: one frozen, validated object.

Defaults are Section IV and Table 1 of the paper: K1 = 0.5, K2 = 0.3, lambda1 = 0.001,
lambda2 = 0.01, sampling time T = 0.1 s, boundary layer beta = 0.7. The rudder limit defaults
to 0.5 rad (the paper prints "0.5 deg"; see docs/paper-notes.md).

Only the law's gains and the sampling live here. What belongs to another part of the design
belongs to its owner (issue 15): N_w and the gradient mode to the SRWNN approximator
(:func:`srwnn.symbolic.networks.approximator.srwnn_approximator`), the plant split to the
REMUS yaw plant (:func:`srwnn.symbolic.plants.remus_yaw.remus_yaw_plant`), the robust
modification and its settings to a law object
(:mod:`srwnn.symbolic.laws.modifications`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from srwnn.symbolic.validate import require_finite, require_nonnegative, require_positive

#: Largest rudder limit accepted (rad): 90 deg; a larger one is not a rudder.
MAX_DELTA_MAX = math.pi / 2

#: Largest gain (K1, K2, lambda1, lambda2) and boundary layer beta accepted. Above this the
#: closed loop saturates or diverges on the first sample, and near 1e308 the derivation
#: itself overflows (``lambda1 = 1e308`` made the adaptation solve fail): a typo, not a design.
MAX_GAIN = 1e6

@dataclass(frozen=True)
class ControllerParams:
    """Gains and settings of the SRWNN adaptive backstepping controller.

    Parameters
    ----------
    k1, k2 : float
        Backstepping gains K1 (eq. 14) and K2 (eq. 24), in (0, :data:`MAX_GAIN`].
    lambda1 : float
        Adaptation gain of the SRWNN weights (eq. 25), >= 0; 0 switches that adaptation off
        (the weights stay at their initial values, a standard ablation).
    lambda2 : float
        Adaptation gain of the error-bound estimate (eq. 26), >= 0; 0 switches it off.
    beta : float
        Boundary-layer width of the robust term (eq. 24, Remark 1), >= 0. ``beta = 0`` turns
        the term into ``delta_u_hat * sign(E2)``.
    T : float
        Sampling period of the discrete controller, seconds, > 0.
    delta_max : float
        Rudder limit, radians, in (0, pi/2]; ``math.inf`` disables saturation.

    Raises
    ------
    ValueError
        If a field is out of range or not finite; the message names the field and value.
    """

    k1: float = 0.5
    k2: float = 0.3
    lambda1: float = 0.001
    lambda2: float = 0.01
    beta: float = 0.7
    T: float = 0.1
    delta_max: float = 0.5

    def __post_init__(self) -> None:
        for name in ("k1", "k2", "T"):
            object.__setattr__(self, name, require_positive(name, getattr(self, name)))
        for name in ("lambda1", "lambda2"):
            object.__setattr__(self, name, require_nonnegative(name, getattr(self, name)))
        beta = require_finite("beta", self.beta)
        if beta < 0.0:
            raise ValueError(f"beta must be >= 0, got {beta!r}")
        object.__setattr__(self, "beta", beta)
        for name in ("k1", "k2", "lambda1", "lambda2", "beta"):
            if getattr(self, name) > MAX_GAIN:
                raise ValueError(f"{name} must be at most {MAX_GAIN:g}, got "
                                 f"{getattr(self, name)!r}")
        dmax = self.delta_max
        if isinstance(dmax, (np.floating, np.integer)):
            dmax = float(dmax)
        if isinstance(dmax, bool) or not isinstance(dmax, (int, float)) or math.isnan(dmax):
            raise ValueError(f"delta_max must be a positive number or inf, got {dmax!r}")
        if dmax <= 0.0:
            raise ValueError(f"delta_max must be positive, got {dmax!r}")
        if math.isfinite(dmax) and dmax > MAX_DELTA_MAX:
            raise ValueError(
                f"delta_max must be at most pi/2 rad (90 deg) or inf, got {dmax!r}")
        object.__setattr__(self, "delta_max", float(dmax))

    @property
    def saturated(self) -> bool:
        """Whether the rudder command is clipped (``delta_max`` finite)."""
        return math.isfinite(self.delta_max)

    def replace(self, **changes: object) -> ControllerParams:
        """Return a copy with ``changes`` applied (and validated).

        Raises
        ------
        ValueError
            For a name that is not a field (naming it) or a value out of range.
        """
        unknown = sorted(set(changes) - set(FIELDS))
        if unknown:
            raise ValueError(f"{unknown[0]} is not a ControllerParams field (fields: "
                             f"{', '.join(FIELDS)}), got {unknown[0]}={changes[unknown[0]]!r}")
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, object]:
        """Return the fields as a JSON-friendly dict (``inf`` kept as ``"inf"``)."""
        out = dataclasses.asdict(self)
        if not math.isfinite(out["delta_max"]):
            out["delta_max"] = "inf"
        return out


#: The fields of :class:`ControllerParams`, in order.
FIELDS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(ControllerParams))
