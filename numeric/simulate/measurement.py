"""What the controller reads: the sensor effects of the sampled loop (issue 17, item 1).

The sampled loop of :mod:`srwnn.numeric.simulate.rollout` hands the controller the plant's
measurement ``[psi, r(, extras)]`` at each sample. A :class:`Measurement` is a stated option
of a run that changes that reading, without touching the design or the plant:

- ``noise_r``: white Gaussian noise of standard deviation ``noise_r`` (rad/s) added to the
  heading rate ``r`` at every sample (a rate gyro's noise);
- ``delay``: 0 or 1 samples of delay: with 1, the controller at ``t_n`` reads the
  (noisy) measurement taken at ``t_(n-1)`` (the first sample reads the start state's).

Both need state carried from sample to sample, which the closed-loop vector ``z`` holds
after the controller's parts (:class:`srwnn.numeric.state.StateLayout`, part ``"meas"``):
the delayed reading (``n_y`` entries) and the noise generator's state (1 entry).

Why the noise is generated inside the graph: one compiled rollout (or tuning kernel) serves
every plant of a family and every seed, each run differing only in its start state ``z0``;
an exogenous noise sequence would need another input channel through every rollout, the C
drivers and the tuning kernel. The generator is Park and Miller's "minimal standard"
multiplicative congruential generator with Park, Miller and Stockmeyer's multiplier (1993;
``std::minstd_rand``): ``s' = 48271 s mod (2^31 - 1)``, exact in IEEE double arithmetic
(``48271 (2^31 - 1) < 2^53``, and ``fmod`` of exact integers is exact), so the CasADi VM and
the compiled C draw the same numbers. Two draws per sample give one standard normal by the
Box-Muller transform. The seed of a run is ``z0``'s ``rng`` entry (:func:`noise_seed`);
NumPy's ``SeedSequence`` derives it from the run's seeds.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.validate import require_nonnegative

#: The generator's modulus and multiplier (Park, Miller and Stockmeyer 1993).
RNG_MODULUS = 2147483647.0
RNG_MULTIPLIER = 48271.0

#: Entry of the measurement vector the noise is added to (``r``).
R_ENTRY = 1


@dataclass(frozen=True)
class Measurement:
    """The sensor effects of a run (module docstring).

    Parameters
    ----------
    noise_r : float
        Standard deviation of the white heading-rate noise, rad/s (>= 0; 0: none).
    delay : int
        Samples of measurement delay, 0 or 1.

    Raises
    ------
    ValueError
        Naming the field.
    """

    noise_r: float = 0.0
    delay: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "noise_r", require_nonnegative("noise_r", self.noise_r))
        if isinstance(self.delay, bool) or self.delay not in (0, 1):
            raise ValueError(f"delay must be 0 or 1 samples, got {self.delay!r}")
        object.__setattr__(self, "delay", int(self.delay))

    @property
    def active(self) -> bool:
        """Whether the reading differs from the plant's measurement at all."""
        return self.noise_r > 0 or self.delay > 0

    def n_states(self, n_y: int) -> int:
        """Entries of ``z`` this needs for a measurement of ``n_y`` entries."""
        return (n_y if self.delay else 0) + (1 if self.noise_r > 0 else 0)

    def describe(self) -> dict[str, object]:
        """JSON-friendly description (what every output states of the run)."""
        return {"noise_r_rad_s": self.noise_r, "delay_samples": self.delay,
                "generator": "minstd (48271, 2^31 - 1), Box-Muller" if self.noise_r else None}


#: The plant's measurement as it is (no noise, no delay).
EXACT = Measurement()


def as_measurement(measurement: object) -> Measurement:
    """``measurement``, or :data:`EXACT` for ``None``.

    Raises
    ------
    ValueError
        For anything else.
    """
    if measurement is None:
        return EXACT
    if not isinstance(measurement, Measurement):
        raise ValueError(f"measurement must be a Measurement or None, got {measurement!r}")
    return measurement


def next_draw(s: ca.SX) -> tuple[ca.SX, ca.SX]:
    """One step of the generator: the next state and its uniform draw in (0, 1)."""
    s_next = ca.fmod(RNG_MULTIPLIER * s, RNG_MODULUS)
    return s_next, s_next / RNG_MODULUS


def standard_normal(s: ca.SX) -> tuple[ca.SX, ca.SX]:
    """A standard normal draw by Box-Muller from two uniforms, and the generator's state."""
    s1, u1 = next_draw(s)
    s2, u2 = next_draw(s1)
    return ca.sqrt(-2.0 * ca.log(u1)) * ca.cos(2.0 * np.pi * u2), s2


def read(measurement: Measurement, y: ca.SX, state: ca.SX) -> tuple[ca.SX, ca.SX]:
    """What the controller reads at a sample, and the next measurement state.

    Parameters
    ----------
    measurement : Measurement
    y : casadi.SX
        The plant's measurement ``[psi, r(, extras)]`` at the sample (the true one).
    state : casadi.SX
        This part of ``z``: ``[y_prev (n_y, with delay), rng (with noise)]``.

    Returns
    -------
    reading, state_next : casadi.SX
    """
    n_y = y.numel()
    if state.numel() != measurement.n_states(n_y):
        raise ValueError(f"measurement state must have {measurement.n_states(n_y)} entries, "
                         f"got {state.numel()}")
    parts = []
    noisy = y
    if measurement.noise_r > 0:
        w, rng_next = standard_normal(state[state.numel() - 1])
        noisy = ca.vertcat(*[y[i] + measurement.noise_r * w if i == R_ENTRY else y[i]
                             for i in range(n_y)])
    if measurement.delay:
        reading = state[:n_y]
        parts.append(noisy)
    else:
        reading = noisy
    if measurement.noise_r > 0:
        parts.append(rng_next)
    return reading, (ca.vertcat(*parts) if parts else ca.SX(0, 1))


def noise_seed(*seeds: int) -> float:
    """The generator's start state for a run identified by ``seeds`` (in [1, 2^31 - 2]).

    Raises
    ------
    ValueError
        For a negative or non-integer seed.
    """
    for s in seeds:
        if isinstance(s, bool) or not isinstance(s, (int, np.integer)) or s < 0:
            raise ValueError(f"seed must be an integer >= 0, got {s!r}")
    word = int(np.random.SeedSequence([int(s) for s in seeds]).generate_state(1)[0])
    return float(1 + word % (int(RNG_MODULUS) - 1))


def start(measurement: Measurement, y0: np.ndarray, seed: float | None = None) -> np.ndarray:
    """The measurement part of ``z0``: the start state's reading and the generator's seed.

    Raises
    ------
    ValueError
        For noise without a seed, or a seed outside [1, 2^31 - 2].
    """
    parts: list[float] = []
    if measurement.delay:
        parts += [float(v) for v in np.asarray(y0, dtype=float).reshape(-1)]
    if measurement.noise_r > 0:
        if seed is None:
            raise ValueError("noise_r > 0 needs a noise seed (noise_seed(...))")
        if not (1 <= seed <= RNG_MODULUS - 1) or seed != int(seed):
            raise ValueError(f"noise seed must be an integer in [1, 2^31 - 2], got {seed!r}")
        parts.append(float(seed))
    return np.asarray(parts, dtype=float)


__all__ = ["EXACT", "RNG_MODULUS", "RNG_MULTIPLIER", "Measurement", "as_measurement",
           "next_draw", "noise_seed", "read", "standard_normal", "start"]
