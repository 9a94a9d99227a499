"""The whole adaptive backstepping controller: sampled step and continuous rates.

The design's law (:mod:`srwnn.symbolic.laws.law`) says which controller: the paper's
heading law is built here (eq. 24 and the laws solved from V3), the order-n strict-feedback
law in its room (:func:`srwnn.symbolic.laws.strict_feedback.controller.controller_parts`);
:data:`CONTROLLERS` finds them by the law's kind. Both give the same
:class:`ControllerGraph`, whose sizes are the law's (``x``, ``ref``, ``theta_u``), so the
sampled loop, the state layout and the C export take either.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.adaptation import design_adaptation, sampled_update
from srwnn.symbolic.laws.control_law import ControlLaw
from srwnn.symbolic.laws.signals import (
    aux_names,
    aux_next,
    build_law,
    network_input,
)
from srwnn.symbolic.laws.strict_feedback.controller import controller_parts
from srwnn.symbolic.networks.wavelet import recurrent_sensitivity


@dataclass(frozen=True)
class ControllerSymbols:
    """Free symbols of one controller evaluation (the Function inputs).

    ``dmem_dA`` is ``None`` in the truncated gradient mode; ``aux`` is ``None`` for a
    controller without states of its own (eq. 24 with a network that needs no previous
    command). ``x`` is the measured vector ``[psi, r(, extras)]``.
    """

    x: ca.SX
    ref: ca.SX
    A: ca.SX
    mem: ca.SX
    theta_u: ca.SX
    dmem_dA: ca.SX | None
    aux: ca.SX | None = None


@dataclass(frozen=True)
class ControllerGraph:
    """Every signal of one controller evaluation, as CasADi expressions of the symbols."""

    symbols: ControllerSymbols
    law: ControlLaw
    omega_hat: ca.SX
    domega_dA: ca.SX
    mem_next: ca.SX
    dmem_dA_next: ca.SX | None
    A_dot: ca.SX
    theta_u_dot: ca.SX
    A_next: ca.SX
    theta_u_next: ca.SX
    aux_next: ca.SX | None = None


def controller_symbols(design: Design) -> ControllerSymbols:
    """Fresh input symbols for the controller of ``design``."""
    design = require_design(design)
    net, law = design.approximator, design.law
    recurrent = net.recurrent
    n_aux = len(aux_names(design))
    return ControllerSymbols(
        x=ca.SX.sym("x", law.n_measured(design)),
        ref=ca.SX.sym("ref", law.n_ref(design)),
        A=ca.SX.sym("A", net.n_A),
        mem=ca.SX.sym("mem", net.n_mem),
        theta_u=ca.SX.sym("theta_u", law.n_theta(design)),
        dmem_dA=ca.SX.sym("dmem_dA", net.n_mem, net.n_A) if recurrent else None,
        aux=ca.SX.sym("aux", n_aux) if n_aux else None,
    )


def network_signals(design: Design, x: ca.SX, ref: ca.SX, mem: ca.SX, A: ca.SX,
                    aux: ca.SX | None = None) -> tuple[ca.SX, ca.SX]:
    """The network's output ``Omega_hat`` and next memory at the measured ``x``.

    The design's input map chooses what feeds the network (``(psi, r)`` for the paper).
    """
    net = design.approximator
    y, mem_next, _ = net.function(network_input(design, x, ref, aux), mem, A)
    return y, mem_next


def heading_parts(design: Design, sym: ControllerSymbols) -> dict[str, object]:
    """A heading law's controller at ``sym``: network observer, the law's command (eq. 24
    by default), the adaptation laws solved from V3 in the law's errors (eqs. 25-26 for
    eq. 24), and the law's own states after one sample."""
    params = design.params
    omega_hat, mem_next = network_signals(design, sym.x, sym.ref, sym.mem, sym.A, sym.aux)
    if sym.dmem_dA is None:
        domega_dA = ca.jacobian(omega_hat, sym.A).T
        dmem_dA_next = None
    else:
        domega_dA, dmem_dA_next = recurrent_sensitivity(
            omega_hat, mem_next, sym.mem, sym.A, sym.dmem_dA
        )
    signals, ctx = build_law(design, sym.x, sym.ref, omega_hat, sym.theta_u, sym.aux,
                             gains={"k1": params.k1, "k2": params.k2, "beta": params.beta},
                             delta_max=params.delta_max)
    A_dot, theta_u_dot = design_adaptation(  # eqs. (25)-(26), derived from V3
        design, sym.x, sym.ref, sym.A, sym.mem, sym.theta_u, sym.dmem_dA, aux=sym.aux
    )
    return {"law": signals.law, "omega_hat": omega_hat, "domega_dA": domega_dA,
            "mem_next": mem_next, "dmem_dA_next": dmem_dA_next, "A_dot": A_dot,
            "theta_u_dot": theta_u_dot,
            "aux_next": None if sym.aux is None else aux_next(design, ctx, signals)}


#: The controller of each law, by the law's kind: ``(design, symbols) ->`` the fields of
#: :class:`ControllerGraph` but the sampled updates.
CONTROLLERS: dict[str, Callable[[Design, ControllerSymbols], dict[str, object]]] = {
    "heading": heading_parts,
    "strict-feedback": controller_parts,
}


def controller_graph(design: Design, symbols: ControllerSymbols | None = None
                     ) -> ControllerGraph:
    """Build the controller's signals: the design's law, its adaptation laws and one Euler
    step of them over T (for the paper's: network observer, eq. (24), eqs. (25)-(26)).

    Parameters
    ----------
    design : Design
    symbols : ControllerSymbols, optional
        Input symbols; fresh ones by default.

    Returns
    -------
    ControllerGraph
    """
    design = require_design(design)
    params = design.params
    sym = controller_symbols(design) if symbols is None else symbols
    parts = CONTROLLERS[design.law.kind](design, sym)
    return ControllerGraph(
        symbols=sym, **parts,
        A_next=sampled_update(sym.A, parts["A_dot"], params.T),
        theta_u_next=sampled_update(sym.theta_u, parts["theta_u_dot"], params.T),
    )


def _inputs(g: ControllerGraph) -> tuple[list[ca.SX], list[str]]:
    s = g.symbols
    syms = [s.x, s.ref, s.A, s.mem, s.theta_u]
    names = ["x", "ref", "A", "mem", "theta_u"]
    if s.dmem_dA is not None:
        syms.append(s.dmem_dA)
        names.append("dmem_dA")
    if s.aux is not None:
        syms.append(s.aux)
        names.append("aux")
    return syms, names


def _function(name: str, g: ControllerGraph, outputs: dict[str, ca.SX]) -> ca.Function:
    """``outputs`` of ``g`` (plus ``dmem_dA_next`` in the recurrent mode) as a Function."""
    syms, names = _inputs(g)
    if g.dmem_dA_next is not None:
        outputs = {**outputs, "dmem_dA_next": g.dmem_dA_next}
    if g.aux_next is not None:
        outputs = {**outputs, "aux_next": g.aux_next}
    # the derived laws re-evaluate the SRWNN inside their own graph: merge the duplicates
    exprs = ca.cse(list(outputs.values()))
    return ca.Function(name, syms, exprs, names, list(outputs))


def controller_step_function(design: Design) -> ca.Function:
    """Return one sample of the discrete controller as a CasADi Function.

    At sample ``n`` the controller reads ``x``, evaluates the SRWNN with the stored memory,
    applies eq. (24) with the current weights, then advances the weights by one Euler step of
    eqs. (25)-(26) over ``params.T``.

    Parameters
    ----------
    design : Design

    Returns
    -------
    casadi.Function
        ``(x, ref, A, mem, theta_u) -> (delta, A_next, mem_next, theta_u_next)`` with
        ``x = [psi, r]``, ``ref = [psi_d, psi_d_dot, psi_d_ddot]``. In the ``"recurrent"``
        gradient mode the memory sensitivity ``dmem_dA`` is a sixth input and
        ``dmem_dA_next`` a fifth output; a controller with states of its own
        (:func:`aux_names`) takes ``aux`` last and returns ``aux_next`` last. ``x`` holds
        the measured extras a network asks for after ``[psi, r]`` (:func:`measured_size`).
    """
    g = controller_graph(design)
    return _function("srwnn_controller_step", g, {
        "delta": g.law.delta, "A_next": g.A_next, "mem_next": g.mem_next,
        "theta_u_next": g.theta_u_next})


def controller_rates_function(design: Design) -> ca.Function:
    """Return the continuous-time controller (for verification) as a CasADi Function.

    Returns
    -------
    casadi.Function
        ``(x, ref, A, mem, theta_u) -> (delta, A_dot, theta_u_dot, mem_next)``: the command
        of eq. (24) and the right-hand sides of eqs. (25)-(26). The SRWNN memory is a
        discrete delay by construction; a continuous-time integrator feeds ``mem_next`` back
        at its own step. The recurrent mode adds ``dmem_dA`` / ``dmem_dA_next``.
    """
    g = controller_graph(design)
    return _function("srwnn_controller_rates", g, {
        "delta": g.law.delta, "A_dot": g.A_dot, "theta_u_dot": g.theta_u_dot,
        "mem_next": g.mem_next})


__all__ = ["ControllerGraph", "ControllerSymbols", "controller_graph",
           "controller_rates_function", "controller_step_function", "controller_symbols",
           "network_signals"]
