"""The design's closed loop: the error dynamics with the design's own laws, and V3_dot.

:func:`closed_loop` is, for the paper's heading law,
:func:`srwnn.symbolic.laws.error_dynamics.build_closed_loop` given the laws the controller
runs (solved from V3, eq. 27, plus the design's modification:
:func:`srwnn.symbolic.laws.adaptation.design_adaptation`), or a hook's laws (a wrong law is
how the checks are made to fail); for the strict-feedback law, its order-n loop with V_n
(:func:`srwnn.symbolic.laws.strict_feedback.derivation.strict_feedback_closed_loop`).
:data:`CLOSED_LOOPS` finds the builder by the design's law.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import casadi as ca

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.adaptation import design_adaptation
from srwnn.symbolic.laws.control_law import ControlLaw
from srwnn.symbolic.laws.error_dynamics import (
    AdaptationHook,
    ClosedLoop,
    ClosedLoopSymbols,
    LyapunovCandidate,
    build_closed_loop,
    hook_rates,
)
from srwnn.symbolic.laws.strict_feedback.derivation import strict_feedback_closed_loop


def heading_closed_loop(
    design: Design,
    *,
    gains: Mapping[str, object] | None = None,
    adaptation: AdaptationHook | None = None,
    saturated: bool = False,
    held_delta: ca.SX | None = None,
    lyapunov: LyapunovCandidate | None = None,
) -> ClosedLoop:
    """The paper's continuous closed loop of ``design`` and V1, V2, V3 with their rates.

    Parameters
    ----------
    design : Design
    gains : mapping, optional
        Overrides for ``k1, k2, lambda1, lambda2, beta`` and the modification's settings;
        values may be SX symbols so that a proof covers every value.
    adaptation : callable, optional
        ``(domega_dA, E2, Lambda_u, lambda1=, lambda2=) -> (A_hat_dot, theta_u_hat_dot)``
        instead of the design's laws.
    saturated, held_delta, lyapunov
        As :func:`srwnn.symbolic.laws.error_dynamics.build_closed_loop` takes them.

    Returns
    -------
    ClosedLoop
    """
    design = require_design(design)
    if adaptation is not None:
        rates = hook_rates(adaptation)
    else:
        def rates(sym: ClosedLoopSymbols, law: ControlLaw, domega_dA: ca.SX, g: dict
                  ) -> tuple[ca.SX, ca.SX]:
            return design_adaptation(design, sym.x, sym.ref, sym.A_hat, sym.mem,
                                     sym.theta_u_hat, sym.dmem_dA, aux=sym.aux, gains=gains)
    return build_closed_loop(design, rates, gains=gains, saturated=saturated,
                             held_delta=held_delta, lyapunov=lyapunov)


#: The closed loop of each law, by the law's name.
CLOSED_LOOPS: dict[str, Callable[..., object]] = {
    "heading": heading_closed_loop,
    "strict-feedback": strict_feedback_closed_loop,
}


def closed_loop(design: Design, **options: object) -> object:
    """The continuous closed loop of ``design`` with its own laws (or a hook's).

    For the paper's law a :class:`ClosedLoop` (``options``: ``gains``, ``adaptation``,
    ``saturated``, ``held_delta``, ``lyapunov``, as :func:`heading_closed_loop`); for the
    strict-feedback law a :class:`srwnn.symbolic.laws.strict_feedback.derivation.
    StrictFeedbackClosedLoop` (``gains``, ``adaptation``, ``derivative``, ``saturated``,
    ``held_delta``).
    """
    design = require_design(design)
    return CLOSED_LOOPS[design.law.kind](design, **options)


def vdot3_function(design: Design) -> ca.Function:
    """V3 (eq. 27) and V3_dot along the design's continuous closed loop, derived by AD.

    Returns
    -------
    casadi.Function
        ``(x, ref, A_hat, mem, theta_u_hat, A_star, theta_u_star, alpha) -> (v3, vdot3)``,
        with ``x = [psi, r]``, ``ref = [psi_d, psi_d_dot, psi_d_ddot]``, A_tilde =
        A_star - A_hat, theta_u_tilde = theta_u_hat - theta_u_star, the law (24)
        unsaturated and Omega given by its error model (22) with ``alpha`` free. In the
        recurrent gradient mode ``dmem_dA`` is a ninth input.
    """
    return closed_loop(design).function(("v3", "vdot3"))
