"""The order-n continuous closed loop and V_n_dot by AD (see :mod:`.derivation` for the
statement), with the adaptation rates given: expressions, or the unknowns a derivation
solves for.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.design import Design
from srwnn.symbolic.laws.control_law import saturate
from srwnn.symbolic.laws.strict_feedback.chain import (
    Chain,
    ChainSymbols,
    DerivativeHook,
    build_chain,
    chain_symbols,
)


def gain_names(design: Design) -> tuple[str, ...]:
    """``k1..kn, lambda1, lambda2, beta``."""
    n = design.law.order
    return (*(f"k{i}" for i in range(1, n + 1)), "lambda1", "lambda2", "beta")


def symbolic_sf_gains(design: Design, names: tuple[str, ...] | None = None
                      ) -> dict[str, ca.SX]:
    """Fresh SX symbols for the named gains (all by default), for proofs at every value."""
    names = gain_names(design) if names is None else names
    for name in names:
        if name not in gain_names(design):
            raise ValueError(f"gain name must be one of {gain_names(design)}, got {name!r}")
    return {name: ca.SX.sym(name) for name in names}


def resolve_sf_gains(design: Design, gains: Mapping[str, object] | None
                     ) -> dict[str, object]:
    """The law's gains (K_i of the law; lambda1, lambda2, beta of params) with overrides.

    Raises
    ------
    ValueError
        For an override that is not a gain of this law, naming it.
    """
    law, p = design.law, design.params
    out: dict[str, object] = {f"k{i}": k for i, k in enumerate(law.gains, start=1)}
    out.update(lambda1=p.lambda1, lambda2=p.lambda2, beta=p.beta)
    for name, value in (gains or {}).items():
        if name not in out:
            raise ValueError(f"gain name must be one of {tuple(out)}, got {name!r}")
        out[name] = value
    return out


@dataclass(frozen=True)
class StrictFeedbackLoopSymbols:
    """Free symbols of the order-n closed loop."""

    x: ca.SX
    ref: ca.SX
    A_hat: ca.SX
    mem: ca.SX
    theta_u_hat: ca.SX
    A_star: ca.SX
    theta_u_star: ca.SX
    residual: ca.SX
    dmem_dA: None = None

    def inputs(self) -> tuple[list[ca.SX], list[str]]:
        """The symbols in Function order, with their names."""
        syms = [self.x, self.ref, self.A_hat, self.mem, self.theta_u_hat, self.A_star,
                self.theta_u_star, self.residual]
        return syms, ["x", "ref", "A_hat", "mem", "theta_u_hat", "A_star", "theta_u_star",
                      "residual"]


@dataclass(frozen=True)
class StrictFeedbackClosedLoop:
    """Every signal of the order-n continuous closed loop (module docstring).

    Attributes
    ----------
    symbols : StrictFeedbackLoopSymbols
    gains : dict
    design : Design
    chain : Chain
        The virtual controls, with the rates in use.
    E, E_dot : casadi.SX
        ``[z_1..z_n]`` and their rates along the loop.
    omega : dict
        Per approximated step, its error model (eq. 22).
    delta : casadi.SX
        The command entering the plant.
    A_hat_dot, theta_u_hat_dot : casadi.SX
        The adaptation rates in use.
    A_tilde, theta_u_tilde : casadi.SX
    delta_u : casadi.SX
        ``theta_i*^T Lambda_i`` per approximated step (Assumption 4).
    delta_u_hat : casadi.SX
        ``theta_i^T Lambda_i`` per approximated step.
    v, vdot : casadi.SX
        V_n and its rate along the loop, by AD.
    """

    symbols: StrictFeedbackLoopSymbols
    gains: dict[str, object]
    design: Design
    chain: Chain
    E: ca.SX
    E_dot: ca.SX
    omega: dict[int, ca.SX]
    delta: ca.SX
    A_hat_dot: ca.SX
    theta_u_hat_dot: ca.SX
    A_tilde: ca.SX
    theta_u_tilde: ca.SX
    delta_u: ca.SX
    delta_u_hat: ca.SX
    v: ca.SX
    vdot: ca.SX

    def function(self, outputs: tuple[str, ...] = ("v", "vdot")) -> ca.Function:
        """The named attributes as a Function of the closed-loop symbols (and SX gains)."""
        syms, names = self.symbols.inputs()
        free = [(k, v) for k, v in self.gains.items() if isinstance(v, ca.SX)]
        return ca.Function("strict_feedback_loop", syms + [v for _, v in free],
                           [getattr(self, o) for o in outputs], names + [k for k, _ in free],
                           list(outputs))


def build_loop(design: Design, g: Mapping[str, object], rate_A: ca.SX, rate_theta: ca.SX, *,
               derivative: DerivativeHook | None, saturated: bool,
               held_delta: ca.SX | None, base: ChainSymbols | None = None
               ) -> StrictFeedbackClosedLoop:
    """The closed loop with the given adaptation rates (expressions or unknown symbols)."""
    law, net = design.law, design.approximator
    b = chain_symbols(law, design) if base is None else base
    sym = ChainSymbols(x=b.x, ref=b.ref, A=b.A, mem=b.mem, theta_u=b.theta_u,
                       rate_A=rate_A, rate_theta=rate_theta)
    chain = build_chain(design, sym, g, derivative=derivative)
    m = len(law.steps)
    loop = StrictFeedbackLoopSymbols(
        x=sym.x, ref=sym.ref, A_hat=sym.A, mem=sym.mem, theta_u_hat=sym.theta_u,
        A_star=ca.SX.sym("A_star", net.n_A), theta_u_star=ca.SX.sym("theta_u_star",
                                                                    law.n_theta(design)),
        residual=ca.SX.sym("residual", m))
    n = law.order
    delta = chain.u
    if held_delta is not None:
        delta = held_delta
    elif saturated:
        delta = saturate(chain.u, design.params.delta_max)
    x_dot = chain.x_dot_nominal
    if delta is not chain.u:
        fhat, gg = design.plant.nominal_f(sym.x), design.plant.g(sym.x)
        x_dot = ca.vertcat(x_dot[: n - 1], fhat[n - 1] + gg[n - 1] * delta)
    filt = sym.mem[law.filter_slice()]
    s = ca.vertcat(sym.x, sym.ref, sym.A, sym.theta_u, filt)
    s_dot = ca.vertcat(x_dot, ca.vertcat(sym.ref[1:], 0), rate_A, rate_theta,
                       chain.filter_rate)
    w, th = law.weight_slices(), law.theta_slices()
    omega, du, du_hat = {}, [], []
    for k, (i, _) in enumerate(law.steps):
        sa = w[i][0]
        omega[i] = (chain.omega_hat[i] + ca.dot(loop.A_star[sa] - sym.A[sa], chain.taylor[i])
                    + loop.residual[k])  # eq. (22)
        du.append(ca.dot(loop.theta_u_star[th[i]], chain.Lambda[i]))
        du_hat.append(chain.delta_hat[i])
    E = ca.vertcat(*chain.z)
    E_dot = ca.vertcat(*[ca.mtimes(ca.jacobian(chain.z[i - 1], s), s_dot)
                         + omega.get(i, 0) for i in range(1, n + 1)])
    A_tilde = loop.A_star - sym.A
    theta_tilde = sym.theta_u - loop.theta_u_star
    Es, Ats, Tts = (ca.SX.sym("E", n), ca.SX.sym("A_tilde", net.n_A),
                    ca.SX.sym("theta_tilde", law.n_theta(design)))
    V = design.lyapunov(Es, Ats, Tts, lambda1=g["lambda1"], lambda2=g["lambda2"])
    Vdot = (ca.mtimes(ca.jacobian(V, Es), E_dot) + ca.mtimes(ca.jacobian(V, Ats), -rate_A)
            + ca.mtimes(ca.jacobian(V, Tts), rate_theta))
    at = [Es, Ats, Tts]
    to = [E, A_tilde, theta_tilde]
    return StrictFeedbackClosedLoop(
        symbols=loop, gains=dict(g), design=design, chain=chain, E=E, E_dot=E_dot,
        omega=omega, delta=delta, A_hat_dot=rate_A, theta_u_hat_dot=rate_theta,
        A_tilde=A_tilde, theta_u_tilde=theta_tilde,
        delta_u=ca.vertcat(*du) if du else ca.SX(0, 1),
        delta_u_hat=ca.vertcat(*du_hat) if du_hat else ca.SX(0, 1),
        v=ca.substitute([V], at, to)[0], vdot=ca.substitute([Vdot], at, to)[0])


def substitute_chain(chain: Chain, subs: list[ca.SX], vals: list[ca.SX]) -> Chain:
    """``chain`` with ``subs`` replaced by ``vals`` in every signal."""
    def one(e: ca.SX) -> ca.SX:
        return ca.substitute([e], subs, vals)[0]

    def many(d: dict[int, ca.SX]) -> dict[int, ca.SX]:
        return {k: one(v) for k, v in d.items()}

    return Chain(z=tuple(one(e) for e in chain.z), alpha=tuple(one(e) for e in chain.alpha),
                 alpha_dot=tuple(one(e) for e in chain.alpha_dot),
                 omega_hat=many(chain.omega_hat), taylor=many(chain.taylor),
                 own_gradient=many(chain.own_gradient), Lambda=many(chain.Lambda),
                 delta_hat=many(chain.delta_hat), robust=many(chain.robust),
                 x_dot_nominal=one(chain.x_dot_nominal), mem_next=one(chain.mem_next),
                 filter_rate=one(chain.filter_rate))


def filter_update(design: Design, chain: Chain, mem: ca.SX) -> ca.SX:
    """The memory after one sample: the networks' next memory and, with DSC, each filter
    advanced exactly over T with its input held (``abar + (alpha - abar)(1 - e^(-T/tau))``)."""
    law = design.law
    if law.derivatives != "dsc":
        return chain.mem_next
    fs = law.filter_slice()
    a = 1.0 - math.exp(-design.params.T / law.filter_tau)
    filt = mem[fs]
    nxt = [filt[k] + a * (chain.alpha[k] - filt[k]) for k in range(law.order - 1)]
    return ca.vertcat(chain.mem_next[: fs.start], *nxt, chain.mem_next[fs.stop:])


__all__ = ["StrictFeedbackClosedLoop", "StrictFeedbackLoopSymbols", "build_loop",
           "filter_update", "gain_names", "resolve_sf_gains", "substitute_chain",
           "symbolic_sf_gains"]
