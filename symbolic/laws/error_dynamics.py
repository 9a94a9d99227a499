"""Closed-loop error dynamics of the SRWNN backstepping design and V3_dot by AD.

The closed loop of the proof of Theorem 1 runs in continuous time with the unsaturated law of
eq. (24). The uncertainty is replaced by its error model, eq. (22),

    Omega = Omega_hat(x | A_hat) + A_tilde^T dOmega_hat/dA_hat + alpha,

with ``alpha`` a free symbol (reconstruction error plus higher-order terms), so that
``x2_dot = F_bar + B_bar delta + Omega`` (eq. 11). The error states are E1 (eq. 12),
E2 = x2 - s (eq. 14), A_tilde = A* - A_hat and theta_u_tilde = theta_u_hat - theta_u*, with A*
and theta_u* constant. Their rates, and V3_dot, are chain-rule products of CasADi Jacobians
with the closed-loop state rates; no derivative is typed here.

The builder has hooks for the wrong designs a verification must reject (a flipped adaptation
sign, a mismatched gain, a dropped gradient component), for a user's own approximator, and for
the effects a real run adds (rudder saturation, a held rudder command).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.control_law import ControlLaw
from srwnn.symbolic.laws.lyapunov import v1, v2
from srwnn.symbolic.laws.signals import aux_names, build_law, measured_size, network_input
from srwnn.symbolic.networks.wavelet import recurrent_sensitivity
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.model import N_HEADING, N_THETA_U
from srwnn.symbolic.validate import scalar_of_part

#: Names of the gains that may be given as CasADi symbols.
GAIN_NAMES = ("k1", "k2", "lambda1", "lambda2", "beta")


#: Signature of an adaptation hook: ``(domega_dA, E2, Lambda_u, lambda1=, lambda2=)`` ->
#: ``(A_hat_dot, theta_u_hat_dot)``; a wrong law here is how the checks are made to fail.
AdaptationHook = Callable[..., tuple[ca.SX, ca.SX]]

#: What the builder is given: ``(symbols, law, domega_dA, gains) -> (A_hat_dot,
#: theta_u_hat_dot)``, the laws at the closed loop's symbols (:func:`hook_rates` turns an
#: :data:`AdaptationHook` into one).
Rates = Callable[..., tuple[ca.SX, ca.SX]]

#: Signature of a Lyapunov candidate: ``(E1, E2, A_tilde, theta_u_tilde, lambda1=,
#: lambda2=) -> V``; the default is V3 of eq. (27).
LyapunovCandidate = Callable[..., ca.SX]


@dataclass(frozen=True)
class ClosedLoopSymbols:
    """Free symbols of the closed loop (``dmem_dA`` only in the recurrent gradient mode)."""

    x: ca.SX
    ref: ca.SX
    A_hat: ca.SX
    mem: ca.SX
    theta_u_hat: ca.SX
    A_star: ca.SX
    theta_u_star: ca.SX
    alpha: ca.SX
    dmem_dA: ca.SX | None = None
    aux: ca.SX | None = None
    delta_applied: ca.SX | None = None

    def inputs(self) -> tuple[list[ca.SX], list[str]]:
        """The symbols in the order of :func:`vdot3_function`, with their names.

        A law structure with states adds ``aux``; one whose proof takes the applied command
        as free (command-filtered backstepping) adds ``delta_applied``.
        """
        syms = [self.x, self.ref, self.A_hat, self.mem, self.theta_u_hat, self.A_star,
                self.theta_u_star, self.alpha]
        names = ["x", "ref", "A_hat", "mem", "theta_u_hat", "A_star", "theta_u_star", "alpha"]
        for name in ("dmem_dA", "aux", "delta_applied"):
            if getattr(self, name) is not None:
                syms.append(getattr(self, name))
                names.append(name)
        return syms, names


@dataclass(frozen=True)
class ClosedLoop:
    """Every signal of the continuous closed loop, as CasADi expressions of its symbols.

    Attributes
    ----------
    symbols : ClosedLoopSymbols
    gains : dict
        ``k1, k2, lambda1, lambda2, beta`` as used (floats or SX symbols).
    design : Design
        The design the loop was built from (with a given approximator folded in).
    F_bar, B_bar : casadi.SX
        The nominal model of the control law at the measured state.
    law : ControlLaw
        Eq. (24) and its signals (E1, E2, Lambda_u, delta_u_hat, ...).
    omega_hat, domega_dA : casadi.SX
        The approximator's output and the gradient dOmega_hat/dA_hat that the adaptation
        law is given (a user network's own ``dy_dA`` output).
    omega : casadi.SX
        The error model of Omega, eq. (22), with the CasADi Jacobian of ``omega_hat`` as
        its Taylor coefficient (the SRWNN's mode gradient, equal to it when truncated).
    delta : casadi.SX
        The rudder command that enters the plant.
    x_dot : casadi.SX
        ``[x2, F_bar + B_bar delta + Omega]``, eqs. (10)-(11).
    A_hat_dot, theta_u_hat_dot : casadi.SX
        The adaptation laws in use (eqs. 25-26 by default).
    E1, E2, A_tilde, theta_u_tilde : casadi.SX
        The error states.
    E1_dot, E2_dot, A_tilde_dot, theta_u_tilde_dot : casadi.SX
        Their rates along the closed loop, by the chain rule on CasADi Jacobians.
    delta_u : casadi.SX
        The bound ``theta_u*^T Lambda_u`` of Assumption 4 (eq. 23).
    v1, v2, v3 : casadi.SX
        Eqs. (15), (18), (27).
    vdot1, vdot2, vdot3 : casadi.SX
        Their time derivatives along the closed loop, by AD.
    """

    symbols: ClosedLoopSymbols
    gains: dict[str, object]
    design: Design
    F_bar: ca.SX
    B_bar: ca.SX
    law: ControlLaw
    omega_hat: ca.SX
    domega_dA: ca.SX
    omega: ca.SX
    delta: ca.SX
    x_dot: ca.SX
    A_hat_dot: ca.SX
    theta_u_hat_dot: ca.SX
    E1: ca.SX
    E2: ca.SX
    A_tilde: ca.SX
    theta_u_tilde: ca.SX
    E1_dot: ca.SX
    E2_dot: ca.SX
    A_tilde_dot: ca.SX
    theta_u_tilde_dot: ca.SX
    delta_u: ca.SX
    v1: ca.SX
    v2: ca.SX
    v3: ca.SX
    vdot1: ca.SX
    vdot2: ca.SX
    vdot3: ca.SX

    def function(self, outputs: tuple[str, ...] = ("v3", "vdot3")) -> ca.Function:
        """Wrap the named attributes as a CasADi Function of the closed-loop symbols."""
        syms, names = self.symbols.inputs()
        return ca.Function(
            "closed_loop", syms, [getattr(self, name) for name in outputs], names,
            list(outputs),
        )


def symbolic_gains(names: tuple[str, ...] = GAIN_NAMES) -> dict[str, ca.SX]:
    """Fresh scalar SX symbols for the named gains (for proofs that cover every value)."""
    for name in names:
        if name not in GAIN_NAMES:
            raise ValueError(f"gain name must be one of {GAIN_NAMES}, got {name!r}")
    return {name: ca.SX.sym(name) for name in names}


def resolve_gains(params: ControllerParams, gains: Mapping[str, object] | None,
                  settings: tuple[str, ...] = ()) -> dict[str, object]:
    """The law's gains of ``params`` with ``gains`` overrides (numbers or SX symbols).

    ``settings`` names the modification's settings that may be overridden as well (the
    proofs keep them symbolic); they are passed through, not read from ``params``.

    Raises
    ------
    ValueError
        For an override that is neither a gain nor one of ``settings``.
    """
    out: dict[str, object] = {name: getattr(params, name) for name in GAIN_NAMES}
    for name, value in (gains or {}).items():
        if name not in GAIN_NAMES + tuple(settings):
            raise ValueError(f"gain name must be one of {GAIN_NAMES + tuple(settings)}, "
                             f"got {name!r}")
        out[name] = value
    return out


def hook_rates(hook: AdaptationHook) -> Rates:
    """An :data:`AdaptationHook` as the builder's :data:`Rates`."""

    def rates(sym: ClosedLoopSymbols, law: ControlLaw, domega_dA: ca.SX, g: dict
              ) -> tuple[ca.SX, ca.SX]:
        return hook(domega_dA, law.errors[1], law.Lambda_u, lambda1=g["lambda1"],
                    lambda2=g["lambda2"])

    return rates


def build_closed_loop(
    design: Design,
    rates: Rates,
    *,
    gains: Mapping[str, object] | None = None,
    saturated: bool = False,
    held_delta: ca.SX | None = None,
    lyapunov: LyapunovCandidate | None = None,
) -> ClosedLoop:
    """Build the continuous closed-loop error dynamics and V1, V2, V3 with their rates.

    This is the symbolic, continuous-time loop of the proof of Theorem 1 (eq. 24
    unsaturated, Omega by its error model eq. 22), in error coordinates; it simulates
    nothing. The sampled plant loop (controller, zero-order hold, RK4 plant) that
    ``simulate`` runs is :func:`srwnn.numeric.simulate.rollout.sampled_step_function`, as a
    python-control system :func:`srwnn.numeric.simulate.control_systems.sampled_loop_nlsys`.

    This is the builder; :func:`srwnn.symbolic.laws.closed_loop.closed_loop` gives it the
    design's own laws (the laws solved from V3 plus the modification), and
    :func:`srwnn.symbolic.law_derivation.derive_adaptation_laws` unknown rates to solve for.

    Parameters
    ----------
    design : Design
        Gains, network, nominal model, Lyapunov candidate.
    rates : callable
        :data:`Rates`: ``(symbols, law, domega_dA, gains) -> (A_hat_dot,
        theta_u_hat_dot)``.
    gains : mapping, optional
        Overrides for ``k1, k2, lambda1, lambda2, beta``; values may be SX symbols
        (:func:`symbolic_gains`) so that a proof covers every value. ``beta`` as the number
        0 gives the ``sign(E2)`` robust term.
    saturated : bool
        Feed the plant the clipped command (``params.delta_max``) instead of eq. (24)
        unsaturated (the proof's assumption).
    held_delta : casadi.SX, optional
        Feed the plant this command instead (a zero-order-held sample); ``saturated`` is
        then ignored.
    lyapunov : callable, optional
        ``(E1, E2, A_tilde, theta_u_tilde, lambda1=, lambda2=) -> V`` used as ``v3`` (and
        differentiated into ``vdot3``); eq. (27) by default.

    Returns
    -------
    ClosedLoop

    Notes
    -----
    The SRWNN memory ``phi_jk(n-1)`` is a discrete delay; over the continuous flow between
    samples it is held, so its rate is zero here (as is ``dmem_dA``'s). The reference's third
    derivative never enters: E1, E2 depend on ``psi_d`` and ``psi_d_dot`` only.
    """
    design = require_design(design)
    params = design.params
    law_settings = tuple(design.law.settings())
    g = resolve_gains(params, gains, tuple(design.modification.settings()) + law_settings)
    net = design.approximator
    recurrent = net.recurrent
    n_mem, n_A = net.n_mem, net.n_A
    n_aux = len(aux_names(design))
    sym = ClosedLoopSymbols(
        x=ca.SX.sym("x", measured_size(design)),
        ref=ca.SX.sym("ref", 3),
        A_hat=ca.SX.sym("A_hat", n_A),
        mem=ca.SX.sym("mem", n_mem),
        theta_u_hat=ca.SX.sym("theta_u_hat", N_THETA_U),
        A_star=ca.SX.sym("A_star", n_A),
        theta_u_star=ca.SX.sym("theta_u_star", N_THETA_U),
        alpha=ca.SX.sym("alpha"),
        dmem_dA=ca.SX.sym("dmem_dA", n_mem, n_A) if recurrent else None,
        aux=ca.SX.sym("aux", n_aux) if n_aux else None,
        delta_applied=(ca.SX.sym("delta_applied") if design.law.free_command
                       and held_delta is None else None),
    )
    omega_hat, mem_next, own_grad = net.function(
        network_input(design, sym.x, sym.ref, sym.aux), sym.mem, sym.A_hat)
    if recurrent:
        taylor, _ = recurrent_sensitivity(omega_hat, mem_next, sym.mem, sym.A_hat,
                                          sym.dmem_dA)
    else:
        taylor = ca.jacobian(omega_hat, sym.A_hat).T
    # eq. (22) expands Omega* around A_hat with dOmega_hat/dA_hat: differentiate the
    # network here rather than trust a user's dy_dA output, which only the adaptation hook
    # is given, so that a wrong dy_dA leaves A_tilde terms in V3_dot (in the recurrent mode
    # the expansion uses the total derivative, docs/paper-notes.md 6)
    domega_dA = (taylor if (net.law_gradient == "ad" or recurrent)
                 else ca.reshape(own_grad, n_A, 1))
    heading = sym.x[:N_HEADING]
    F_bar = design.plant.nominal_F(heading)
    B_bar = design.plant.nominal_B(heading)
    lyapunov = design.lyapunov if lyapunov is None else lyapunov

    signals, _ = build_law(
        design, sym.x, sym.ref, omega_hat, sym.theta_u_hat, sym.aux,
        gains={"k1": g["k1"], "k2": g["k2"], "beta": g["beta"]},
        delta_max=params.delta_max if saturated else math.inf,
        overrides={k: g[k] for k in law_settings if k in g and isinstance(g[k], ca.SX)})
    law = signals.law
    if held_delta is not None:
        delta = held_delta
    elif sym.delta_applied is not None:
        delta = sym.delta_applied  # any command: the structure claims V3_dot ignores it
    else:
        delta = law.delta
    A_tilde = sym.A_star - sym.A_hat
    theta_u_tilde = sym.theta_u_hat - sym.theta_u_star
    omega = omega_hat + ca.dot(A_tilde, taylor) + sym.alpha  # eq. (22)
    n_extra = sym.x.numel() - N_HEADING  # measured extras (v): V3 does not depend on them
    x_dot = ca.vertcat(sym.x[1], F_bar + B_bar * delta + omega,
                       ca.SX.zeros(n_extra))  # eq. (11)
    A_hat_dot, theta_u_hat_dot = rates(sym, law, domega_dA, g)
    # psi_d's third derivative never matters: no error state depends on ref[2] (= psi_d_ddot),
    # so whatever its rate, it meets a zero Jacobian column.
    ref_dot = ca.vertcat(sym.ref[1], sym.ref[2], 0)
    z = ca.vertcat(sym.x, sym.ref, sym.A_hat, sym.theta_u_hat)
    z_dot = ca.vertcat(x_dot, ref_dot, A_hat_dot, theta_u_hat_dot)
    if sym.aux is not None:
        # the law's states at their continuous rates; a kept previous command is held
        held = n_aux - len(design.law.states)
        z = ca.vertcat(z, sym.aux)
        z_dot = ca.vertcat(z_dot, signals.rates(delta), ca.SX.zeros(held))

    def rate(expr: ca.SX) -> ca.SX:
        # d/dt along the closed loop; A*, theta_u*, mem (held) have zero rate.
        return ca.mtimes(ca.jacobian(expr, z), z_dot)

    E1, E2 = law.errors  # the errors V3 is written in (E1, E2 for eq. 24)
    V1 = v1(E1)
    V2 = v2(E1, E2)
    V3 = scalar_of_part("lyapunov", lyapunov, E1, E2, A_tilde, theta_u_tilde,
                        lambda1=g["lambda1"], lambda2=g["lambda2"])
    return ClosedLoop(
        symbols=sym, gains=g, design=design, F_bar=F_bar, B_bar=B_bar, law=law,
        omega_hat=omega_hat,
        domega_dA=domega_dA, omega=omega, delta=delta, x_dot=x_dot, A_hat_dot=A_hat_dot,
        theta_u_hat_dot=theta_u_hat_dot, E1=E1, E2=E2, A_tilde=A_tilde,
        theta_u_tilde=theta_u_tilde, E1_dot=rate(E1), E2_dot=rate(E2),
        A_tilde_dot=rate(A_tilde), theta_u_tilde_dot=rate(theta_u_tilde),
        delta_u=ca.dot(sym.theta_u_star, law.Lambda_u), v1=V1, v2=V2, v3=V3,
        vdot1=rate(V1), vdot2=rate(V2), vdot3=rate(V3),
    )


def vdot3_bound_expression(
    E1: object, E2: object, delta_u_hat: object, *, k1: object, k2: object, beta: object
) -> object:
    """``-K1 E1^2 - K2 E2^2 + delta_u_hat beta |E2| / (|E2| + beta)``.

    This is the bound that :mod:`srwnn.verification.proofs.theorem1` proves for V3_dot under
    Assumption 4. For the number ``beta = 0`` the last term is identically zero (the
    ``sign(E2)`` controller), which avoids the 0/0 of the quotient at ``E2 = 0``.
    """
    base = -k1 * E1**2 - k2 * E2**2
    if isinstance(beta, (int, float)) and beta == 0:
        return base
    return base + delta_u_hat * beta * ca.fabs(E2) / (ca.fabs(E2) + beta)


def vdot3_bound_function(
    design: Design, *, gains: Mapping[str, object] | None = None
) -> ca.Function:
    """The proved upper bound of V3_dot at the design's gains, as a CasADi Function.

    Returns
    -------
    casadi.Function
        ``(E1, E2, delta_u_hat) -> bound`` with
        ``bound = -K1 E1^2 - K2 E2^2 + delta_u_hat beta |E2| / (|E2| + beta)``.
    """
    g = resolve_gains(require_design(design).params, gains)
    E1, E2, dh = ca.SX.sym("E1"), ca.SX.sym("E2"), ca.SX.sym("delta_u_hat")
    bound = vdot3_bound_expression(E1, E2, dh, k1=g["k1"], k2=g["k2"], beta=g["beta"])
    free = [v for v in (g[n] for n in ("k1", "k2", "beta")) if isinstance(v, ca.SX)]
    return ca.Function(
        "vdot3_bound", [E1, E2, dh, *free], [bound],
        ["E1", "E2", "delta_u_hat", *[str(v) for v in free]], ["bound"],
    )
