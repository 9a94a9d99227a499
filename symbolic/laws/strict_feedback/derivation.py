"""The order-n closed loop, V_n_dot by AD, and the adaptation laws solved from V_n.

Along the closed loop each error's rate is its known part plus the step's lumped
uncertainty,

    z_i' = (d z_i / d s) s'  +  Omega_i,

``s = [x, y_d.., A_hat, theta_hat(, abar)]`` with ``s'`` the nominal plant rate, the
reference's next derivative, the adaptation rates (and the DSC filter rates), all by CasADi
AD. ``Omega_i`` is what the step-i approximator learns: with exact derivatives, the step's
unknown ``f_i - nominal_f_i`` and the unknown parts of the earlier steps that reach ``z_i``
through ``d alpha_(i-1) / d x_k``; with DSC the step's own. An approximated step takes it
by its error model, eq. (22), ``Omega_i = Omega_hat_i + A_tilde_i^T dOmega_hat_i/dA_i +
eps_i``; a step without an approximator is assumed to have none (``Omega_i = 0``).

``V_n = sum z_i^2 / 2 + A~^T A~ / (2 lambda1) + theta~^T theta~ / (2 lambda2)``
(:func:`srwnn.symbolic.laws.lyapunov.vn`) is differentiated along it. As for V3
(:mod:`srwnn.symbolic.law_derivation`), Assumption 4 is applied step by step by its worst case
(``|eps_i| <= delta_i = theta_i*^T Lambda_i``), and the rates are solved so that the
coefficients of A_tilde and theta_tilde vanish. The virtual controls read the earlier steps'
rates (``d alpha_(i-1) / d A_hat_j``), so the laws are solved step by step, each with the
earlier ones inserted (a lower-triangular solve); for one network per step they come out as
``A_hat_i' = lambda1 z_i dOmega_hat_i/dA_i`` and ``theta_i' = lambda2 |z_i| Lambda_i``,
eqs. (25)-(26) at every step.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.affine import DerivationError, solve_affine
from srwnn.symbolic.laws.strict_feedback.chain import ChainSymbols, DerivativeHook
from srwnn.symbolic.laws.strict_feedback.loop import (
    StrictFeedbackClosedLoop,
    StrictFeedbackLoopSymbols,
    build_loop,
    resolve_sf_gains,
    substitute_chain,
)

#: An adaptation hook: ``(step, gradient, z_i, Lambda_i, lambda1=, lambda2=) -> (A_i',
#: theta_i')`` instead of the laws solved from V_n (a wrong law makes the checks fail).
StepAdaptationHook = Callable[..., tuple[ca.SX, ca.SX]]


@dataclass(frozen=True)
class StrictFeedbackLaws:
    """Adaptation laws derived from V_n, and the closed loop they were solved on.

    Attributes
    ----------
    closed : StrictFeedbackClosedLoop
        With the rates as the unknown symbols ``rate_A``, ``rate_theta``.
    rate_A, rate_theta : casadi.SX
    A_hat_dot, theta_u_hat_dot : casadi.SX
        The derived laws (no unknown left).
    worst_case_vdot, coef_A_tilde, coef_theta_tilde, residual : casadi.SX
        As :class:`srwnn.symbolic.law_derivation.DerivedLaws`.
    """

    closed: StrictFeedbackClosedLoop
    rate_A: ca.SX
    rate_theta: ca.SX
    A_hat_dot: ca.SX
    theta_u_hat_dot: ca.SX
    worst_case_vdot: ca.SX
    coef_A_tilde: ca.SX
    coef_theta_tilde: ca.SX
    residual: ca.SX

    def function(self) -> ca.Function:
        """The laws as a Function of ``(x, ref, A_hat, mem, theta_u_hat)`` (and SX gains)."""
        s = self.closed.symbols
        free = [(k, v) for k, v in self.closed.gains.items() if isinstance(v, ca.SX)]
        return ca.Function(
            "derived_laws", [s.x, s.ref, s.A_hat, s.mem, s.theta_u_hat, *(v for _, v in free)],
            [self.A_hat_dot, self.theta_u_hat_dot],
            ["x", "ref", "A_hat", "mem", "theta_u_hat", *(k for k, _ in free)],
            ["A_hat_dot", "theta_u_hat_dot"])


def _solve_steps(design: Design, cl: StrictFeedbackClosedLoop, worst: ca.SX
                 ) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
    """The step-by-step solve of the A_tilde and theta_tilde coefficients."""
    law = design.law
    s = cl.symbols
    U, W = cl.A_hat_dot, cl.theta_u_hat_dot
    coef_A = ca.jacobian(worst, s.A_star).T if U.numel() else ca.SX(0, 1)
    coef_T = -ca.jacobian(worst, s.theta_u_star).T if W.numel() else ca.SX(0, 1)
    w, th = law.weight_slices(), law.theta_slices()
    solved_u: list[ca.SX] = []
    solved_w: list[ca.SX] = []
    known, values = [], []
    for i, _ in law.steps:
        sa, st = w[i][0], th[i]
        cA, cT = coef_A[sa], coef_T[st]
        if known:
            cA, cT = ca.substitute([cA, cT], known, values)
        later = ca.vertcat(U[sa.stop:], W[st.stop:])
        if later.numel() and ca.depends_on(ca.vertcat(cA, cT), later):
            raise DerivationError(f"the step-{i} coefficients read a later step's rate: "
                                  "no step-by-step law")
        Ui = solve_affine(cA, U[sa], f"A_tilde (step {i})")
        Wi = solve_affine(cT, W[st], f"theta_u_tilde (step {i})")
        for name, lw in ((f"A_hat_dot (step {i})", Ui), (f"theta_u_hat_dot (step {i})", Wi)):
            if ca.depends_on(lw, ca.vertcat(s.A_star, s.theta_u_star)):
                raise DerivationError(f"the derived {name} needs the unknown A* or theta_u*")
        solved_u.append(Ui)
        solved_w.append(Wi)
        known += [U[sa], W[st]]
        values += [Ui, Wi]
    A_dot = ca.vertcat(*solved_u) if solved_u else ca.SX(0, 1)
    th_dot = ca.vertcat(*solved_w) if solved_w else ca.SX(0, 1)
    return A_dot, th_dot, coef_A, coef_T


#: Derivations per (design content, gains, hook); the design kept beside its value.
_CACHE: dict[tuple, tuple[StrictFeedbackLaws, Design]] = {}


def derive_strict_feedback_laws(
    design: Design, *, gains: Mapping[str, object] | None = None,
    derivative: DerivativeHook | None = None,
) -> StrictFeedbackLaws:
    """Derive the adaptation laws that cancel the weight-error terms of V_n_dot.

    Parameters
    ----------
    design : Design
        A strict-feedback design.
    gains : mapping, optional
        Overrides of ``k1..kn, lambda1, lambda2, beta`` (numbers or SX symbols).
    derivative : callable, optional
        A wrong virtual-control derivative (:data:`.chain.DerivativeHook`), for the tests.

    Raises
    ------
    DerivationError
        If V_n_dot is not affine in the residuals, a coefficient has no unique root, or a
        law would need A* or theta_u*.
    """
    design = require_design(design)
    key = (design.key(), tuple(sorted((k, id(v) if isinstance(v, ca.SX) else v)
                                      for k, v in (gains or {}).items())), id(derivative))
    hit = _CACHE.get(key)
    if hit is not None and all(not isinstance(v, ca.SX) for v in (gains or {}).values()):
        return hit[0]
    g = resolve_sf_gains(design, gains)
    # lambda1 = 0 switches adaptation off: V_n divides by it, so it is solved as a symbol
    zeroed = {k: ca.SX.sym(k) for k in ("lambda1", "lambda2")
              if isinstance(g[k], (int, float)) and g[k] == 0}
    g_solve = {**g, **zeroed}
    net, law = design.approximator, design.law
    U = ca.SX.sym("A_hat_dot", net.n_A)
    W = ca.SX.sym("theta_u_hat_dot", law.n_theta(design))
    cl = build_loop(design, g_solve, U, W, derivative=derivative, saturated=False,
               held_delta=None)
    res = cl.symbols.residual
    c_res = ca.jacobian(cl.vdot, res) if res.numel() else ca.SX(1, 0)
    if res.numel() and ca.depends_on(c_res, res):
        raise DerivationError("V_n_dot is not affine in the residuals; Assumption 4 cannot "
                              "be applied")
    worst = ca.substitute(cl.vdot, res, ca.DM.zeros(res.shape)) if res.numel() else cl.vdot
    for k in range(res.numel()):
        worst = worst + ca.fabs(c_res[k]) * cl.delta_u[k]
    A_dot, th_dot, coef_A, coef_T = _solve_steps(design, cl, worst)
    resid = ca.substitute([worst], [U, W], [A_dot, th_dot])[0]
    if zeroed:
        syms, vals = list(zeroed.values()), [ca.SX(0)] * len(zeroed)
        A_dot, th_dot = ca.substitute([A_dot, th_dot], syms, vals)
    out = StrictFeedbackLaws(closed=cl, rate_A=U, rate_theta=W, A_hat_dot=A_dot,
                             theta_u_hat_dot=th_dot, worst_case_vdot=worst,
                             coef_A_tilde=coef_A, coef_theta_tilde=coef_T, residual=resid)
    if all(not isinstance(v, ca.SX) for v in (gains or {}).values()):
        if len(_CACHE) >= 16:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = (out, design)
    return out


def strict_feedback_closed_loop(
    design: Design, *, gains: Mapping[str, object] | None = None,
    adaptation: StepAdaptationHook | None = None, derivative: DerivativeHook | None = None,
    saturated: bool = False, held_delta: ca.SX | None = None,
) -> StrictFeedbackClosedLoop:
    """The order-n closed loop with the design's laws (solved from V_n), or a hook's.

    Parameters
    ----------
    design : Design
    gains : mapping, optional
        Overrides (numbers or SX symbols).
    adaptation : callable, optional
        :data:`StepAdaptationHook` instead of the derived laws.
    derivative : callable, optional
        A wrong virtual-control derivative: the controller runs it, its laws are solved
        for it.
    saturated, held_delta
        As :func:`srwnn.symbolic.laws.error_dynamics.build_closed_loop` takes them.
    """
    design = require_design(design)
    laws = derive_strict_feedback_laws(design, gains=gains, derivative=derivative)
    cl = laws.closed
    if adaptation is None:
        A_dot, th_dot = laws.A_hat_dot, laws.theta_u_hat_dot
    else:
        A_dot, th_dot = hook_laws(design, cl, adaptation)
    g = resolve_sf_gains(design, gains)
    base = ChainSymbols(x=cl.symbols.x, ref=cl.symbols.ref, A=cl.symbols.A_hat,
                        mem=cl.symbols.mem, theta_u=cl.symbols.theta_u_hat,
                        rate_A=laws.rate_A, rate_theta=laws.rate_theta)
    # the rates as the laws: built as expressions, so the chain's d alpha / d A_hat A_hat'
    # is the law the controller runs
    fresh = build_loop(design, g, laws.rate_A, laws.rate_theta, derivative=derivative,
                  saturated=saturated, held_delta=held_delta, base=base)
    subs = [laws.rate_A, laws.rate_theta]
    vals = [A_dot, th_dot]
    fields = {}
    for name in ("E", "E_dot", "delta", "v", "vdot", "delta_u", "delta_u_hat"):
        fields[name] = ca.substitute([getattr(fresh, name)], subs, vals)[0]
    chain = substitute_chain(fresh.chain, subs, vals)
    omega = {i: ca.substitute([o], subs, vals)[0] for i, o in fresh.omega.items()}
    return StrictFeedbackClosedLoop(
        symbols=StrictFeedbackLoopSymbols(
            x=base.x, ref=base.ref, A_hat=base.A, mem=base.mem, theta_u_hat=base.theta_u,
            A_star=fresh.symbols.A_star, theta_u_star=fresh.symbols.theta_u_star,
            residual=fresh.symbols.residual),
        gains=dict(g), design=design, chain=chain, omega=omega, A_hat_dot=A_dot,
        theta_u_hat_dot=th_dot, A_tilde=fresh.A_tilde, theta_u_tilde=fresh.theta_u_tilde,
        **fields)


def hook_laws(design: Design, cl: StrictFeedbackClosedLoop, hook: StepAdaptationHook
              ) -> tuple[ca.SX, ca.SX]:
    """A hook's laws at the loop's signals (the chain's rates still the unknowns)."""
    g = cl.gains
    A_parts, T_parts = [], []
    for i, net in design.law.steps:
        grad = (cl.chain.taylor[i] if net.law_gradient == "ad" else cl.chain.own_gradient[i])
        a, t = hook(i, grad, cl.chain.z[i - 1], cl.chain.Lambda[i], lambda1=g["lambda1"],
                    lambda2=g["lambda2"])
        A_parts.append(ca.SX(a))
        T_parts.append(ca.SX(t))
    A = ca.vertcat(*A_parts) if A_parts else ca.SX(0, 1)
    T = ca.vertcat(*T_parts) if T_parts else ca.SX(0, 1)
    # a hook law at step j reads z_j, which reads the earlier rates: insert them in order
    return _insert_in_order(design, cl, A, T)


def _insert_in_order(design: Design, cl: StrictFeedbackClosedLoop, A: ca.SX, T: ca.SX
                     ) -> tuple[ca.SX, ca.SX]:
    w, th = design.law.weight_slices(), design.law.theta_slices()
    U, W = cl.A_hat_dot, cl.theta_u_hat_dot
    known, values, outA, outT = [], [], [], []
    for i, _ in design.law.steps:
        a, t = A[w[i][0]], T[th[i]]
        if known:
            a, t = ca.substitute([a, t], known, values)
        outA.append(a)
        outT.append(t)
        known += [U[w[i][0]], W[th[i]]]
        values += [a, t]
    return (ca.vertcat(*outA) if outA else ca.SX(0, 1),
            ca.vertcat(*outT) if outT else ca.SX(0, 1))


__all__ = ["StepAdaptationHook", "StrictFeedbackLaws", "derive_strict_feedback_laws",
           "hook_laws", "strict_feedback_closed_loop"]
