"""The order-n controller's signals at the controller's symbols (for symbolic/controller.py).

The command is ``u = sat(alpha_n)`` with the laws solved from V_n
(:func:`srwnn.symbolic.laws.strict_feedback.derivation.derive_strict_feedback_laws`) as the
rates every ``alpha_(i-1)'`` reads; the memory advances the networks' memories and, with
dynamic surface control, the filters. The heading law's log names are filled as the logs
and the C interface expect: ``E1 = z_1`` (the tracking error), ``E2 = z_2``, ``s =
alpha_1``, the robust-term signals and ``Omega_hat`` of the highest approximated step.
"""

from __future__ import annotations

import casadi as ca

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.control_law import ControlLaw, saturate
from srwnn.symbolic.laws.strict_feedback.chain import DerivativeHook
from srwnn.symbolic.laws.strict_feedback.derivation import derive_strict_feedback_laws
from srwnn.symbolic.laws.strict_feedback.loop import filter_update, substitute_chain


def controller_parts(design: Design, sym: object, *,
                     derivative: DerivativeHook | None = None) -> dict[str, object]:
    """The fields of :class:`srwnn.symbolic.controller.ControllerGraph` but the sampled
    updates, at the symbols ``sym`` (``x[n]``, ``ref[n + 1]``, ``A``, ``mem``, ``theta_u``).

    ``derivative`` replaces the virtual controls' derivatives (a wrong one, for the tests).
    """
    design = require_design(design)
    laws = derive_strict_feedback_laws(design, derivative=derivative)
    cl = laws.closed
    s = cl.symbols
    subs, vals = [laws.rate_A, laws.rate_theta], [laws.A_hat_dot, laws.theta_u_hat_dot]
    chain = substitute_chain(cl.chain, subs, vals)
    top = design.law.steps[-1][0] if design.law.steps else None
    zero = ca.SX(0)
    outs = {
        "u": chain.u, "A_dot": laws.A_hat_dot, "theta_u_dot": laws.theta_u_hat_dot,
        "mem_next": filter_update(design, chain, s.mem), "E1": chain.z[0], "E2": chain.z[1],
        "s": chain.alpha[0],
        "E1_dot": ca.mtimes(ca.jacobian(chain.z[0], ca.vertcat(s.x, s.ref)),
                            ca.vertcat(chain.x_dot_nominal, s.ref[1:], 0)),
        "omega_hat": chain.omega_hat.get(top, zero),
        "domega_dA": (ca.vertcat(*chain.taylor.values()) if chain.taylor
                      else ca.SX(0, 1)),
        "Lambda_u": chain.Lambda.get(top, ca.SX(0, 1)),
        "delta_u_hat": chain.delta_hat.get(top, zero),
        "robust": chain.robust.get(top, zero),
    }
    f = ca.Function("strict_feedback_controller",
                    [s.x, s.ref, s.A_hat, s.mem, s.theta_u_hat], list(outs.values()),
                    ["x", "ref", "A", "mem", "theta_u"], list(outs))
    sig = dict(zip(outs, f(sym.x, sym.ref, sym.A, sym.mem, sym.theta_u), strict=True))
    law = ControlLaw(E1=sig["E1"], E1_dot=sig["E1_dot"], s=sig["s"], E2=sig["E2"],
                     Lambda_u=sig["Lambda_u"], delta_u_hat=sig["delta_u_hat"],
                     robust=sig["robust"], delta_unsat=sig["u"],
                     delta=saturate(sig["u"], design.params.delta_max))
    return {"law": law, "omega_hat": sig["omega_hat"], "domega_dA": sig["domega_dA"],
            "mem_next": sig["mem_next"], "dmem_dA_next": None, "A_dot": sig["A_dot"],
            "theta_u_dot": sig["theta_u_dot"]}


__all__ = ["controller_parts"]
