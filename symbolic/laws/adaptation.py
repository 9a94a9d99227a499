"""The adaptation laws of the design (Theorem 1), derived, and their sampled update.

The laws are not typed here. :func:`design_adaptation` solves them from the Lyapunov function
(eq. 27) by :func:`srwnn.symbolic.law_derivation.derive_heading_laws`, the same solve that
`srwnn derive` shows. For the paper's SRWNN they come out as eqs. (25)-(26):

    A_hat_dot = lambda1 dOmega_hat/dA_hat E2,   theta_u_hat_dot = lambda2 |E2| Lambda_u.

`srwnn verify` proves this equality against the paper's printed formulas, with every gain
symbolic.

The design's robust modification (``design.modification``, an object of
:mod:`srwnn.symbolic.laws.modifications`) is a stated term on the solved laws; the solve
itself is the same. Its E2 is the law structure's error of V3 (eq. 14's E2 for eq. 24,
:func:`srwnn.symbolic.laws.control_law.tracking_errors`, the one place the heading error is
formed and wrapped).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import casadi as ca

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.law_derivation import derive_heading_laws
from srwnn.symbolic.laws.modifications import RateContext
from srwnn.symbolic.laws.signals import build_law, network_input


def design_adaptation(
    design: Design,
    x: ca.SX,
    ref: ca.SX,
    A: ca.SX,
    mem: ca.SX,
    theta_u: ca.SX,
    dmem_dA: ca.SX | None = None,
    *,
    aux: ca.SX | None = None,
    gains: Mapping[str, object] | None = None,
) -> tuple[ca.SX, ca.SX]:
    """The design's adaptation laws, derived from V3 (eq. 27), at the given symbols.

    Parameters
    ----------
    design : Design
        The design: gains, network, nominal model, Lyapunov candidate, modification.
    x, ref, A, mem, theta_u : casadi.SX
        Where to evaluate the laws: state ``[psi, r]``, reference triple, weights, memory and
        error-bound weights of the caller's graph.
    dmem_dA : casadi.SX, optional
        Memory sensitivity, in the recurrent gradient mode.
    aux : casadi.SX, optional
        The controller's own states (a law structure with states, the previous command).
    gains : mapping, optional
        Gain overrides, possibly SX symbols (as
        :func:`srwnn.symbolic.laws.closed_loop.closed_loop` takes them); the modification's
        settings may be overridden too.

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
    design = require_design(design)
    gains = dict(gains or {})
    settings = tuple(design.modification.settings())
    # the modification's own settings are not part of the solve
    overrides = {k: gains.pop(k) for k in settings if k in gains}
    for k, v in design.law.settings().items():  # a law setting kept as a symbol (the tuning
        if isinstance(v, ca.SX) and k not in gains:  # kernel's) is a free input of the solve
            gains[k] = v
    given = dict(gains)
    zeroed = {}
    for name in ("lambda1", "lambda2"):
        value = gains.get(name, getattr(design.params, name))
        if isinstance(value, (int, float)) and value == 0:
            zeroed[name] = ca.SX.sym(name)
            gains[name] = zeroed[name]
    laws = derive_heading_laws(design, gains=gains or None)
    f = laws.function()
    args = [x, ref, A, mem, theta_u]
    if laws.closed.symbols.dmem_dA is not None:
        args.append(dmem_dA)
    if laws.closed.symbols.aux is not None:
        args.append(aux)
    free = [v for v in laws.closed.gains.values() if isinstance(v, ca.SX)]
    # a switched-off gain is a free input of the law; 0 goes in there
    free = [ca.SX(0) if any(v is z for z in zeroed.values()) else v for v in free]
    A_dot, theta_u_dot = f(*args, *free)
    lam = {k: given.get(k, getattr(design.params, k)) for k in ("lambda1", "lambda2")}
    E2 = law_error(design, x, ref, A, mem, theta_u, aux, given)
    ctx = RateContext(A_hat=A, theta_u_hat=theta_u, E2=E2, lambda1=lam["lambda1"],
                      lambda2=lam["lambda2"], positive=design.approximator.positive,
                      overrides=overrides)
    return design.modification.rates(A_dot, theta_u_dot, ctx)


def law_error(design: Design, x: ca.SX, ref: ca.SX, A: ca.SX, mem: ca.SX, theta_u: ca.SX,
              aux: ca.SX | None, gains: Mapping[str, object]) -> ca.SX:
    """The error ``e2`` the law structure writes V3 in (E2 of eq. 14 for eq. 24), at the
    given symbols: what a modification's terms are written in."""
    g = {k: gains.get(k, getattr(design.params, k)) for k in ("k1", "k2", "beta")}
    law_settings = {k: v for k, v in gains.items() if k in design.law.settings()}
    omega_hat, _, _ = design.approximator.function(network_input(design, x, ref, aux), mem, A)
    signals, _ = build_law(design, x, ref, omega_hat, theta_u, aux, gains=g,
                           delta_max=math.inf, overrides=law_settings)
    return signals.law.errors[1]


def sampled_update(value: ca.SX, rate: ca.SX, T: float) -> ca.SX:
    """One explicit-Euler step of an adaptation law over the sampling period ``T``."""
    return value + T * rate
