"""Reference headings and their derivatives, derived symbolically."""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca


def paper_reference(t: ca.SX) -> ca.SX:
    """The paper's reference heading ``psi_d = sin(0.7 t) + 2 cos(0.3 t)`` (Section IV)."""
    return ca.sin(0.7 * t) + 2 * ca.cos(0.3 * t)


def reference_triple(t: ca.SX, heading: Callable[[ca.SX], ca.SX] = paper_reference) -> ca.SX:
    """Return ``[psi_d, psi_d_dot, psi_d_ddot]`` at ``t``, differentiated by CasADi.

    Parameters
    ----------
    t : casadi.SX
        Scalar time symbol (or expression).
    heading : callable
        Builds ``psi_d`` from a scalar SX time; must be twice differentiable.
    """
    tau = ca.SX.sym("tau")
    psi = heading(tau)
    dpsi = ca.jacobian(psi, tau)
    ddpsi = ca.jacobian(dpsi, tau)
    f = ca.Function("psi_d", [tau], [ca.vertcat(psi, dpsi, ddpsi)])
    return f(t)


def reference_function(heading: Callable[[ca.SX], ca.SX] = paper_reference) -> ca.Function:
    """Return ``t -> ref = [psi_d, psi_d_dot, psi_d_ddot]`` as a CasADi Function."""
    t = ca.SX.sym("t")
    return ca.Function("reference", [t], [reference_triple(t, heading)], ["t"], ["ref"])
