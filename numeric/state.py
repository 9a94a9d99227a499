"""The one layout of the closed-loop state vector ``z`` and the start state of a run.

``z = [x (plant, n), A (n_A), mem (n_mem), theta_u (n_theta), vec(dmem_dA), aux, meas]``:
``vec(dmem_dA)`` only in the recurrent gradient mode (column-major, as CasADi's ``vec``),
``aux`` only for a controller with states of its own (the command filter and the
compensating signals of command-filtered backstepping, the integral of the augmented error,
the previous rudder command: :func:`srwnn.symbolic.controller.aux_names`), ``meas`` only for a
run whose measurement is delayed or noisy (:mod:`srwnn.numeric.simulate.measurement`). A
design without them has the layout it always had. The sizes are the design's: the network's
``n_A`` and ``n_mem`` (for the strict-feedback law, its steps' stack, whose memory also
holds the DSC filters) and the law's ``n_theta`` (3 for the paper's eq. (23), ``i + 1`` per
approximated step for the strict-feedback law). Every consumer (the CasADi rollout, the
compiled C, python-control, the trajectory checks) slices ``z`` through this.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.numeric.simulate.measurement import Measurement, as_measurement
from srwnn.numeric.simulate.measurement import start as measurement_start
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.signals import (
    aux_names,
    aux_start,
    measured_names,
    measured_signals,
)
from srwnn.symbolic.networks.approximator import Approximator, srwnn_parameter_layout
from srwnn.symbolic.plants.model import N_THETA_U
from srwnn.symbolic.scenarios.catalog import Scenario

#: Name of the noise generator's state in ``z``: an integer in [1, 2^31 - 2] by design, so
#: the divergence checks (a magnitude above 1e8) pass it by.
RNG_STATE = "meas[rng]"


@dataclass(frozen=True)
class StateLayout:
    """Where each part of the closed-loop state vector ``z`` sits.

    Parameters
    ----------
    n_A, n_mem : int
        Sizes of the network's weights and memory.
    recurrent : bool
        Whether ``vec(dmem_dA)`` is carried.
    n_x : int
        Size of the plant state (2 for the yaw plant ``[psi, r]``).
    n_aux : int
        Size of the controller's own states (0 for the paper's law).
    n_meas : int
        Size of the run's measurement state (0 for an exact measurement).
    n_theta : int
        Size of the robust-term weights ``theta_u`` (the law's).
    """

    n_A: int
    n_mem: int
    recurrent: bool
    n_x: int = 2
    n_aux: int = 0
    n_meas: int = 0
    n_theta: int = N_THETA_U

    @property
    def slices(self) -> dict[str, slice]:
        """Slice of ``z`` per part."""
        i = self.n_x
        out = {"x": slice(0, i), "A": slice(i, i + self.n_A)}
        i += self.n_A
        out["mem"] = slice(i, i + self.n_mem)
        i += self.n_mem
        out["theta_u"] = slice(i, i + self.n_theta)
        i += self.n_theta
        if self.recurrent:
            out["dmem_dA"] = slice(i, i + self.n_mem * self.n_A)
            i += self.n_mem * self.n_A
        if self.n_aux:
            out["aux"] = slice(i, i + self.n_aux)
            i += self.n_aux
        if self.n_meas:
            out["meas"] = slice(i, i + self.n_meas)
        return out

    @property
    def size(self) -> int:
        """Length of ``z``."""
        return max(sl.stop for sl in self.slices.values())

    def pack(
        self, x: np.ndarray, A: np.ndarray, mem: np.ndarray | None = None,
        theta_u: np.ndarray | None = None, aux: np.ndarray | None = None,
        meas: np.ndarray | None = None,
    ) -> np.ndarray:
        """Assemble ``z`` (zero memory, sensitivity, theta_u, aux and meas by default).

        Raises
        ------
        ValueError
            If a part has the wrong length (never broadcast) or is not finite.
        """
        z = np.zeros(self.size)
        sl = self.slices
        for key, val in (("x", x), ("A", A), ("mem", mem), ("theta_u", theta_u), ("aux", aux),
                         ("meas", meas)):
            if val is None:
                continue
            if key not in sl:  # a part this layout does not have: only empty is accepted
                if np.size(val):
                    raise ValueError(f"{key} must be empty for this layout, got "
                                     f"{np.size(val)} entries")
                continue
            arr = np.asarray(val, dtype=float).reshape(-1)
            if arr.size != sl[key].stop - sl[key].start:
                raise ValueError(
                    f"{key} must have {sl[key].stop - sl[key].start} entries, got {arr.size}"
                )
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"{key} must be finite, got {arr.tolist()!r}")
            z[sl[key]] = arr
        return z

    def unpack(self, z: ca.SX) -> list[ca.SX]:
        """Split a symbolic ``z`` into the controller's parts: ``[x, A, mem, theta_u]``, plus
        the ``dmem_dA`` matrix (recurrent) and ``aux`` (a controller with states), in the
        order the controller Functions take them; ``meas`` is the loop's (:meth:`part`)."""
        s = self.slices
        parts = [z[s["x"]], z[s["A"]], z[s["mem"]], z[s["theta_u"]]]
        if self.recurrent:
            parts.append(ca.reshape(z[s["dmem_dA"]], self.n_mem, self.n_A))
        if self.n_aux:
            parts.append(z[s["aux"]])
        return parts

    def part(self, z: ca.SX, name: str) -> ca.SX:
        """The part ``name`` of ``z`` (an empty column if the layout has none)."""
        sl = self.slices.get(name)
        return ca.SX(0, 1) if sl is None else z[sl]


def state_layout(design: Design, measurement: Measurement | None = None) -> StateLayout:
    """The closed-loop state layout of ``design`` (and of a run's ``measurement``)."""
    design = require_design(design)
    net = design.approximator
    meas = as_measurement(measurement)
    return StateLayout(net.n_A, net.n_mem, net.recurrent, design.plant.n_states,
                       len(aux_names(design)), meas.n_states(design.law.n_measured(design)),
                       design.law.n_theta(design))


def start_state(design: Design, scenario: Scenario, A: np.ndarray,
                theta_u: np.ndarray | None = None, *, measurement: Measurement | None = None,
                noise_seed: float | None = None, x0: np.ndarray | None = None) -> np.ndarray:
    """``z0``: the plant's initial state (with the scenario's heading), ``A``, zero memory.

    Parameters
    ----------
    measurement : Measurement, optional
        The run's sensor effects; their state starts at the start state's reading and
        ``noise_seed``.
    x0 : numpy.ndarray, optional
        The plant state to start from instead of the plant's own (a member of a plant
        family, :mod:`srwnn.symbolic.plants.families`); the scenario's heading is written in.
    """
    design = require_design(design)
    plant = design.plant
    if x0 is None:
        x = plant.initial_state(scenario.psi0, scenario.r0)
    else:
        x = np.array(x0, dtype=float).reshape(-1)
        if x.size != plant.n_states:
            raise ValueError(f"x0 must have {plant.n_states} entries, got {x.size}")
        if plant.heading_index is not None:
            x[plant.heading_index[0]], x[plant.heading_index[1]] = scenario.psi0, scenario.r0
    meas = as_measurement(measurement)
    layout = state_layout(design, meas)
    y0 = np.asarray(measured_signals(design)(x), dtype=float).reshape(-1)
    return layout.pack(x, A, theta_u=theta_u, aux=aux_start(design, y0),
                       meas=measurement_start(meas, y0, noise_seed))


def weight_names(approximator: Approximator) -> list[str]:
    """Name of each adapted weight: the SRWNN's eq. (9) names, else the indices.

    Names only (CSV columns, the entry a divergence names): the SRWNN declares its layout
    (:func:`srwnn.symbolic.networks.approximator.srwnn_parameter_layout`), another network
    has none.
    """
    if approximator.family == "srwnn":
        return srwnn_parameter_layout(approximator).names()
    if approximator.labels:  # a network that names its weights (the strict-feedback steps)
        return list(approximator.labels)
    return [str(i) for i in range(approximator.n_A)]


def state_names(design: Design, measurement: Measurement | None = None) -> list[str]:
    """Name of each entry of ``z`` (:class:`StateLayout` order).

    ``x[i]`` (``psi``, ``r`` at the plant's ``heading_index``), ``A_hat[<weight>]``, ``mem[q]``,
    ``theta_u_hat[1..3]``, in the recurrent gradient mode ``dmem_dA[q]``, the controller's own
    states ``aux[<name>]`` and the run's measurement state ``meas[q]``.
    """
    sl = state_layout(design, measurement)
    xs = [f"x[{i}]" for i in range(sl.n_x)]
    if design.plant.heading_index is not None:  # where psi and r sit, whatever the plant
        for i, name in zip(design.plant.heading_index, ("psi", "r"), strict=True):
            xs[i] = name
    names = [*xs, *(f"A_hat[{n}]" for n in weight_names(design.approximator)),
             *(f"mem[{q}]" for q in range(sl.n_mem)),
             *(f"theta_u_hat[{k}]" for k in range(1, sl.n_theta + 1))]
    if sl.recurrent:
        names += [f"dmem_dA[{q}]" for q in range(sl.n_mem * sl.n_A)]
    names += [f"aux[{n}]" for n in aux_names(design)]
    meas = as_measurement(measurement)
    if meas.delay:
        names += [f"meas[{n}]" for n in ("psi", "r", *measured_names(design))]
    if meas.noise_r > 0:
        names.append(RNG_STATE)
    return names
