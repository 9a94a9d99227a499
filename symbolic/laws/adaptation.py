"""The adaptation laws of the design (Theorem 1), derived, and their sampled update.

The laws are not typed here. :func:`design_adaptation` solves them from the Lyapunov function
(eq. 27) by :func:`srwnn.symbolic.law_derivation.derive_adaptation_laws`, the same solve that
`srwnn derive` shows. For the paper's SRWNN they come out as eqs. (25)-(26):

    A_hat_dot = lambda1 dOmega_hat/dA_hat E2,   theta_u_hat_dot = lambda2 |E2| Lambda_u.

`srwnn verify` proves this equality against the paper's printed formulas, with every gain
symbolic.

A robust modification (``params.modification``, :mod:`srwnn.symbolic.laws.modifications`) is a
stated term added to the solved laws; the solve itself is the same.
"""

from __future__ import annotations

from collections.abc import Mapping

import casadi as ca

from srwnn.symbolic.design import Design, as_design
from srwnn.symbolic.laws.modifications import modify_rates, tracking_errors
from srwnn.symbolic.params import ControllerParams


def design_adaptation(
    design: Design | ControllerParams,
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
    design : Design or ControllerParams
        The design: gains, network, nominal model, Lyapunov candidate.
    x, ref, A, mem, theta_u : casadi.SX
        Where to evaluate the laws: state ``[psi, r]``, reference triple, weights, memory and
        error-bound weights of the caller's graph.
    dmem_dA : casadi.SX, optional
        Memory sensitivity, in the recurrent gradient mode.
    gains : mapping, optional
        Gain overrides, possibly SX symbols (as
        :func:`srwnn.symbolic.laws.error_dynamics.closed_loop` takes them).
    approximator : casadi.Function, optional
        A user's ``(x, mem, A) -> (y, mem_next, dy_dA)`` network instead of the design's.

    Returns
    -------
    A_dot, theta_u_dot : casadi.SX
        The rates of ``A_hat`` and ``theta_u_hat``.

    Notes
    -----
    A gain ``lambda1 = 0`` (or ``lambda2 = 0``) switches that adaptation off. V3 divides by
    the gain, so the law is solved with the gain kept as a symbol and the 0 put in after:
    the rate is the gain times a finite expression, hence exactly 0.

    Raises
    ------
    srwnn.symbolic.law_derivation.DerivationError
        If V3 admits no implementable law for this approximator.
    """
    # imported here: the derivation builds the closed loop, whose default law is this one
    from srwnn.symbolic.law_derivation import derive_adaptation_laws

    design = as_design(design)
    gains = dict(gains or {})
    # the robust modification's own gains are not part of the solve
    # (symbolic/laws/modifications.py)
    mod_gains = {k: gains.pop(k) for k in ("sigma1", "sigma2") if k in gains}
    given = dict(gains)
    zeroed = {}
    for name in ("lambda1", "lambda2"):
        value = gains.get(name, getattr(design.params, name))
        if isinstance(value, (int, float)) and value == 0:
            zeroed[name] = ca.SX.sym(name)
            gains[name] = zeroed[name]
    laws = derive_adaptation_laws(design, approximator=approximator, gains=gains or None)
    f = laws.function()
    args = [x, ref, A, mem, theta_u]
    if laws.closed.symbols.dmem_dA is not None:
        args.append(dmem_dA)
    free = [v for v in laws.closed.gains.values() if isinstance(v, ca.SX)]
    # a switched-off gain is a free input of the law; 0 goes in there
    free = [ca.SX(0) if any(v is z for z in zeroed.values()) else v for v in free]
    A_dot, theta_u_dot = f(*args, *free)
    if design.params.modification == "none":
        return A_dot, theta_u_dot
    # the stated robust term, added to the law solved from V3 (issue 9)
    E2 = tracking_errors(x, ref, given.get("k1", design.params.k1), design.plant.wrap_heading)
    lam = {k: given.get(k, getattr(design.params, k)) for k in ("lambda1", "lambda2")}
    return modify_rates(design.params, A_dot, theta_u_dot, A, theta_u, E2,
                        gains={**lam, **mod_gains}, is_srwnn=design.is_srwnn)


def sampled_update(value: ca.SX, rate: ca.SX, T: float) -> ca.SX:
    """One explicit-Euler step of an adaptation law over the sampling period ``T``."""
    return value + T * rate
