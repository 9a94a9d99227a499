"""The sampled-data closed loop as CasADi graphs: one sample, and N samples by ``mapaccum``.

One sample: the controller reads the state at ``t_n``, the rudder command is held (zero-order
hold) while the plant is integrated over ``[t_n, t_n + T]`` by ``substeps`` fixed RK4 steps.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.controller import N_INPUTS, controller_graph, controller_layout
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plant import Plant, paper_disturbance, split_plant
from srwnn.symbolic.reference import reference_triple
from srwnn.symbolic.scenarios import Scenario

#: Rows of the per-sample log, in order.
LOG_FIELDS = (
    "t", "psi_d", "delta", "delta_unsat", "E1", "E2", "Omega", "Omega_hat", "delta_u_hat",
    "saturated",
)


@dataclass(frozen=True)
class StateLayout:
    """Where each part of the closed-loop state vector ``z`` sits.

    ``z = [psi, r, A (n_A), mem (N_w N_i), theta_u (3), vec(dmem_dA)]``; the last part only in
    the recurrent gradient mode (column-major, as CasADi's ``vec``).
    """

    n_A: int
    n_mem: int
    recurrent: bool

    @property
    def slices(self) -> dict[str, slice]:
        """Slice of ``z`` per part."""
        i = N_INPUTS
        out = {"x": slice(0, i), "A": slice(i, i + self.n_A)}
        i += self.n_A
        out["mem"] = slice(i, i + self.n_mem)
        i += self.n_mem
        out["theta_u"] = slice(i, i + 3)
        i += 3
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
        """Assemble ``z`` (zero memory, zero sensitivity and zero theta_u by default)."""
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
            z[sl[key]] = arr
        return z


def state_layout(params: ControllerParams) -> StateLayout:
    """The closed-loop state layout for ``params``."""
    layout = controller_layout(params)
    return StateLayout(layout.size, layout.n_pairs, params.gradient == "recurrent")


def rk4_hold(plant: Plant, x: ca.SX, delta: ca.SX, t0: ca.SX, T: float, substeps: int,
             disturbance: bool) -> ca.SX:
    """Integrate eqs. (2)-(3) over ``[t0, t0 + T]`` with ``delta`` held, by fixed RK4."""
    h = T / substeps

    def f(t: ca.SX, xs: ca.SX) -> ca.SX:
        d_r = paper_disturbance(t, xs[1]) if disturbance else 0
        return plant.rhs(xs, delta, d_r)

    t = t0
    for _ in range(substeps):
        k1 = f(t, x)
        k2 = f(t + h / 2, x + h / 2 * k1)
        k3 = f(t + h / 2, x + h / 2 * k2)
        k4 = f(t + h, x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t = t + h
    return x


def sampled_step_function(params: ControllerParams, scenario: Scenario) -> ca.Function:
    """One controller sample plus the plant over one period, as a CasADi Function.

    Returns
    -------
    casadi.Function
        ``(z, t) -> (z_next, log)``; ``z`` as :class:`StateLayout`, ``log`` the column
        :data:`LOG_FIELDS` at time ``t``.
    """
    sl = state_layout(params)
    lay = controller_layout(params)
    z = ca.SX.sym("z", sl.size)
    t = ca.SX.sym("t")
    s = sl.slices
    g = controller_graph(params)
    sym = g.symbols
    ref = reference_triple(t, scenario.heading)
    step_inputs = [sym.x, sym.ref, sym.A, sym.mem, sym.theta_u]
    values = [z[s["x"]], ref, z[s["A"]], z[s["mem"]], z[s["theta_u"]]]
    if sl.recurrent:
        step_inputs.append(sym.dmem_dA)
        values.append(ca.reshape(z[s["dmem_dA"]], lay.n_pairs, lay.size))
    plant = split_plant(params.plant_split)
    x, delta = sym.x, g.law.delta
    d_r = paper_disturbance(t, x[1]) if scenario.disturbance else 0
    x_next = rk4_hold(plant, x, delta, t, params.T, scenario.substeps, scenario.disturbance)
    parts = [x_next, g.A_next, g.mem_next, g.theta_u_next]
    if sl.recurrent:
        parts.append(ca.vec(g.dmem_dA_next))
    saturated = ca.fabs(g.law.delta_unsat) > params.delta_max if params.saturated else 0
    log = ca.vertcat(
        t, sym.ref[0], delta, g.law.delta_unsat, g.law.E1, g.law.E2,
        plant.uncertainty(x, delta, d_r), g.omega_hat, g.law.delta_u_hat, saturated,
    )
    inner = ca.Function("inner", [*step_inputs, t], [ca.vertcat(*parts), log])
    z_next, log_val = inner(*values, t)
    return ca.Function("srwnn_sample", [z, t], [z_next, log_val], ["z", "t"], ["z_next", "log"])


def rollout_function(params: ControllerParams, scenario: Scenario, n_steps: int) -> ca.Function:
    """``n_steps`` samples of the closed loop, rolled out with ``mapaccum``.

    Returns
    -------
    casadi.Function
        ``(z0, t) -> (Z, LOG)``: ``t`` is the ``1 x n_steps`` row of sample times, ``Z`` the
        ``n_z x n_steps`` states after each sample, ``LOG`` the logs at each sample time.
    """
    step = sampled_step_function(params, scenario)
    return step.mapaccum("srwnn_rollout", n_steps)
