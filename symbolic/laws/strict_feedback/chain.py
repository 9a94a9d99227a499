"""The virtual controls of order-n backstepping, and their time derivatives by AD.

For the plant ``x_i' = f_i + g_i x_(i+1)`` (``x_n' = f_n + g_n u``) with the known part
``nominal_f``, the errors and virtual controls are (``alpha_0 = y_d``)

    z_1 = x_1 - y_d,   z_i = x_i - alpha_(i-1),
    alpha_i = (-K_i z_i - g_(i-1) z_(i-1) - nominal_f_i - Omega_hat_i - robust_i
               + alpha_(i-1)') / g_i,                                   u = alpha_n,

``robust_i = delta_hat_i z_i / (|z_i| + beta)`` with ``delta_hat_i = theta_i^T Lambda_i``,
``Lambda_i = [1, |x_1|, ..., |x_i|]`` (eqs. 23-24 at every approximated step; a step without
an approximator has neither Omega_hat_i nor robust_i). For n = 2, g_1 = 1, f_1 = 0 this is
eqs. (12)-(14) and (24).

``alpha_(i-1)'`` is never typed. With exact derivatives it is CasADi's Jacobian of
``alpha_(i-1)`` along the known part of the closed loop: the states through the nominal
``nominal_f_k + g_k x_(k+1)``, the reference through its next derivative, the weights and
the robust-term weights through their adaptation rates (the laws, or the unknown rates a
derivation solves for); the networks' memory is held between samples (rate 0, the paper's
reading, docs/paper-notes.md 6). With dynamic surface control (``"dsc"``) it is the rate
``(alpha_(i-1) - abar_(i-1)) / tau`` of a first-order filter whose state ``abar_(i-1)``
replaces ``alpha_(i-1)`` in ``z_i`` (Swaroop et al., IEEE TAC 2000): no nested derivatives,
a graph that grows linearly in n, and a filter error that the proofs leave as a stated term.

A ``derivative`` hook replaces how ``alpha_(i-1)'`` is assembled from its terms: a wrong
derivative (a dropped rate term) is how the checks are made to fail.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.laws.control_law import boundary_layer

#: ``(step i, terms) -> alpha_(i-1)'``: ``terms`` maps ``"state"``, ``"reference"``,
#: ``"weights"`` (and ``"filter"`` with DSC) to their contributions; the default sums them.
DerivativeHook = Callable[[int, Mapping[str, ca.SX]], ca.SX]


def sum_terms(step: int, terms: Mapping[str, ca.SX]) -> ca.SX:
    """The right derivative: every term of the chain rule."""
    out = ca.SX(0)
    for value in terms.values():
        out = out + value
    return out


@dataclass(frozen=True)
class ChainSymbols:
    """The symbols the chain is built on (rates are unknowns in a derivation)."""

    x: ca.SX
    ref: ca.SX
    A: ca.SX
    mem: ca.SX
    theta_u: ca.SX
    rate_A: ca.SX
    rate_theta: ca.SX


@dataclass(frozen=True)
class Chain:
    """Every signal of the virtual-control chain, as expressions of :class:`ChainSymbols`.

    Attributes
    ----------
    z, alpha, alpha_dot : tuple of casadi.SX
        ``z_1..z_n``; ``alpha_1..alpha_n`` (``alpha_n`` the unsaturated command); the
        ``alpha_(i-1)'`` step i used (``alpha_0' = y_d'``).
    omega_hat, taylor, own_gradient, Lambda, delta_hat, robust : dict
        Per approximated step: the network's output, CasADi's gradient of it in the step's
        weights (the error model's, eq. 22), the network's own ``dy_dA``, the regressor,
        ``theta_i^T Lambda_i`` and the robust term.
    x_dot_nominal : casadi.SX
        ``nominal_f_k + g_k x_(k+1)`` for k < n, and ``nominal_f_n + g_n alpha_n``.
    mem_next : casadi.SX
        The networks' next memory (the DSC filter entries unchanged: the controller
        advances them).
    filter_rate : casadi.SX
        ``(alpha_i - abar_i) / tau`` for i < n with DSC; empty otherwise.
    """

    z: tuple[ca.SX, ...]
    alpha: tuple[ca.SX, ...]
    alpha_dot: tuple[ca.SX, ...]
    omega_hat: dict[int, ca.SX]
    taylor: dict[int, ca.SX]
    own_gradient: dict[int, ca.SX]
    Lambda: dict[int, ca.SX]
    delta_hat: dict[int, ca.SX]
    robust: dict[int, ca.SX]
    x_dot_nominal: ca.SX
    mem_next: ca.SX
    filter_rate: ca.SX

    @property
    def u(self) -> ca.SX:
        """The unsaturated command ``alpha_n``."""
        return self.alpha[-1]


def chain_symbols(law: object, design: object, prefix: str = "") -> ChainSymbols:
    """Fresh symbols of the chain of ``design`` (its law's sizes)."""
    n, net = law.order, design.approximator
    m = law.n_theta(design)
    return ChainSymbols(
        x=ca.SX.sym(prefix + "x", n), ref=ca.SX.sym(prefix + "ref", n + 1),
        A=ca.SX.sym(prefix + "A", net.n_A), mem=ca.SX.sym(prefix + "mem", net.n_mem),
        theta_u=ca.SX.sym(prefix + "theta_u", m),
        rate_A=ca.SX.sym("A_hat_dot", net.n_A), rate_theta=ca.SX.sym("theta_u_hat_dot", m))


def build_chain(design: object, sym: ChainSymbols, gains: Mapping[str, object], *,
                derivative: DerivativeHook | None = None) -> Chain:
    """Build ``z_i``, ``alpha_i`` and their derivatives (module docstring).

    Parameters
    ----------
    design : Design
        A design whose law is the strict-feedback law.
    sym : ChainSymbols
    gains : mapping
        ``k1..kn`` and ``beta`` (numbers or SX symbols).
    derivative : callable, optional
        :data:`DerivativeHook`; the chain rule's sum by default.
    """
    law, plant = design.law, design.plant
    n = law.order
    derivative = sum_terms if derivative is None else derivative
    x, ref = sym.x, sym.ref
    fhat, g = plant.nominal_f(x), plant.g(x)
    ref_dot = ca.vertcat(ref[1:], 0)  # y_d^(n+1) meets a zero Jacobian column
    w = law.weight_slices()
    th = law.theta_slices()
    steps = dict(law.steps)
    filt = sym.mem[law.filter_slice()]
    z, alpha, alpha_dot = [], [], []
    out: dict[str, dict[int, ca.SX]] = {k: {} for k in (
        "omega_hat", "taylor", "own", "Lambda", "delta_hat", "robust")}
    mem_next = [sym.mem]
    x_dot = [fhat[k] + g[k] * x[k + 1] for k in range(n - 1)]
    for i in range(1, n + 1):
        if i == 1:
            zi = x[0] - ref[0]
            adot = derivative(1, {"reference": ref[1]})
        elif law.derivatives == "dsc":
            zi = x[i - 1] - filt[i - 2]
            adot = derivative(i, {"filter": (alpha[i - 2] - filt[i - 2]) / law.filter_tau})
        else:
            zi = x[i - 1] - alpha[i - 2]
            prev = alpha[i - 2]
            xs = x[: i - 1]
            if ca.depends_on(prev, x[i - 1:]):  # the chain rule below reads x_1..x_(i-1)
                raise ValueError(f"approximators[{i - 1}]: alpha_{i - 1} must depend on "
                                 f"x_1..x_{i - 1} only; its input map reads a later state")
            terms = {
                "state": ca.mtimes(ca.jacobian(prev, xs), ca.vertcat(*x_dot[: i - 1])),
                "reference": ca.mtimes(ca.jacobian(prev, ref), ref_dot),
                "weights": (ca.mtimes(ca.jacobian(prev, sym.A), sym.rate_A)
                            + ca.mtimes(ca.jacobian(prev, sym.theta_u), sym.rate_theta)),
            }
            adot = derivative(i, terms)
        num = -gains[f"k{i}"] * zi - fhat[i - 1] + adot
        if i > 1:
            num = num - g[i - 2] * z[i - 2]
        if i in steps:
            net = steps[i]
            sa, sm = w[i]
            Ai = sym.A[sa]
            y, mnext, own = net.function(net.inputs(x, ref), sym.mem[sm], Ai)
            lam = ca.vertcat(1, *[ca.fabs(x[k]) for k in range(i)])
            dh = ca.dot(sym.theta_u[th[i]], lam)
            rob = dh * boundary_layer(zi, gains["beta"])
            num = num - y - rob
            out["omega_hat"][i], out["own"][i] = y, ca.reshape(own, net.n_A, 1)
            out["taylor"][i] = ca.jacobian(y, Ai).T
            out["Lambda"][i], out["delta_hat"][i], out["robust"][i] = lam, dh, rob
            mem_next.append((sm, mnext))
        z.append(zi)
        alpha_dot.append(adot)
        alpha.append(num / g[i - 1])
    x_dot.append(fhat[n - 1] + g[n - 1] * alpha[-1])
    nxt = sym.mem
    for sm, mnext in mem_next[1:]:
        nxt = ca.vertcat(nxt[: sm.start], mnext, nxt[sm.stop:])
    rate = (ca.vertcat(*[(alpha[k] - filt[k]) / law.filter_tau for k in range(n - 1)])
            if law.derivatives == "dsc" else ca.SX(0, 1))
    return Chain(z=tuple(z), alpha=tuple(alpha), alpha_dot=tuple(alpha_dot),
                 omega_hat=out["omega_hat"], taylor=out["taylor"], own_gradient=out["own"],
                 Lambda=out["Lambda"], delta_hat=out["delta_hat"], robust=out["robust"],
                 x_dot_nominal=ca.vertcat(*x_dot), mem_next=nxt, filter_rate=rate)


__all__ = ["Chain", "ChainSymbols", "DerivativeHook", "build_chain", "chain_symbols",
           "sum_terms"]
