"""The adaptation laws of the design (Theorem 1), derived, and their sampled update.

The laws are not typed here. :func:`design_adaptation` solves them from the Lyapunov function
(eq. 27) by :func:`srwnn.symbolic.law_derivation.derive_adaptation_laws`, the same solve that
`srwnn derive` shows. For the paper's SRWNN they come out as eqs. (25)-(26):

    A_hat_dot = lambda1 dOmega_hat/dA_hat E2,   theta_u_hat_dot = lambda2 |E2| Lambda_u.

`srwnn verify` proves this equality against the paper's printed formulas, with every gain
symbolic.
"""

from __future__ import annotations

from collections.abc import Mapping

import casadi as ca

from srwnn.symbolic.params import ControllerParams


def design_adaptation(
    params: ControllerParams,
    x: ca.SX,
    ref: ca.SX,
    A: ca.SX,
    mem: ca.SX,
    theta_u: ca.SX,
    dmem_dA: ca.SX | None = None,
    *,
    gains: Mapping[str, object] | None = None,
    approximator: ca.Function | None = None,
) -> tuple[ca.SX, ca.SX]:
    """The design's adaptation laws, derived from V3 (eq. 27), at the given symbols.

    Parameters
    ----------
    params : ControllerParams
        The design: gains, N_w, gradient mode, plant split.
    x, ref, A, mem, theta_u : casadi.SX
        Where to evaluate the laws: state ``[psi, r]``, reference triple, weights, memory and
        error-bound weights of the caller's graph.
    dmem_dA : casadi.SX, optional
        Memory sensitivity, in the recurrent gradient mode.
    gains : mapping, optional
        Gain overrides, possibly SX symbols (as
        :func:`srwnn.symbolic.error_dynamics.closed_loop` takes them).
    approximator : casadi.Function, optional
        A user's ``(x, mem, A) -> (y, mem_next, dy_dA)`` network instead of the SRWNN.

    Returns
    -------
    A_dot, theta_u_dot : casadi.SX
        The rates of ``A_hat`` and ``theta_u_hat``.

    Raises
    ------
    srwnn.symbolic.law_derivation.DerivationError
        If V3 admits no implementable law for this approximator.
    """
    # imported here: the derivation builds the closed loop, whose default law is this one
    from srwnn.symbolic.law_derivation import derive_adaptation_laws

    laws = derive_adaptation_laws(params, approximator=approximator, gains=gains)
    f = laws.function()
    args = [x, ref, A, mem, theta_u]
    if laws.closed.symbols.dmem_dA is not None:
        args.append(dmem_dA)
    free = [v for v in laws.closed.gains.values() if isinstance(v, ca.SX)]
    A_dot, theta_u_dot = f(*args, *free)
    return A_dot, theta_u_dot


def sampled_update(value: ca.SX, rate: ca.SX, T: float) -> ca.SX:
    """One explicit-Euler step of an adaptation law over the sampling period ``T``."""
    return value + T * rate
