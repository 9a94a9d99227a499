"""What the sampled certificate claims: the reference class and the result (issue 16).

:class:`SampledCertificate` is what :func:`srwnn.verification.certificates.sampled.certify`
returns; its ``to_dict()`` is the ``srwnn certify --json`` contract and ``claim()`` states the
claim in the issue's words.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from srwnn.verification.certificates.weight_sets import WeightSet

#: Default horizon of a claim that needs one (the projection's ball), s: ten hours, about a
#: REMUS 100 mission.
DEFAULT_HORIZON = 36_000.0


@dataclass(frozen=True)
class ReferenceClass:
    """``|psi_d| <= P0``, ``|psi_d_dot| <= P1``, ``|psi_d_ddot| <= P2`` (rad, rad/s, rad/s^2)."""

    P0: float
    P1: float
    P2: float

    def __post_init__(self) -> None:
        for name in ("P0", "P1", "P2"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (
                    math.isfinite(v) and 0 <= v <= 10):
                raise ValueError(f"reference_bounds {name} must be a number in [0, 10], got "
                                 f"{v!r}")
            object.__setattr__(self, name, float(v))

    @classmethod
    def parse(cls, text: object) -> ReferenceClass:
        """``"P0,P1,P2"`` (the ``--reference-bounds`` option), a 3-sequence or a class."""
        if isinstance(text, ReferenceClass):
            return text
        try:
            vals = ([float(v) for v in text.split(",")] if isinstance(text, str)
                    else [float(v) for v in text])
        except (TypeError, ValueError):
            vals = []
        if len(vals) != 3:
            raise ValueError(f"reference_bounds must be three numbers P0,P1,P2, got {text!r}")
        return cls(*vals)

    def to_list(self) -> list[float]:
        """``[P0, P1, P2]``."""
        return [self.P0, self.P1, self.P2]


@dataclass
class SampledCertificate:
    """Result of :func:`certify` (``to_dict`` is the ``--json`` contract)."""

    design: dict[str, object]
    reference: ReferenceClass
    precision: str
    proved: bool
    E1_max: float | None
    E2_max: float | None
    weights: WeightSet | None
    seconds: float
    reason: str
    disturbance: tuple[float, float]
    delta_rounding: float
    grid: dict[str, object] = field(default_factory=dict)
    law_check: float = 0.0
    cells: np.ndarray | None = None
    worst_observed_deg: float | None = None
    falsification: dict[str, object] | None = None

    @property
    def E1_max_deg(self) -> float | None:
        """E1_max in degrees."""
        return None if self.E1_max is None else math.degrees(self.E1_max)

    def claim(self) -> str:
        """The claim in words (issue 16's wording)."""
        r = self.reference
        horizon = ("" if self.weights is None or self.weights.horizon is None
                   else f" up to t = {self.weights.horizon:g} s (the weight set's horizon)")
        if not self.proved:
            return f"NOT proved: {self.reason}"
        caveat = ("" if self.weights is None or self.weights.rounding_box_proved else
                  "; assumed, not proved: the weights m, theta, d stay within the rounding "
                  f"box (|entries| <= {self.weights.entries_max:.3g}, d >= "
                  f"{self.weights.d_min:.3g})")
        return (f"every run that starts on the reference (psi = psi_d(0), r = psi_d_dot(0)) "
                f"with initial weights in the set the design's draw comes from, for every "
                f"reference with |psi_d| <= {r.P0:g}, |psi_d_dot| <= {r.P1:g}, |psi_d_ddot| <= "
                f"{r.P2:g} and every disturbance |d| <= {self.disturbance[0]:g} + "
                f"{self.disturbance[1]:g} |r|, has |E1| <= {self.E1_max_deg:.4g} deg and |E2| "
                f"<= {math.degrees(self.E2_max):.4g} deg/s at every sample from T_s = 0 s on"
                f"{horizon}, in {self.precision} precision{caveat}")

    def to_dict(self) -> dict[str, object]:
        """The strict-JSON contract of ``srwnn certify --json``."""
        worst = self.worst_observed_deg
        tight = (self.E1_max_deg / worst if self.proved and worst and worst > 0 else None)
        return {
            "design": self.design, "sampled": True,
            "saturation": self.design.get("delta_max"),
            "precision": self.precision, "reference_bounds": self.reference.to_list(),
            "proved": bool(self.proved),
            "E1_max_deg": self.E1_max_deg if self.proved else None,
            "E2_max_deg_s": math.degrees(self.E2_max) if self.proved else None,
            "weights_max": None if self.weights is None else self.weights.weights_max,
            "weight_set": None if self.weights is None else self.weights.to_dict(),
            "settling_time_s": 0.0 if self.proved else None,
            "method": METHOD, "seconds": self.seconds,
            "worst_observed_deg": worst, "tightness": tight,
            "claim": self.claim(), "reason": self.reason,
            "disturbance_bound": list(self.disturbance),
            # NaN until the proof reached them (a design outside the certificate): null
            "delta_rounding_bound": _finite(self.delta_rounding),
            "law_equals_step": _finite(self.law_check),
            "grid": self.grid, "falsification": self.falsification,
        }


def _finite(value: float) -> float | None:
    """``value``, or None where it is not a finite number (strict JSON)."""
    return value if isinstance(value, (int, float)) and math.isfinite(value) else None


METHOD = ("cell-mapping reachability on (E1, E2) at the samples with affine arithmetic; "
          "one sample = the design's law graph (saturated) + the C step's rounding bound + a "
          "Taylor-model enclosure of the exact plant ODE over the period; weights, reference "
          "and disturbance as bounded parameters (verification/certificates/sampled.py)")
