"""Held-out plants: named families of perturbed REMUS 100 plants (issue 17, item 1).

An adaptive controller earns its place when the vehicle is not the model. A family is a
seeded draw of ``size`` plants around a library plant; member ``i`` of family seed ``K``
is drawn from ``numpy.random.SeedSequence([K, i])`` (so a family's first members do not
depend on its size). Each member draws:

- every hydrodynamic coefficient of Prestero's table scaled by its own factor in
  ``[0.8, 1.2]`` (added mass, damping, lift, stern plane); the added-mass cross terms follow
  the added mass they are made of (``X_wq = Z_wdot``, ``X_vr = -Y_vdot``, ... as Prestero
  forms them, and the mass matrix stays symmetric: ``M_wdot = Z_qdot``, ``N_vdot = Y_rdot``),
  so the added-mass forces still do no work;
- the rudder effectiveness (``Y_uudr`` and ``N_uudr`` together) scaled in ``[0.7, 1.3]``;
- the rudder actuator's time constant in ``[0.05, 0.3]`` s (the sway-yaw family adds a
  first-order actuator, which its nominal model does not have);
- a constant current of speed ``[0, 0.3]`` m/s from a direction in ``(-pi, pi]`` (6-DOF
  only; the sway-yaw model has no position, on which alone a constant irrotational current
  acts);
- the forward speed in ``[1.0, 2.0]`` m/s: the 6-DOF's propeller thrust is set so that it
  balances the member's surge drag at that speed (``X_prop = -X_uu U^2``, the torque
  ``K_prop`` scaled with the thrust); the sway-yaw family holds the surge at it.

Heading-rate sensor noise and one sample of delay are measurement effects of the sampled
loop, not of the plant (:mod:`srwnn.numeric.simulate.measurement`); a family states the
defaults its runs use (:attr:`PlantFamily.noise_r`, :attr:`PlantFamily.delay`).

So that one compiled rollout serves every member, a family is one *parametric* plant: the
state is ``[physical state, parameters]``, the parameters (the drawn coefficients, the
inverse mass matrix computed from the member's added mass, the actuator's time constant,
the current) are state entries with zero rate, and member ``i`` is its start state
:meth:`PlantFamily.member_state` (the member's straight, level trim for the 6-DOF). The
controller's nominal model is the library plant's: what the design and the baselines are
told does not change with the member.

Registry: :data:`FAMILIES`; :func:`get_family`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.plants.family_draws import (
    DERIVED,
    INDEPENDENT,
    RANGES,
    SWAY_YAW_KEYS,
    VEHICLE,
    draw_member,
    member_coefficients,
)
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.remus6dof import (
    PSI_INDEX,
    R_INDEX,
    RUDDER_LIMIT,
    STATE_NAMES,
    DepthLoop,
    mass_matrix,
    remus_6dof_plant,
    six_dof_rate,
    straight_trim,
)
from srwnn.symbolic.plants.remus_coefficients import PRESTERO, remus_coefficients
from srwnn.symbolic.plants.sway_yaw import (
    compass_heading,
    sway_yaw_forces,
    sway_yaw_mass,
    sway_yaw_plant,
)
from srwnn.symbolic.validate import require_count

#: The measurement a family's runs use unless told otherwise: heading-rate noise (rad/s, a
#: low-cost MEMS gyro on a vibrating hull: 0.57 deg/s) and one sample of delay.
FAMILY_NOISE_R = 0.01
FAMILY_DELAY = 1

#: Largest family (members are Newton trims: a typo of 10^6 is not a study).
MAX_FAMILY_SIZE = 1000

@dataclass(frozen=True, eq=False)
class PlantFamily:
    """A named family of perturbed plants (module docstring).

    Attributes
    ----------
    name : str
    size, seed : int
    plant : PlantModel
        The parametric plant ``x = [physical, parameters]``, with the library plant's
        nominal model.
    nominal : PlantModel
        The library plant the family is drawn around (what designs are built on).
    n_physical : int
        Entries of the physical state at the start of ``x``.
    parameters : tuple of str
        Names of the parameter entries after it.
    draws : tuple of dict
        Each member's drawn factors (JSON-friendly).
    states : tuple of numpy.ndarray
        Each member's start state (physical and parameters).
    noise_r, delay : float, int
        The measurement the family's runs use by default.
    """

    name: str
    size: int
    seed: int
    plant: PlantModel
    nominal: PlantModel
    n_physical: int
    parameters: tuple[str, ...]
    draws: tuple[dict, ...]
    states: tuple[np.ndarray, ...]
    noise_r: float = FAMILY_NOISE_R
    delay: int = FAMILY_DELAY

    def member_state(self, index: int) -> np.ndarray:
        """The start state of member ``index`` (a copy).

        Raises
        ------
        ValueError
            For an index outside the family.
        """
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not (
                0 <= index < self.size):
            raise ValueError(f"member must be an index in [0, {self.size}), got {index!r}")
        return self.states[int(index)].copy()

    def describe(self) -> dict[str, object]:
        """JSON-friendly: the name, size, seed, ranges, measurement and every member's draw."""
        return {"name": self.name, "size": self.size, "seed": self.seed,
                "around": self.nominal.name, "ranges": {k: list(v) for k, v in RANGES.items()},
                "measurement": {"noise_r_rad_s": self.noise_r, "delay_samples": self.delay},
                "members": [dict(d) for d in self.draws]}


def _augmented(name: str, kind: str, n: int, params: tuple[str, ...],
               rate: Callable[[ca.SX, ca.SX, dict[str, ca.SX]], ca.SX], nominal: PlantModel,
               heading_index: tuple[int, int], state_names: tuple[str, ...]) -> PlantModel:
    """A plant of state ``[physical (n), parameters]`` whose parameters have zero rate."""
    x = ca.SX.sym("x", n + len(params))
    delta, t = ca.SX.sym("delta"), ca.SX.sym("t")
    p = {k: x[n + i] for i, k in enumerate(params)}
    rhs = ca.Function("rhs", [x, delta, t],
                      [ca.vertcat(rate(x[:n], delta, p), ca.SX.zeros(len(params)))],
                      ["x", "delta", "t"], ["x_dot"])
    heading = compass_heading(x, heading_index[0], heading_index[1], False)
    g = np.zeros(n + len(params))
    g[heading_index[1]] = 1.0
    x0 = np.zeros(n + len(params))
    return PlantModel(rhs=rhs, heading=heading, nominal_F=nominal.nominal_F,
                      nominal_B=nominal.nominal_B, x0=tuple(x0), name=name,
                      disturbance_input=tuple(g), heading_index=heading_index,
                      wrap_heading=True, kind=kind, options={"family": name},
                      state_names=(*state_names, *(f"p[{k}]" for k in params)))


def _minv_entries(c: Mapping[str, float]) -> np.ndarray:
    return np.linalg.inv(mass_matrix(c))


@functools.cache
def six_dof_parametric() -> tuple[PlantModel, tuple[str, ...], tuple[tuple[int, int], ...]]:
    """The 6-DOF family's parametric plant, its parameter names and the pattern of the
    inverse mass matrix's nonzeros."""
    nominal = remus_6dof_plant()
    pattern = tuple((i, j) for i in range(6) for j in range(6)
                    if abs(_minv_entries(remus_coefficients())[i, j]) > 0)
    coef = tuple(k for k in PRESTERO if k not in VEHICLE)
    params = (*coef, *(f"Minv_{i}{j}" for i, j in pattern), "actuator_tau", "current_n",
              "current_e")
    base = remus_coefficients()

    def rate(x: ca.SX, delta: ca.SX, p: dict[str, ca.SX]) -> ca.SX:
        c = {**base, **{k: p[k] for k in coef}}
        Minv = ca.SX.zeros(6, 6)
        for i, j in pattern:
            Minv[i, j] = p[f"Minv_{i}{j}"]
        return six_dof_rate(c, Minv, x, delta, current_ned=(p["current_n"], p["current_e"]),
                            loop=DepthLoop(), rudder_limit=RUDDER_LIMIT,
                            tau=p["actuator_tau"])

    plant = _augmented("6dof (perturbed family)", "remus-6dof-family", 13, params, rate,
                       nominal, (PSI_INDEX, R_INDEX), STATE_NAMES)
    return plant, params, pattern


def six_dof_member_state(draw: dict[str, object]) -> np.ndarray:
    """The start state (the member's trim, then its parameters) of a 6-DOF member's draw;
    the trim's figures are written into ``draw["trim"]``."""
    _, params, pattern = six_dof_parametric()
    c = member_coefficients(draw)
    minv = _minv_entries({**remus_coefficients(), **c})
    values = {k: c[k] for k in PRESTERO if k not in VEHICLE}
    values.update({f"Minv_{i}{j}": float(minv[i, j]) for i, j in pattern})
    speed, direction = float(draw["current_speed"]), float(draw["current_direction"])
    values.update(actuator_tau=float(draw["actuator_tau"]),
                  current_n=speed * math.cos(direction), current_e=speed * math.sin(direction))
    p = np.array([values[k] for k in params])
    # the member's straight, level trim (Newton on its own 13-state model)
    plant, _, _ = six_dof_parametric()
    x, d, t = ca.SX.sym("x", 13), ca.SX.sym("d"), ca.SX.sym("t")
    member = ca.Function("rhs", [x, d, t], [plant.rhs(ca.vertcat(x, p), d, t)[:13]])
    trim, residual = straight_trim(member, float(draw["speed"]))
    if not (residual < 1e-8 and abs(trim[9]) < 1.0 and abs(trim[10]) < 1.0):
        trim = np.r_[float(draw["speed"]), np.zeros(12)]  # no sensible trim: level
    draw["trim"] = {"u": float(trim[0]), "residual": float(residual),
                    "roll_deg": math.degrees(trim[9]), "pitch_deg": math.degrees(trim[10]),
                    "rudder_deg": math.degrees(trim[12])}
    return np.r_[trim, p]


def _check(size: object, seed: object) -> tuple[int, int]:
    size = require_count("family_size", size)
    if size > MAX_FAMILY_SIZE:
        raise ValueError(f"family_size must be at most {MAX_FAMILY_SIZE}, got {size!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"family_seed must be an integer >= 0, got {seed!r}")
    return size, int(seed)


@functools.lru_cache(maxsize=16)
def remus_6dof_family(size: int = 20, seed: int = 0) -> PlantFamily:
    """The family ``remus-6dof-perturbed``: ``size`` perturbed 6-DOF REMUS 100s (module
    docstring), member ``i`` from ``SeedSequence([seed, i])``.

    Raises
    ------
    ValueError
        Naming ``family_size`` or ``family_seed``.
    """
    size, seed = _check(size, seed)
    plant, params, _ = six_dof_parametric()
    draws, states = [], []
    for i in range(size):
        draw = draw_member(seed, i, INDEPENDENT)
        states.append(six_dof_member_state(draw))
        draws.append(draw)
    return PlantFamily(name="remus-6dof-perturbed", size=size, seed=seed, plant=plant,
                       nominal=remus_6dof_plant(), n_physical=13, parameters=params,
                       draws=tuple(draws), states=tuple(states))


@functools.cache
def sway_yaw_parametric() -> tuple[PlantModel, tuple[str, ...]]:
    """The sway-yaw family's parametric plant and its parameter names."""
    nominal = sway_yaw_plant()
    params = (*SWAY_YAW_KEYS, "Y_uudr", "N_uudr", "Minv_00", "Minv_01", "Minv_10", "Minv_11",
              "u0", "actuator_tau")
    base = remus_coefficients()

    def rate(x: ca.SX, delta: ca.SX, p: dict[str, ca.SX]) -> ca.SX:
        c = {**base, **{k: p[k] for k in (*SWAY_YAW_KEYS, "Y_uudr", "N_uudr")}}
        v, r, act = x[0], x[1], x[3]
        Y, N = sway_yaw_forces(c, p["u0"], v, r, -act)  # dr = -delta_act
        acc = ca.vertcat(p["Minv_00"] * Y + p["Minv_01"] * N,
                         p["Minv_10"] * Y + p["Minv_11"] * N)
        return ca.vertcat(acc, r, (delta - act) / p["actuator_tau"])

    plant = _augmented("sway-yaw (perturbed family)", "sway-yaw-family", 4, params, rate,
                       nominal, (2, 1), ("v", "r", "psi", "delta_act"))
    return plant, params


@functools.lru_cache(maxsize=16)
def sway_yaw_family(size: int = 20, seed: int = 0) -> PlantFamily:
    """The family ``sway-yaw-perturbed``: ``size`` perturbed sway-yaw REMUS 100s with a
    first-order rudder actuator (module docstring; no current).

    Raises
    ------
    ValueError
        Naming ``family_size`` or ``family_seed``.
    """
    size, seed = _check(size, seed)
    plant, params = sway_yaw_parametric()
    keys = tuple(k for k in SWAY_YAW_KEYS if k not in DERIVED)
    draws, states = [], []
    for i in range(size):
        draw = draw_member(seed, i, keys, current=False)
        c = member_coefficients(draw)
        minv = np.linalg.inv(sway_yaw_mass({**remus_coefficients(), **c}))
        values = {**{k: c[k] for k in (*SWAY_YAW_KEYS, "Y_uudr", "N_uudr")},
                  "Minv_00": minv[0, 0], "Minv_01": minv[0, 1], "Minv_10": minv[1, 0],
                  "Minv_11": minv[1, 1], "u0": float(draw["speed"]),
                  "actuator_tau": float(draw["actuator_tau"])}
        states.append(np.r_[np.zeros(4), [float(values[k]) for k in params]])
        draws.append(draw)
    return PlantFamily(name="sway-yaw-perturbed", size=size, seed=seed, plant=plant,
                       nominal=sway_yaw_plant(), n_physical=4, parameters=params,
                       draws=tuple(draws), states=tuple(states))


#: The registry: family name -> factory ``(size, seed) -> PlantFamily``, and the library
#: plant each is drawn around.
FAMILIES: dict[str, Callable[..., PlantFamily]] = {
    "remus-6dof-perturbed": remus_6dof_family,
    "sway-yaw-perturbed": sway_yaw_family,
}
FAMILY_PLANTS: dict[str, str] = {"remus-6dof-perturbed": "6dof",
                                 "sway-yaw-perturbed": "sway-yaw"}


def get_family(name: str, size: int = 20, seed: int = 0) -> PlantFamily:
    """The family ``name`` (:data:`FAMILIES`) of ``size`` members drawn from ``seed``.

    Raises
    ------
    ValueError
        An unknown name, a bad size or seed.
    """
    if name not in FAMILIES:
        raise ValueError(f"plant family must be one of {tuple(FAMILIES)}, got {name!r}")
    return FAMILIES[name](*_check(size, seed))


__all__ = ["FAMILIES", "FAMILY_DELAY", "FAMILY_NOISE_R", "FAMILY_PLANTS", "MAX_FAMILY_SIZE",
           "PlantFamily", "get_family", "remus_6dof_family", "six_dof_member_state",
           "six_dof_parametric", "sway_yaw_family", "sway_yaw_parametric"]
