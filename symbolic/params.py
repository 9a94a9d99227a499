"""The controller's design parameters: one frozen, validated object.

Defaults are Section IV and Table 1 of the paper: K1 = 0.5, K2 = 0.3, lambda1 = 0.001,
lambda2 = 0.01, one wavelet, sampling time T = 0.1 s, boundary layer beta = 0.7. The rudder
limit defaults to 0.5 rad (the paper prints "0.5 deg"; see docs/paper-notes.md).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

GRADIENT_MODES = ("truncated", "recurrent")
PLANT_SPLITS = ("linear", "exact", "zero")

#: Robust modifications of the adaptation laws (issue 9; symbolic/laws/modifications.py): the
#: paper's laws ("none"), sigma- and e-modification, smooth projection, continuous dead zone.
MODIFICATIONS = ("none", "sigma", "e", "projection", "deadzone")


#: Largest number of wavelets a design may have: the generated C grows linearly and the
#: compile at N_w = 64 takes about 4 s; past this a typo (``--wavelets 100000``) would hang.
MAX_WAVELETS = 256

#: Largest rudder limit accepted (rad): 90 deg; a larger one is not a rudder.
MAX_DELTA_MAX = math.pi / 2

#: Largest gain (K1, K2, lambda1, lambda2) and boundary layer beta accepted. Above this the
#: closed loop saturates or diverges on the first sample, and near 1e308 the derivation
#: itself overflows (``lambda1 = 1e308`` made the adaptation solve fail): a typo, not a design.
MAX_GAIN = 1e6

#: Lower end of the dilations kept by the projection modification: below the 0.1 of the
#: initial draw (wavelet_network.D_MIN), so a drawn A0 starts inside the projection set.
PROJECTION_D_MIN = 0.05


def _require_finite(name: str, value: object) -> float:
    if isinstance(value, np.generic) and not isinstance(value, np.bool_):
        value = value.item()
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


def require_positive(name: str, value: object) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` naming ``name``.

    Parameters
    ----------
    name : str
        Field name used in the error message.
    value : object
        Candidate value; must be a finite real number > 0.

    Returns
    -------
    float
    """
    value = _require_finite(name, value)
    if value <= 0.0:
        raise ValueError(f"{name} must be positive, got {value!r}")
    return value


def require_nonnegative(name: str, value: object) -> float:
    """Return ``value`` as a finite float >= 0, or raise ``ValueError`` naming ``name``."""
    value = _require_finite(name, value)
    if value < 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return value


def require_count(name: str, value: object) -> int:
    """Return ``value`` as an int >= 1, or raise ``ValueError`` naming ``name``.

    NumPy integers are accepted; bools and floats are not.
    """
    if isinstance(value, np.integer):
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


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
    n_wavelets : int
        Number of wavelets N_w of the SRWNN, in [1, :data:`MAX_WAVELETS`] (Table 1: 1).
    gradient : {"truncated", "recurrent"}
        How dOmega_hat/dA_hat is formed: ``"truncated"`` holds the self-feedback memory
        constant (the paper's), ``"recurrent"`` carries d(mem)/dA (real-time recurrent
        learning).
    plant_split : {"linear", "exact", "zero"}
        Which part of the yaw dynamics the controller knows as F_bar, B_bar; see
        :func:`srwnn.symbolic.plants.remus_yaw.split_plant`.
    modification : {"none", "sigma", "e", "projection", "deadzone"}
        Robust term added to the laws solved from V3 (:mod:`srwnn.symbolic.laws.modifications`);
        ``"none"`` is the paper's eqs. (25)-(26).
    sigma1, sigma2 : float
        Leakage gains of the sigma- and e-modification on A_hat and theta_u_hat, >= 0. The
        default sigma2 = 5 meets the sigma-modification proof's condition
        ``sigma2 >= 4 beta^2 max(1/K1, K1 + 1/(2 K2))`` at Table 1 (4.25).
    weight_bound : float
        Projection radius M_A: the ball ``||A_hat without d|| <= M_A`` and each dilation
        ``d_jk`` in ``[d_min, M_A]`` (> d_min = 0.05). The default 3 contains every initial
        draw (``||A0 without d|| <= sqrt(7) = 2.65``, ``d_jk`` in [0.1, 1]).
    theta_u_max : float
        Projection box ``|theta_u_hat_i| <= theta_u_max``, > 0. The default 2 holds the
        assumed ``||theta_u*|| <= 1`` inside the inner box (1.91) and is reached within the
        first half hour of the paper's mission (eq. 26 grows theta_u_hat_1 at ~6e-3 /s).
    deadzone : float
        Dead-zone width e0 on ``|E2|`` (rad/s), > 0: no adaptation for ``|E2| <= e0``.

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
    n_wavelets: int = 1
    gradient: str = "truncated"
    plant_split: str = "linear"
    modification: str = "none"
    sigma1: float = 0.1
    sigma2: float = 5.0
    weight_bound: float = 3.0
    theta_u_max: float = 2.0
    deadzone: float = 0.01

    def __post_init__(self) -> None:
        for name in ("k1", "k2", "T"):
            object.__setattr__(self, name, require_positive(name, getattr(self, name)))
        for name in ("lambda1", "lambda2"):
            object.__setattr__(self, name, require_nonnegative(name, getattr(self, name)))
        beta = _require_finite("beta", self.beta)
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
        object.__setattr__(self, "n_wavelets", require_count("n_wavelets", self.n_wavelets))
        if self.n_wavelets > MAX_WAVELETS:
            raise ValueError(
                f"n_wavelets must be at most {MAX_WAVELETS}, got {self.n_wavelets!r}")
        if self.gradient not in GRADIENT_MODES:
            raise ValueError(f"gradient must be one of {GRADIENT_MODES}, got {self.gradient!r}")
        if self.plant_split not in PLANT_SPLITS:
            raise ValueError(
                f"plant_split must be one of {PLANT_SPLITS}, got {self.plant_split!r}"
            )
        self._validate_modification()

    def _validate_modification(self) -> None:
        """Validate the robust-modification fields (issue 9)."""
        if self.modification not in MODIFICATIONS:
            raise ValueError(
                f"modification must be one of {MODIFICATIONS}, got {self.modification!r}")
        for name in ("sigma1", "sigma2"):
            object.__setattr__(self, name, require_nonnegative(name, getattr(self, name)))
        for name in ("theta_u_max", "deadzone"):
            object.__setattr__(self, name, require_positive(name, getattr(self, name)))
        bound = require_positive("weight_bound", self.weight_bound)
        if bound <= PROJECTION_D_MIN:
            raise ValueError(f"weight_bound must exceed d_min = {PROJECTION_D_MIN}, got "
                             f"{bound!r}")
        object.__setattr__(self, "weight_bound", bound)

    @property
    def saturated(self) -> bool:
        """Whether the rudder command is clipped (``delta_max`` finite)."""
        return math.isfinite(self.delta_max)

    def replace(self, **changes: object) -> ControllerParams:
        """Return a copy with ``changes`` applied (and validated)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, object]:
        """Return the fields as a JSON-friendly dict (``inf`` kept as ``"inf"``)."""
        out = dataclasses.asdict(self)
        if not math.isfinite(out["delta_max"]):
            out["delta_max"] = "inf"
        return out
