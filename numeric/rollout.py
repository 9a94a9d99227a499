"""The sampled-data closed loop as CasADi graphs: one sample, and N samples by ``mapaccum``.

One sample: the controller reads the state at ``t_n``, the rudder command is held (zero-order
hold) while the plant is integrated over ``[t_n, t_n + T]`` by ``substeps`` fixed RK4 steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.controller import (
    N_INPUTS,
    ControllerGraph,
    controller_graph,
    controller_layout,
)
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plant import (
    PAPER_DISTURBANCE_OMEGA,
    Plant,
    paper_disturbance,
    split_plant,
)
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


def disturbance_sines(t0: ca.SX, step: float, n: int) -> list[ca.SX]:
    """``sin(5 t)`` of ``d_r = r sin(5 t)`` at ``t0 + j step``, ``j = 0..n``.

    One ``sin`` and one ``cos`` at ``t0``, then rotations by the constant angle ``5 step``:
    the RK4 stages of one sample need ``2 substeps + 1`` values, and libm's ``sin`` was most
    of the cost of a compiled sample. The rotation's rounding grows like ``n`` ulps.
    """
    w = PAPER_DISTURBANCE_OMEGA
    s, c = ca.sin(w * t0), ca.cos(w * t0)
    ds, dc = math.sin(w * step), math.cos(w * step)
    out = [s]
    for _ in range(n):
        s, c = s * dc + c * ds, c * dc - s * ds
        out.append(s)
    return out


def rk4_hold(plant: Plant, x: ca.SX, delta: ca.SX, t0: ca.SX, T: float, substeps: int,
             disturbance: bool) -> ca.SX:
    """Integrate eqs. (2)-(3) over ``[t0, t0 + T]`` with ``delta`` held, by fixed RK4.

    The stage times are ``t0 + j h / 2``; with the disturbance on, its sines come from
    :func:`disturbance_sines`.
    """
    h = T / substeps
    sines = disturbance_sines(t0, h / 2, 2 * substeps) if disturbance else None

    def f(j: int, xs: ca.SX) -> ca.SX:  # the rate at stage time t0 + j h/2
        d_r = xs[1] * sines[j] if disturbance else 0
        return plant.rhs(xs, delta, d_r)

    for i in range(substeps):
        k1 = f(2 * i, x)
        k2 = f(2 * i + 1, x + h / 2 * k1)
        k3 = f(2 * i + 1, x + h / 2 * k2)
        k4 = f(2 * i + 2, x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def controller_outputs_function(graph: ControllerGraph) -> ca.Function:
    """Every signal of one controller evaluation as one Function of the graph's symbols.

    Returns
    -------
    casadi.Function
        ``(x, ref, A, mem, theta_u[, dmem_dA])`` to ``delta, delta_unsat, A_dot,
        theta_u_dot, mem_next, Omega_hat, E1, E2, delta_u_hat, A_next, theta_u_next[,
        vec(dmem_dA_next)]`` (the names are the Function's output names).
    """
    s = graph.symbols
    law = graph.law
    ins = [s.x, s.ref, s.A, s.mem, s.theta_u]
    outs = {
        "delta": law.delta, "delta_unsat": law.delta_unsat, "A_dot": graph.A_dot,
        "theta_u_dot": graph.theta_u_dot, "mem_next": graph.mem_next,
        "Omega_hat": graph.omega_hat, "E1": law.E1, "E2": law.E2,
        "delta_u_hat": law.delta_u_hat, "A_next": graph.A_next,
        "theta_u_next": graph.theta_u_next,
    }
    if s.dmem_dA is not None:
        ins.append(s.dmem_dA)
        outs["dmem_dA_next"] = ca.vec(graph.dmem_dA_next)
    # cse: the derived adaptation laws re-evaluate the SRWNN inside their own graph
    return ca.Function("controller_signals", ins, ca.cse(list(outs.values())),
                       ["x", "ref", "A", "mem", "theta_u", "dmem_dA"][: len(ins)], list(outs))


def unpack_state(z: ca.SX, params: ControllerParams) -> list[ca.SX]:
    """Split ``z`` into ``[x, A, mem, theta_u]`` (plus the ``dmem_dA`` matrix, recurrent)."""
    sl = state_layout(params)
    s = sl.slices
    parts = [z[s["x"]], z[s["A"]], z[s["mem"]], z[s["theta_u"]]]
    if sl.recurrent:
        lay = controller_layout(params)
        parts.append(ca.reshape(z[s["dmem_dA"]], lay.n_pairs, lay.size))
    return parts


def sample_log(t: ca.SX, ref: ca.SX, signals: dict[str, ca.SX], omega: ca.SX,
               params: ControllerParams) -> ca.SX:
    """The :data:`LOG_FIELDS` column of one controller evaluation at time ``t``."""
    unsat = signals["delta_unsat"]
    saturated = ca.fabs(unsat) > params.delta_max if params.saturated else 0
    return ca.vertcat(
        t, ref[0], signals["delta"], unsat, signals["E1"], signals["E2"], omega,
        signals["Omega_hat"], signals["delta_u_hat"], saturated,
    )


def sampled_step_function(
    params: ControllerParams,
    scenario: Scenario,
    *,
    plant: Plant | None = None,
    graph: ControllerGraph | None = None,
) -> ca.Function:
    """One controller sample plus the plant over one period, as a CasADi Function.

    Parameters
    ----------
    params : ControllerParams
    scenario : Scenario
    plant : Plant, optional
        Anything with ``rhs(x, delta, d_r)`` and ``uncertainty(x, delta, d_r)``; the split
        REMUS plant of ``params`` by default (the matched case passes a teacher plant).
    graph : ControllerGraph, optional
        The controller; the design of ``params`` by default (tests pass a wrong one).

    Returns
    -------
    casadi.Function
        ``(z, t) -> (z_next, log)``; ``z`` as :class:`StateLayout`, ``log`` the column
        :data:`LOG_FIELDS` at time ``t``.
    """
    plant = split_plant(params.plant_split) if plant is None else plant
    graph = controller_graph(params) if graph is None else graph
    ctrl = controller_outputs_function(graph)
    z = ca.SX.sym("z", state_layout(params).size)
    t = ca.SX.sym("t")
    x, *rest = unpack_state(z, params)
    ref = reference_triple(t, scenario.heading)
    sig = dict(zip(ctrl.name_out(), ctrl(x, ref, *rest), strict=True))
    delta = sig["delta"]
    d_r = paper_disturbance(t, x[1]) if scenario.disturbance else 0
    x_next = rk4_hold(plant, x, delta, t, params.T, scenario.substeps, scenario.disturbance)
    parts = [x_next, sig["A_next"], sig["mem_next"], sig["theta_u_next"]]
    if "dmem_dA_next" in sig:
        parts.append(sig["dmem_dA_next"])
    log = sample_log(t, ref, sig, plant.uncertainty(x, delta, d_r), params)
    return ca.Function("srwnn_sample", [z, t], [ca.vertcat(*parts), log], ["z", "t"],
                       ["z_next", "log"])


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
