"""The one layout of the closed-loop state vector ``z`` and the start state of a run.

``z = [x (plant, n), A (n_A), mem (n_mem), theta_u (n_theta), vec(dmem_dA)]``; the last part
only in the recurrent gradient mode (column-major, as CasADi's ``vec``). The sizes are the
design's: the network's ``n_A`` and ``n_mem`` (for the strict-feedback law, its steps' stack,
whose memory also holds the DSC filters) and the law's ``n_theta`` (3 for the paper's
eq. (23), ``i + 1`` per approximated step for the strict-feedback law). Every consumer (the CasADi
rollout, the compiled C, python-control, the trajectory checks) slices ``z`` through this.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.networks.approximator import Approximator, srwnn_parameter_layout
from srwnn.symbolic.plants.model import N_THETA_U
from srwnn.symbolic.scenarios.catalog import Scenario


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
    n_theta : int
        Size of the robust-term weights ``theta_u`` (the law's).
    """

    n_A: int
    n_mem: int
    recurrent: bool
    n_x: int = 2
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
        return out

    @property
    def size(self) -> int:
        """Length of ``z``."""
        return max(sl.stop for sl in self.slices.values())

    def pack(
        self, x: np.ndarray, A: np.ndarray, mem: np.ndarray | None = None,
        theta_u: np.ndarray | None = None,
    ) -> np.ndarray:
        """Assemble ``z`` (zero memory, zero sensitivity and zero theta_u by default).

        Raises
        ------
        ValueError
            If a part has the wrong length (never broadcast) or is not finite.
        """
        z = np.zeros(self.size)
        sl = self.slices
        for key, val in (("x", x), ("A", A), ("mem", mem), ("theta_u", theta_u)):
            if val is None:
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
        """Split a symbolic ``z`` into ``[x, A, mem, theta_u]`` (plus the ``dmem_dA`` matrix)."""
        s = self.slices
        parts = [z[s["x"]], z[s["A"]], z[s["mem"]], z[s["theta_u"]]]
        if self.recurrent:
            parts.append(ca.reshape(z[s["dmem_dA"]], self.n_mem, self.n_A))
        return parts


def state_layout(design: Design) -> StateLayout:
    """The closed-loop state layout of ``design``."""
    design = require_design(design)
    net = design.approximator
    return StateLayout(net.n_A, net.n_mem, net.recurrent, design.plant.n_states,
                       design.law.n_theta(design))


def start_state(design: Design, scenario: Scenario, A: np.ndarray,
                theta_u: np.ndarray | None = None) -> np.ndarray:
    """``z0``: the plant's initial state (with the scenario's heading), ``A``, zero memory."""
    design = require_design(design)
    x0 = design.plant.initial_state(scenario.psi0, scenario.r0)
    return state_layout(design).pack(x0, A, theta_u=theta_u)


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


def state_names(design: Design) -> list[str]:
    """Name of each entry of ``z`` (:class:`StateLayout` order).

    ``x[i]`` (``psi``, ``r`` at the plant's ``heading_index``), ``A_hat[<weight>]``, ``mem[q]``,
    ``theta_u_hat[1..3]`` and, in the recurrent gradient mode, ``dmem_dA[q]``.
    """
    sl = state_layout(design)
    xs = [f"x[{i}]" for i in range(sl.n_x)]
    if design.plant.heading_index is not None:  # where psi and r sit, whatever the plant
        for i, name in zip(design.plant.heading_index, ("psi", "r"), strict=True):
            xs[i] = name
    names = [*xs, *(f"A_hat[{n}]" for n in weight_names(design.approximator)),
             *(f"mem[{q}]" for q in range(sl.n_mem)),
             *(f"theta_u_hat[{k}]" for k in range(1, sl.n_theta + 1))]
    names += [f"dmem_dA[{q}]" for q in range(sl.size - len(names))]
    return names
