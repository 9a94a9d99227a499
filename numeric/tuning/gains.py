"""What ``srwnn tune`` searches: the gains of a design, their bounds, and the N_w outer loop.

The searched gains are the design's own: ControllerParams fields (:data:`CORE_GAINS`) and
each setting of its robust modification or its law that has search bounds (sigma1, sigma2 of
the sigma- and e-modification, the integral law's integral_gain). :func:`gain_value` reads
one, ``Design.replace(name=value)`` sets one (a params field or a setting alike). The outer
loop over N_w swaps the SRWNN for another size, ``srwnn_approximator(n, gradient)``
(:func:`wavelet_designs`). Every gain is searched on a log scale inside stated bounds
(:data:`BOUNDS`, :func:`parse_bounds`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.networks.approximator import srwnn_approximator, srwnn_parameter_layout
from srwnn.symbolic.params import FIELDS, MAX_GAIN

#: Searched gains and their bounds (low, high); all on a log scale.
BOUNDS: dict[str, tuple[float, float]] = {
    "k1": (0.05, 20.0),
    "k2": (0.05, 20.0),
    "lambda1": (1e-5, 1.0),
    "lambda2": (1e-5, 1.0),
    "beta": (0.01, 10.0),
    # settings of the sigma- and e-modification, searched for a design that has them
    "sigma1": (1e-6, 1.0),
    "sigma2": (1e-6, 1.0),
    # the integral law's gain k_I
    "integral_gain": (1e-3, 2.0),
}

#: Base gains the search always covers.
CORE_GAINS = ("k1", "k2", "lambda1", "lambda2", "beta")


def searched_gains(design: Design) -> tuple[str, ...]:
    """The gains searched for ``design``: the core five, plus each setting of its
    modification that has search bounds in :data:`BOUNDS` (sigma1, sigma2 of the sigma- and
    e-modification; the projection's radius and box and the dead-zone width are not gains)."""
    design = require_design(design)
    settings = {**design.modification.settings(), **design.law.settings()}
    return CORE_GAINS + tuple(n for n in settings if n in BOUNDS and n not in CORE_GAINS)


def gain_value(design: Design, name: str) -> float:
    """The value of the searched gain ``name`` in ``design``: a params field or a setting of
    its modification.

    Raises
    ------
    ValueError
        Naming ``name`` if the design has no such gain.
    """
    if name in FIELDS:
        return float(getattr(design.params, name))
    settings = {**design.modification.settings(), **design.law.settings()}
    if name in settings:
        return float(settings[name])
    raise ValueError(f"gain {name!r} is neither a ControllerParams field nor a setting of the "
                     f"{design.modification.name!r} modification or the {design.law.name!r} "
                     "law")


def wavelet_designs(design: Design, wavelets: Sequence[int]) -> list[Design]:
    """The outer loop of ``srwnn tune`` over N_w: ``design`` with an SRWNN of each size.

    The gradient mode, the gains and every other part are the design's; only the network's
    size changes (``srwnn_approximator(n, gradient)``).

    Raises
    ------
    ValueError
        If the design's network is not the SRWNN (N_w is the SRWNN's option), or for an N_w
        outside its range.
    """
    design = require_design(design)
    srwnn_parameter_layout(design.approximator)  # refuses another network
    net = design.approximator
    start = str(net.options.get("start", "paper"))
    out = []
    for n in wavelets:
        srwnn = srwnn_approximator(int(n), net.gradient, start=start)
        if net.measures or net.inputs is not srwnn.inputs:  # keep the input map
            srwnn = srwnn.replace(inputs=net.inputs)
        out.append(design.replace(approximator=srwnn))
    return out


#: Lowest search bound: the log-scale search spans at most [1/MAX_GAIN, MAX_GAIN] (12
#: decades). ``--bounds k1=1e-300:1`` spent the budget on gains that are zero in effect and
#: "verified" K1 = 1.2e-297.
MIN_BOUND = 1.0 / MAX_GAIN


def parse_bounds(text: str | None, design: Design | None = None, where: str = "bounds"
                 ) -> dict[str, tuple[float, float]]:
    """:data:`BOUNDS` with the overrides of ``"k1=0.01:20,beta=0.1:1"`` applied.

    Each bound must be finite with ``MIN_BOUND <= low < high <= MAX_GAIN`` and, given the
    ``design``, name one of its searched gains (:func:`searched_gains`) and lie in that
    gain's valid range (the owner's validation: ControllerParams for K1, K2, lambda1,
    lambda2, beta; the modification for its settings).

    Raises
    ------
    ValueError
        Naming ``where`` and the entry: an unknown gain, a gain the design does not search,
        or bounds out of range.
    """
    bounds = dict(BOUNDS)
    searched = tuple(BOUNDS) if design is None else searched_gains(design)
    for item in (text or "").split(","):
        if not item.strip():
            continue
        name, _, rng = item.partition("=")
        name = name.strip()
        if name not in BOUNDS:
            raise ValueError(f"{where}: unknown gain {name!r} (one of {tuple(BOUNDS)})")
        if name not in searched:
            raise ValueError(f"{where}: {name} is not a gain of this design (modification "
                             f"{design.modification.name!r}; searched: {', '.join(searched)})")
        try:
            lo, hi = (float(v) for v in rng.split(":"))
        except ValueError:
            raise ValueError(f"{where}: {item.strip()!r} must read NAME=LOW:HIGH") from None
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
            raise ValueError(f"{where}: {name} needs finite 0 < low < high, got {lo!r}:{hi!r}")
        if lo < MIN_BOUND or hi > MAX_GAIN:
            raise ValueError(f"{where}: {name} must lie in [{MIN_BOUND:g}, {MAX_GAIN:g}] (a "
                             f"log-scale search of at most 12 decades), got {lo!r}:{hi!r}")
        for value in (lo, hi) if design is not None else ():
            try:
                design.replace(**{name: value})
            except ValueError as exc:
                raise ValueError(f"{where}: {name}={lo!r}:{hi!r} leaves the valid range "
                                 f"({exc})") from None
        bounds[name] = (lo, hi)
    return bounds


def to_unit(names: Sequence[str], values: Sequence[float],
            bounds: dict[str, tuple[float, float]] | None = None) -> np.ndarray:
    """Gains to the normalised coordinates ``u`` (log scale), clipped into [0, 1]."""
    bounds = BOUNDS if bounds is None else bounds
    out = []
    for n, v in zip(names, values, strict=True):
        lo, hi = bounds[n]
        out.append((math.log(max(v, lo)) - math.log(lo)) / (math.log(hi) - math.log(lo)))
    return np.clip(np.asarray(out), 0.0, 1.0)


def from_unit(names: Sequence[str], u: Sequence[float],
              bounds: dict[str, tuple[float, float]] | None = None) -> np.ndarray:
    """Normalised coordinates to gains, ``lo (hi / lo)^u`` with ``u`` clipped into [0, 1]."""
    bounds = BOUNDS if bounds is None else bounds
    u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
    lo = np.array([bounds[n][0] for n in names])
    hi = np.array([bounds[n][1] for n in names])
    g = np.clip(np.exp(np.log(lo) + u * (np.log(hi) - np.log(lo))), lo, hi)
    return np.where(u <= 0.0, lo, np.where(u >= 1.0, hi, g))  # the bounds exactly
