"""Identification data: a simulated rudder zigzag on a plant, or a user's logged CSV.

The **zigzag** is the standard open-loop rudder test (docs/plants.md): the rudder is put to
``+rudder_deg``, and reversed each time the heading passes ``+-switch_deg`` from its start;
here sampled at the design's period (the switch happens at the first sample past the
threshold), the plant integrated by the same RK4 with the rudder held as every rollout
(:func:`srwnn.numeric.simulate.rollout.rk4_hold`), as one CasADi ``mapaccum`` graph. The
logged rudder is the *command*: an actuator's lag (the 6-DOF's 0.1 s) belongs to the fitted
dynamics. A run's ``measurement`` (heading-rate noise) may be applied to the logged ``r``.

A **CSV** has a header row naming four columns, in any order: ``time`` (or ``t``, s),
``heading`` (``psi``), ``yaw_rate`` (``r``), ``rudder`` (``delta``); angles in rad (or deg
with ``degrees=True``), one row per sample, times strictly increasing.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from srwnn.numeric.simulate.measurement import Measurement, as_measurement, noise_seed, read
from srwnn.numeric.simulate.measurement import start as measurement_start
from srwnn.numeric.simulate.rollout import require_plant, rk4_hold
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.validate import require_count, require_positive

#: Fewest samples a fit is run on.
MIN_SAMPLES = 20

#: Largest CSV read (rows): a day at 10 Hz.
MAX_ROWS = 864_000

#: Column names a CSV may use, by signal.
COLUMNS = {"t": ("time", "t"), "psi": ("heading", "psi"), "r": ("yaw_rate", "r"),
           "delta": ("rudder", "delta")}


@dataclass(frozen=True)
class IdentData:
    """Samples for a fit: times (s), heading (rad), yaw rate (rad/s), rudder command (rad).

    Raises
    ------
    ValueError
        Arrays of different lengths, fewer than :data:`MIN_SAMPLES`, a non-finite entry, or
        times not strictly increasing.
    """

    t: np.ndarray
    psi: np.ndarray
    r: np.ndarray
    delta: np.ndarray
    source: str = "data"

    def __post_init__(self) -> None:
        arrays = {k: np.asarray(getattr(self, k), dtype=float).reshape(-1)
                  for k in ("t", "psi", "r", "delta")}
        n = arrays["t"].size
        for k, v in arrays.items():
            if v.size != n:
                raise ValueError(f"{k} must have {n} samples (as t), got {v.size}")
            if not np.all(np.isfinite(v)):
                raise ValueError(f"{k} must be finite, got {v[~np.isfinite(v)][0]!r}")
            object.__setattr__(self, k, v)
        if n < MIN_SAMPLES:
            raise ValueError(f"a fit needs at least {MIN_SAMPLES} samples, got {n}")
        if not np.all(np.diff(arrays["t"]) > 0):
            raise ValueError("t must be strictly increasing")


def zigzag_data(plant: PlantModel, *, T: float = 0.1, rudder_deg: float = 10.0,
                switch_deg: float = 10.0, horizon: float = 200.0, substeps: int = 10,
                measurement: Measurement | None = None, seed: int = 0) -> IdentData:
    """The sampled rudder zigzag of ``plant`` (module docstring).

    Raises
    ------
    ValueError
        A non-positive argument, or a horizon of fewer than :data:`MIN_SAMPLES` samples.
    """
    plant = require_plant(plant)
    T, horizon = require_positive("T", T), require_positive("horizon", horizon)
    a = math.radians(require_positive("rudder_deg", rudder_deg))
    thr = math.radians(require_positive("switch_deg", switch_deg))
    substeps = require_count("substeps", substeps)
    meas = as_measurement(measurement)
    n = int(round(horizon / T))
    if n < MIN_SAMPLES:
        raise ValueError(f"horizon {horizon!r} s at T = {T!r} s gives {n} samples; at least "
                         f"{MIN_SAMPLES} are needed")
    nx = plant.n_states
    n_m = meas.n_states(2)
    z = ca.SX.sym("z", nx + 2 + n_m)  # plant, rudder sign, heading at the start, sensor
    t = ca.SX.sym("t")
    x, sign, psi0, ms = z[:nx], z[nx], z[nx + 1], z[nx + 2:]
    y = plant.heading(x)
    reading, ms_next = read(meas, y, ms)
    dpsi = y[0] - psi0
    flip = sign * dpsi >= thr  # past the threshold in the rudder's direction: reverse
    new_sign = ca.if_else(flip, -sign, sign)
    delta = new_sign * a
    x_next = rk4_hold(plant, x, delta, t, T, substeps, None)
    parts = [x_next, new_sign, psi0] + ([ms_next] if meas.active else [])
    f = ca.Function("zigzag_sample", [z, t], [ca.vertcat(*parts),
                                              ca.vertcat(t, reading[0], reading[1], delta)])
    x0 = np.asarray(plant.x0, dtype=float)
    y0 = np.asarray(plant.heading(x0), dtype=float).reshape(-1)
    noise = noise_seed(int(seed)) if meas.noise_r > 0 else None
    z0 = np.r_[x0, 1.0, y0[0], measurement_start(meas, y0, noise)]
    times = np.arange(n) * T
    _, LOG = f.mapaccum("zigzag", n)(z0, times[None, :])
    LOG = np.asarray(LOG, dtype=float)
    return IdentData(t=LOG[0], psi=LOG[1], r=LOG[2], delta=LOG[3],
                     source=f"zigzag {rudder_deg:g}/{switch_deg:g} deg on {plant.name}, "
                            f"{horizon:g} s at T = {T:g} s")


def read_csv(path: str | Path, *, degrees: bool = False) -> IdentData:
    """The samples of a logged CSV (module docstring).

    Raises
    ------
    ValueError
        Naming the file: no header with the four columns, a value that is not a number,
        too many rows, or data :class:`IdentData` refuses.
    """
    where = f"--csv {path}"
    try:
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{where}: cannot read it ({exc})") from None
    if not rows:
        raise ValueError(f"{where}: empty")
    header = [h.strip().lower() for h in rows[0]]
    index = {}
    for sig, names in COLUMNS.items():
        found = [i for i, h in enumerate(header) if h in names]
        if not found:
            raise ValueError(f"{where}: no column for {sig} (header must name one of "
                             f"{', '.join(names)}); header: {rows[0]!r}")
        index[sig] = found[0]
    body = rows[1:]
    if len(body) > MAX_ROWS:
        raise ValueError(f"{where}: {len(body)} rows; at most {MAX_ROWS} are read")
    cols: dict[str, list[float]] = {k: [] for k in COLUMNS}
    for line, row in enumerate(body, start=2):
        if not any(c.strip() for c in row):
            continue
        for sig, i in index.items():
            try:
                cols[sig].append(float(row[i]))
            except (IndexError, ValueError):
                raise ValueError(f"{where}: line {line}: {sig} is not a number: "
                                 f"{row[i] if i < len(row) else ''!r}") from None
    scale = math.pi / 180 if degrees else 1.0
    try:
        return IdentData(t=np.array(cols["t"]), psi=np.array(cols["psi"]) * scale,
                         r=np.array(cols["r"]) * scale, delta=np.array(cols["delta"]) * scale,
                         source=f"CSV {path}")
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None


__all__ = ["COLUMNS", "MAX_ROWS", "MIN_SAMPLES", "IdentData", "read_csv", "zigzag_data"]
