"""What the controller measures and keeps: the measured vector, the network's input, the
controller's own states (``aux``), and the law built on them.

- The **measured vector** ``y = [psi, r, extras]``: the plant's heading ``[psi, r]``, and
  the state entries the network's input map asks for by name (``measures = ("v",)`` for
  the ``(v, r)`` map: the sway velocity, a named entry of the plant state,
  ``PlantModel.state_names``). Its size is the controller step's ``x`` input (``SRWNN_N_X``
  in the C).
- The **controller's own states** ``aux``: the law structure's (the command filter and
  compensating signals of command-filtered backstepping, the integral of the integral law,
  :mod:`srwnn.symbolic.laws.structures`), then ``delta_prev``, the previous rudder command,
  when the input map asks for it (``measures = ("delta_prev",)``, the ``(r, delta_prev)``
  map). The controller step takes ``aux`` and returns ``aux_next``; ``z`` carries it.
- The **network's input**: the input map applied to ``[psi, r, extras in the map's order]``.

The sampled controller (:mod:`srwnn.symbolic.controller`) and the continuous closed loop of
the proofs (:mod:`srwnn.symbolic.laws.error_dynamics`) both build the law here, so they are
the same law.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from srwnn.symbolic.design import Design
from srwnn.symbolic.laws import law as heading_law
from srwnn.symbolic.laws.law import DELTA_PREV, measure
from srwnn.symbolic.laws.structures import LawContext, LawSignals
from srwnn.symbolic.plants.model import N_HEADING


def input_measures(design: Design) -> tuple[str, ...]:
    """The extra signals the network's input map asks for, in its order."""
    return tuple(getattr(design.approximator.inputs, "measures", ()))


def measured_names(design: Design) -> tuple[str, ...]:
    """The extras the plant must provide (state entries by name), in the map's order."""
    return heading_law.measured_names(design.approximator)


def measured_size(design: Design) -> int:
    """Length of the measured vector ``y`` (the controller's ``x`` input)."""
    return N_HEADING + len(measured_names(design))


def keeps_delta_prev(design: Design) -> bool:
    """Whether the controller keeps the previous rudder command for its network."""
    return DELTA_PREV in input_measures(design)


def aux_names(design: Design) -> tuple[str, ...]:
    """The controller's own states, in ``aux`` order."""
    return tuple(design.law.states) + ((DELTA_PREV,) if keeps_delta_prev(design) else ())


def aux_start(design: Design, y0: np.ndarray) -> np.ndarray:
    """``aux`` at the start of a run, from the first measurement ``y0`` (the previous
    rudder command starts amidships)."""
    law = np.asarray(design.law.start(np.asarray(y0, dtype=float)), dtype=float)
    return np.concatenate([law, np.zeros(1)]) if keeps_delta_prev(design) else law


def measured_signals(design: Design) -> ca.Function:
    """``x_plant -> y`` of the design's plant (the measurement the controller is given)."""
    x = ca.SX.sym("x", design.plant.n_states)
    return ca.Function("measured", [x], [measure(design.plant, measured_names(design), x)],
                       ["x"], ["y"])


def network_input(design: Design, y: ca.SX, ref: ca.SX, aux: ca.SX | None) -> ca.SX:
    """The network's input: the input map at ``[psi, r, extras]`` (``delta_prev`` from
    ``aux``, the others from ``y``)."""
    measures = input_measures(design)
    net = design.approximator
    if not measures:
        return net.inputs(y, ref)
    extras, k = [], N_HEADING
    for name in measures:
        if name == DELTA_PREV:
            extras.append(aux[aux.numel() - 1])
        else:
            extras.append(y[k])
            k += 1
    return net.inputs(ca.vertcat(y[0], y[1], *extras), ref)


def law_aux(design: Design, aux: ca.SX | None) -> ca.SX:
    """The law structure's own part of ``aux``."""
    n = len(design.law.states)
    return ca.SX(0, 1) if n == 0 or aux is None else aux[:n]


def build_law(design: Design, y: ca.SX, ref: ca.SX, omega_hat: ca.SX, theta_u: ca.SX,
              aux: ca.SX | None, *, gains: dict[str, object], delta_max: float,
              overrides: dict[str, object] | None = None) -> tuple[LawSignals, LawContext]:
    """The design's law at the measured ``y`` (its :class:`LawSignals` and context).

    Parameters
    ----------
    gains : dict
        ``k1, k2, beta`` (numbers or symbols).
    delta_max : float
        The rudder limit applied (``inf`` in the proofs).
    overrides : dict, optional
        The law's settings given as symbols.
    """
    heading = y[:N_HEADING]
    ctx = LawContext(
        x=y, ref=ref, omega_hat=omega_hat, theta_u=theta_u, aux=law_aux(design, aux),
        k1=gains["k1"], k2=gains["k2"], beta=gains["beta"],
        F_bar=design.plant.nominal_F(heading), B_bar=design.plant.nominal_B(heading),
        delta_max=delta_max, wrap=design.plant.wrap_heading, T=design.params.T,
        overrides=dict(overrides or {}))
    return design.law.build(ctx), ctx


def aux_next(design: Design, ctx: LawContext, signals: LawSignals) -> ca.SX:
    """``aux`` after one sample: the law's sampled update, then the command applied now."""
    parts = []
    if design.law.states:
        parts.append(design.law.sampled_next(ctx, signals))
    if keeps_delta_prev(design):
        parts.append(signals.law.delta)
    return ca.vertcat(*parts) if parts else ca.SX(0, 1)


__all__ = ["DELTA_PREV", "aux_names", "aux_next", "aux_start", "build_law", "input_measures",
           "keeps_delta_prev", "law_aux", "measure", "measured_names", "measured_signals",
           "measured_size", "network_input"]
