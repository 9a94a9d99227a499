"""The plant of a design: the actual dynamics to simulate and the nominal yaw model of eq. (24).

:class:`PlantModel` holds CasADi Functions for any state size; the REMUS 100 yaw plant of the
paper is :func:`remus_yaw_plant`. A :class:`srwnn.symbolic.design.Design` holds one.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import casadi as ca
import numpy as np

from srwnn.symbolic.validate import finite_vector, require_function

#: What the controller measures: heading psi (rad) and yaw rate r (rad/s).
N_HEADING = 2

#: Number of entries of the bounding regressor Lambda_u = [1, |psi|, |r|] (eq. 23).
N_THETA_U = 3


@dataclass(frozen=True, eq=False)
class PlantModel:
    """An actual plant to simulate and the nominal yaw model the control law uses.

    Parameters
    ----------
    rhs : casadi.Function
        ``(x[n], delta, t) -> x_dot[n]``: the plant, for any state size ``n``.
    heading : casadi.Function
        ``x[n] -> [psi, r]``: what the controller measures.
    nominal_F, nominal_B : casadi.Function
        ``[psi, r] -> scalar``: the known drift F_bar and rudder gain B_bar of eq. (5) that
        eq. (24) uses (``r_dot = F_bar + B_bar delta + Omega``).
    x0 : sequence of float
        Initial state (length ``n``).
    name : str
        Label for reports.
    disturbance_input : sequence of float, optional
        Where a yaw-acceleration disturbance ``d`` enters ``x_dot`` (``x_dot += g d``);
        by default the yaw-rate row of ``heading`` when it is a plain selection of ``x``.
    heading_index : tuple of int, optional
        Entries of ``x`` holding ``psi`` and ``r``, where a scenario's initial heading and
        yaw rate are written; ``None``: the scenario's values are not written (``x0`` is
        used as it is).
    wrap_heading : bool
        Whether heading errors are wrapped to (-pi, pi] for this plant (the paper's plant
        keeps the unwrapped error).
    kind : str
        What plant this is, for the checks' declarations of what they apply to
        (``"remus-yaw"``, ``"sway-yaw"``, ``"remus-6dof"``, ``"matched"``; ``"user"`` by
        default). The one test of "is this the paper's plant" is ``kind == "remus-yaw"``.
    options : mapping
        The options it was built with, for reports (``{"split": "linear"}`` for REMUS yaw).
    state_names : tuple of str
        A name for each state entry (``("v", "r", "psi")`` for sway-yaw), so that a
        controller can measure one by name (:meth:`state_index`); empty if unnamed.

    Raises
    ------
    ValueError
        Naming the field, if a Function has the wrong signature or sizes, or ``x0`` is not
        ``n`` finite numbers.
    """

    rhs: ca.Function
    heading: ca.Function
    nominal_F: ca.Function
    nominal_B: ca.Function
    x0: tuple[float, ...]
    name: str = "plant"
    disturbance_input: tuple[float, ...] | None = None
    heading_index: tuple[int, int] | None = None
    wrap_heading: bool = False
    kind: str = "user"
    options: Mapping[str, object] = field(default_factory=dict)
    state_names: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        rhs = require_function("rhs", self.rhs, 3, 1)
        n = rhs.numel_in(0)
        if rhs.numel_in(1) != 1 or rhs.numel_in(2) != 1:
            raise ValueError(
                f"rhs inputs delta and t must be scalars, got {rhs.numel_in(1)} and "
                f"{rhs.numel_in(2)} entries"
            )
        if rhs.numel_out(0) != n:
            raise ValueError(f"rhs must return {n} entries (the state size), got "
                             f"{rhs.numel_out(0)}")
        hd = require_function("heading", self.heading, 1, 1)
        if hd.numel_in(0) != n or hd.numel_out(0) != N_HEADING:
            raise ValueError(
                f"heading must map the {n}-state to [psi, r], got {hd.numel_in(0)} -> "
                f"{hd.numel_out(0)}"
            )
        for name in ("nominal_F", "nominal_B"):
            f = require_function(name, getattr(self, name), 1, 1)
            if f.numel_in(0) != N_HEADING or f.numel_out(0) != 1:
                raise ValueError(
                    f"{name} must map [psi, r] to a scalar, got {f.numel_in(0)} -> "
                    f"{f.numel_out(0)}"
                )
        object.__setattr__(self, "x0", finite_vector("x0", self.x0, n))
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")
        if not isinstance(self.kind, str) or not self.kind:
            raise ValueError(f"kind must be a non-empty string, got {self.kind!r}")
        if not isinstance(self.options, Mapping):
            raise ValueError(f"options must be a mapping, got {self.options!r}")
        object.__setattr__(self, "options", MappingProxyType(dict(self.options)))
        if self.disturbance_input is not None:
            object.__setattr__(self, "disturbance_input",
                               finite_vector("disturbance_input", self.disturbance_input, n))
        if self.heading_index is not None:
            idx = tuple(self.heading_index)
            if len(idx) != 2 or not all(
                    isinstance(i, (int, np.integer)) and 0 <= i < n for i in idx):
                raise ValueError(f"heading_index must be two indices into the {n}-state, "
                                 f"got {self.heading_index!r}")
            object.__setattr__(self, "heading_index", tuple(int(i) for i in idx))
        names = tuple(self.state_names)
        if names and (len(names) != n or not all(isinstance(v, str) and v for v in names)
                      or len(set(names)) != n):
            raise ValueError(f"state_names must be {n} distinct names (one per state entry), "
                             f"got {self.state_names!r}")
        object.__setattr__(self, "state_names", names)

    def state_index(self, name: str) -> int:
        """The entry of ``x`` named ``name``.

        Raises
        ------
        ValueError
            If the plant does not name its states, or has no entry ``name``.
        """
        if name not in self.state_names:
            raise ValueError(f"plant {self.name!r} has no state named {name!r} (state_names: "
                             f"{', '.join(self.state_names) or 'none given'})")
        return self.state_names.index(name)

    @property
    def n_states(self) -> int:
        """Length ``n`` of the plant state."""
        return self.rhs.numel_in(0)

    @functools.cached_property
    def _disturbance_column(self) -> np.ndarray:
        """The column ``g`` with which a yaw-acceleration disturbance enters ``x_dot``.

        Derived once per plant (cached): the rollouts ask for it at every RK4 stage.

        Raises
        ------
        ValueError
            If none was given and ``heading``'s yaw rate is not one entry of ``x``.
        """
        if self.disturbance_input is not None:
            return np.asarray(self.disturbance_input)
        x = ca.SX.sym("x", self.n_states)
        J = ca.jacobian(self.heading(x)[1], x)
        g = None if ca.depends_on(J, x) else np.asarray(ca.evalf(J)).reshape(-1)
        if g is None or np.count_nonzero(g) != 1 or g[np.flatnonzero(g)[0]] != 1.0:
            raise ValueError(
                f"disturbance_input must be given for plant {self.name!r}: its yaw rate is "
                "not one entry of the state"
            )
        return g

    def disturbance_gain(self) -> np.ndarray:
        """The column ``g`` with which a yaw-acceleration disturbance enters ``x_dot``.

        Raises
        ------
        ValueError
            If none was given and ``heading``'s yaw rate is not one entry of ``x``.
        """
        return self._disturbance_column.copy()

    def initial_state(self, psi0: float | None = None, r0: float | None = None) -> np.ndarray:
        """``x0`` with a scenario's initial heading and yaw rate written where they sit."""
        x = np.array(self.x0, dtype=float)
        if self.heading_index is not None:
            if psi0 is not None:
                x[self.heading_index[0]] = psi0
            if r0 is not None:
                x[self.heading_index[1]] = r0
        return x

    def replace(self, **changes: object) -> PlantModel:
        """Return a copy with ``changes`` applied (and validated)."""
        return dataclasses.replace(self, **changes)

    def describe(self) -> dict[str, object]:
        """JSON-friendly description."""
        out = {"name": self.name, "kind": self.kind, "n_states": self.n_states,
               "x0": list(self.x0), "wrap_heading": self.wrap_heading,
               "options": {k: v for k, v in self.options.items()}}
        if self.state_names:  # named only where given: unnamed plants keep their description
            out["state_names"] = list(self.state_names)
        return out


def yaw_plant_model(actual: object, nominal: object, *, name: str = "remus-yaw",
                    x0: Sequence[float] = (0.0, 0.0), kind: str = "user",
                    options: Mapping[str, object] | None = None) -> PlantModel:
    """A :class:`PlantModel` of the yaw-only model ``x = [psi, r]`` (eqs. 2-3).

    Parameters
    ----------
    actual, nominal : YawModel
        The simulated model and the one the control law knows (F_bar, B_bar).
    """
    x = ca.SX.sym("x", N_HEADING)
    delta = ca.SX.sym("delta")
    t = ca.SX.sym("t")
    r = x[1]
    rhs = ca.Function("rhs", [x, delta, t], [ca.vertcat(r, actual.F(r) + actual.b * delta)],
                      ["x", "delta", "t"], ["x_dot"])
    heading = ca.Function("heading", [x], [x], ["x"], ["heading"])
    y = ca.SX.sym("y", N_HEADING)
    nominal_F = ca.Function("nominal_F", [y], [nominal.F(y[1])], ["heading"], ["F_bar"])
    nominal_B = ca.Function("nominal_B", [y], [ca.SX(nominal.b)], ["heading"], ["B_bar"])
    return PlantModel(rhs=rhs, heading=heading, nominal_F=nominal_F, nominal_B=nominal_B,
                      x0=tuple(x0), name=name, disturbance_input=(0.0, 1.0),
                      heading_index=(0, 1), kind=kind, options=options or {})
