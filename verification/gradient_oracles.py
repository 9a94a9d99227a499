"""Independent oracles for CasADi's dOmega_hat/dA_hat (issue 3, item 5 (a) and (c)).

(a) An SRWNN built again, in sympy, straight from eqs. (6)-(9), with its own parameter
ordering, differentiated by sympy: the truncated gradient is ``dy/dA`` with the memory held,
the recurrent one ``dy/dA + dy/dmem S`` with the memory sensitivity ``S``.
(c) Central finite differences of the CasADi network: of one step with the memory held
(truncated) and of a multi-step rollout from zero memory with the weights held (recurrent:
its exact derivative is the RTRL gradient of the last step).

The closed forms of the paper's gradients (dy/da_k = x_k, ...) are hand-written and so live
in the tests only.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import sympy as sp

from srwnn.symbolic.wavelet_network import srwnn_function


@dataclass(frozen=True)
class OracleResult:
    """Agreement of CasADi's gradient with one oracle.

    Attributes
    ----------
    name : str
    passed : bool
        Whether the worst error is within ``tolerance``.
    error : float
        Worst error over the points (absolute for sympy, normwise relative for FD).
    tolerance : float
    detail : str
    """

    name: str
    passed: bool
    error: float
    tolerance: float
    detail: str


def sympy_srwnn(n_inputs: int, n_wavelets: int) -> dict[str, object]:
    """The SRWNN of eqs. (6)-(8) in sympy, parameters in the order of eq. (9).

    Returns
    -------
    dict
        ``x``, ``mem`` (j-major), ``A`` (lists of symbols), ``y`` (output) and ``mem_next``.
    """
    x = sp.symbols(f"x1:{n_inputs + 1}", real=True)
    a = sp.symbols(f"a1:{n_inputs + 1}", real=True)
    pairs = [(j, k) for j in range(1, n_wavelets + 1) for k in range(1, n_inputs + 1)]
    m = {jk: sp.Symbol(f"m_{jk[0]}_{jk[1]}", real=True) for jk in pairs}
    d = {jk: sp.Symbol(f"d_{jk[0]}_{jk[1]}", positive=True) for jk in pairs}
    th = {jk: sp.Symbol(f"theta_{jk[0]}_{jk[1]}", real=True) for jk in pairs}
    mem = {jk: sp.Symbol(f"phi_{jk[0]}_{jk[1]}_prev", real=True) for jk in pairs}
    w = sp.symbols(f"w1:{n_wavelets + 1}", real=True)

    def phi(z: sp.Expr) -> sp.Expr:  # first derivative of a Gaussian (Section II.2)
        return -z * sp.exp(-z**2 / 2)

    y = sum(a[k] * x[k] for k in range(n_inputs))  # sum_k a_k x_k of eq. (8)
    mem_next = []
    for j in range(1, n_wavelets + 1):
        Phi = sp.Integer(1)
        for k in range(1, n_inputs + 1):
            u = x[k - 1] + th[(j, k)] * mem[(j, k)]  # eq. (7)
            z = (u - m[(j, k)]) / d[(j, k)]  # eq. (6)
            mem_next.append(phi(z))
            Phi *= phi(z)
        y += w[j - 1] * Phi  # eq. (8)
    A = list(a) + [m[p] for p in pairs] + [d[p] for p in pairs] + [th[p] for p in pairs]
    A += list(w)  # eq. (9)
    return {"x": list(x), "mem": [mem[p] for p in pairs], "A": A, "y": y,
            "mem_next": mem_next}


def random_points(
    n_inputs: int, n_wavelets: int, n_points: int, seed: int = 0
) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Random ``(x, mem, A)`` with ``d`` in [0.3, 1.3] and nonzero self-feedback weights."""
    rng = np.random.default_rng(seed)
    nq = n_inputs * n_wavelets
    out = []
    for _ in range(n_points):
        A = np.concatenate([
            rng.uniform(-1, 1, n_inputs), rng.uniform(-1, 1, nq), rng.uniform(0.3, 1.3, nq),
            rng.uniform(-0.8, 0.8, nq), rng.uniform(-1, 1, n_wavelets),
        ])
        out.append((rng.uniform(-1.5, 1.5, n_inputs), rng.uniform(-0.5, 0.5, nq), A))
    return out


def sympy_gradient_oracle(
    n_wavelets: int, gradient: str = "truncated", *, n_inputs: int = 2, n_points: int = 4,
    seed: int = 0, tolerance: float = 1e-10, network: ca.Function | None = None,
) -> OracleResult:
    """Compare CasADi's ``dy_dA`` with sympy's derivative of :func:`sympy_srwnn`.

    In the recurrent mode a random memory sensitivity ``S`` is fed to both. ``network``
    replaces :func:`srwnn_function` (same signature), e.g. to show that a wrong gradient
    fails.
    """
    net = sympy_srwnn(n_inputs, n_wavelets)
    A, mem, xs = net["A"], net["mem"], net["x"]
    grad_A = [sp.diff(net["y"], p) for p in A]
    grad_mem = [sp.diff(net["y"], q) for q in mem]
    args = xs + mem + A
    f_A = sp.lambdify(args, grad_A, modules="math")
    f_mem = sp.lambdify(args, grad_mem, modules="math")
    cas = srwnn_function(n_inputs, n_wavelets, gradient) if network is None else network
    rng = np.random.default_rng(seed + 1)
    worst = 0.0
    for x, m, a in random_points(n_inputs, n_wavelets, n_points, seed):
        vals = [*x, *m, *a]
        oracle = np.array(f_A(*vals), dtype=float)
        if gradient == "recurrent":
            S = rng.normal(size=(len(mem), len(A)))
            oracle = oracle + np.array(f_mem(*vals), dtype=float) @ S
            got = np.asarray(cas(x, m, a, S)[2]).ravel()
        else:
            got = np.asarray(cas(x, m, a)[2]).ravel()
        worst = max(worst, float(np.max(np.abs(got - oracle))))
    return OracleResult(
        name=f"dOmega_hat/dA_hat vs sympy SRWNN (N_w = {n_wavelets}, {gradient})",
        passed=worst <= tolerance, error=worst, tolerance=tolerance,
        detail=f"max |CasADi - sympy| over {n_points} random points = {worst:.2e}",
    )


def _rollout(net, x_seq: np.ndarray, A: np.ndarray, n_mem: int) -> float:
    mem = np.zeros(n_mem)
    y = 0.0
    for x in x_seq:
        y_dm, mem_dm = net(x, mem, A)[:2]
        y, mem = float(y_dm), np.asarray(mem_dm).ravel()
    return y


def finite_difference_oracle(
    n_wavelets: int, gradient: str = "truncated", *, n_inputs: int = 2, n_points: int = 3,
    steps: int = 4, seed: int = 0, h: float = 1e-5, tolerance: float = 1e-6,
    network: ca.Function | None = None,
) -> OracleResult:
    """Compare CasADi's ``dy_dA`` with central finite differences (normwise relative).

    Truncated: one step, memory held. Recurrent: ``steps`` steps from zero memory and zero
    sensitivity with the weights held; the FD derivative of the last output is compared with
    the carried RTRL gradient. ``network`` replaces the gradient under test (the values are
    always those of the SRWNN of eqs. 6-8).
    """
    truncated = srwnn_function(n_inputs, n_wavelets, "truncated")
    cas = srwnn_function(n_inputs, n_wavelets, gradient) if network is None else network
    nq = n_inputs * n_wavelets
    rng = np.random.default_rng(seed + 2)
    worst = 0.0
    for x, m, A in random_points(n_inputs, n_wavelets, n_points, seed):
        if gradient == "truncated":
            ad = np.asarray(cas(x, m, A)[2]).ravel()

            def value(a: np.ndarray, x=x, m=m) -> float:
                return float(truncated(x, m, a)[0])
        else:
            x_seq = [x + 0.3 * rng.normal(size=n_inputs) for _ in range(steps)]
            mem, S = np.zeros(nq), np.zeros((nq, A.size))
            for xs in x_seq:
                _, mem_dm, g, S_dm = cas(xs, mem, A, S)
                mem, S = np.asarray(mem_dm).ravel(), np.asarray(S_dm)
            ad = np.asarray(g).ravel()

            def value(a: np.ndarray, x_seq=x_seq) -> float:
                return _rollout(truncated, x_seq, a, nq)
        fd = np.empty(A.size)
        for i in range(A.size):
            step = h * max(1.0, abs(A[i]))
            up, dn = A.copy(), A.copy()
            up[i] += step
            dn[i] -= step
            fd[i] = (value(up) - value(dn)) / (2 * step)
        err = float(np.max(np.abs(fd - ad)) / max(np.max(np.abs(ad)), 1e-12))
        worst = max(worst, err)
    return OracleResult(
        name=f"dOmega_hat/dA_hat vs finite differences (N_w = {n_wavelets}, {gradient})",
        passed=worst <= tolerance, error=worst, tolerance=tolerance,
        detail=f"max normwise relative |FD - AD| over {n_points} points = {worst:.2e}"
        + (f" ({steps}-step rollout)" if gradient == "recurrent" else ""),
    )
