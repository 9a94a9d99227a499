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

import casadi as ca
import numpy as np
import sympy as sp

from srwnn.symbolic.design import Design
from srwnn.symbolic.networks.approximator import Approximator
from srwnn.symbolic.networks.wavelet import srwnn_function
from srwnn.verification.proofs.designs import PROOF_GRADIENTS, PROOF_WAVELETS
from srwnn.verification.result import CheckResult, source_of


def oracle_result(fn: object, name: str, error: float, tolerance: float, detail: str
                  ) -> CheckResult:
    """The agreement of a gradient with one oracle: passed when ``error <= tolerance``;
    ``figure`` is the worst error (absolute for sympy, normwise relative for FD)."""
    return CheckResult(name=name, passed=error <= tolerance, figure=error,
                       detail=f"{detail} (tolerance {tolerance:g})", source=source_of(fn),
                       data={"tolerance": tolerance})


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


def _sympy_functions(n_inputs: int, n_wavelets: int) -> dict[str, object]:
    """The sympy SRWNN and its derivatives, lambdified on ``(x, mem, A)``."""
    net = sympy_srwnn(n_inputs, n_wavelets)
    A, mem, xs = net["A"], net["mem"], net["x"]
    args = xs + mem + A
    y, nxt = net["y"], net["mem_next"]
    exprs = {
        "y": y, "mem_next": nxt,
        "dy_dA": [sp.diff(y, p) for p in A], "dy_dmem": [sp.diff(y, q) for q in mem],
        "dnext_dA": [[sp.diff(e, p) for p in A] for e in nxt],
        "dnext_dmem": [[sp.diff(e, q) for q in mem] for e in nxt],
    }
    fs = {k: sp.lambdify(args, v, modules="math") for k, v in exprs.items()}
    fs["n_mem"], fs["n_A"] = len(mem), len(A)
    return fs


def _sympy_step(fs: dict, x, m, a, S) -> dict[str, np.ndarray]:
    """One step of the sympy SRWNN: outputs and the RTRL sensitivities (S carried)."""
    vals = [*x, *m, *a]
    out = {k: np.array(fs[k](*vals), dtype=float) for k in
           ("y", "mem_next", "dy_dA", "dy_dmem", "dnext_dA", "dnext_dmem")}
    out["grad_recurrent"] = out["dy_dA"] + out["dy_dmem"] @ S
    out["S_next"] = out["dnext_dA"] + out["dnext_dmem"] @ S
    return out


def _casadi_step(cas: ca.Function, gradient: str, x, m, a, S) -> dict[str, np.ndarray]:
    if gradient == "recurrent":
        y, nxt, g, S_next = cas(x, m, a, S)
        return {"y": np.asarray(y).ravel(), "mem_next": np.asarray(nxt).ravel(),
                "grad": np.asarray(g).ravel(), "S_next": np.asarray(S_next)}
    y, nxt, g = cas(x, m, a)[:3]
    return {"y": np.asarray(y).ravel(), "mem_next": np.asarray(nxt).ravel(),
            "grad": np.asarray(g).ravel()}


def sympy_gradient_oracle(
    n_wavelets: int, gradient: str = "truncated", *, n_inputs: int = 2, n_points: int = 4,
    steps: int = 4, seed: int = 0, tolerance: float = 1e-10,
    network: ca.Function | None = None,
) -> CheckResult:
    """Compare the CasADi SRWNN with :func:`sympy_srwnn` and sympy's derivatives of it.

    Compared: the output ``y``, the next memory ``mem_next`` and ``dy_dA``; in the recurrent
    mode also the next memory sensitivity ``dmem_dA_next = dmem_next/dA + dmem_next/dmem S``
    (with ``dy_dA = dy/dA + dy/dmem S``), first at random points with a random ``S``, then
    over a ``steps``-step rollout from zero memory (and zero ``S``) with the weights held,
    where each step's memory and sensitivity are the previous step's outputs (sympy's own
    for the oracle, CasADi's for the network). ``network`` replaces :func:`srwnn_function`
    (same signature), e.g. to show that a wrong gradient fails.
    """
    fs = _sympy_functions(n_inputs, n_wavelets)
    cas = srwnn_function(n_inputs, n_wavelets, gradient) if network is None else network
    recurrent = gradient == "recurrent"
    rng = np.random.default_rng(seed + 1)
    errs = {"y": 0.0, "mem_next": 0.0, "dy_dA": 0.0}
    if recurrent:
        errs["dmem_dA"] = 0.0

    def compare(ref: dict, got: dict) -> None:
        errs["y"] = max(errs["y"], float(np.max(np.abs(got["y"] - ref["y"]))))
        errs["mem_next"] = max(errs["mem_next"],
                               float(np.max(np.abs(got["mem_next"] - ref["mem_next"]),
                                            initial=0.0)))
        oracle = ref["grad_recurrent"] if recurrent else ref["dy_dA"]
        errs["dy_dA"] = max(errs["dy_dA"], float(np.max(np.abs(got["grad"] - oracle))))
        if recurrent:
            errs["dmem_dA"] = max(errs["dmem_dA"], float(np.max(
                np.abs(got["S_next"] - ref["S_next"]), initial=0.0)))

    n_mem, n_A = fs["n_mem"], fs["n_A"]
    points = random_points(n_inputs, n_wavelets, n_points, seed)
    for x, m, a in points:
        S = rng.normal(size=(n_mem, n_A)) if recurrent else np.zeros((n_mem, n_A))
        compare(_sympy_step(fs, x, m, a, S), _casadi_step(cas, gradient, x, m, a, S))
    # a rollout from zero memory: the memory (and S) each side carries is its own
    a = points[0][2]
    m_ref = m_got = np.zeros(n_mem)
    S_ref = S_got = np.zeros((n_mem, n_A))
    for _ in range(steps):
        x = rng.uniform(-1.5, 1.5, n_inputs)
        ref = _sympy_step(fs, x, m_ref, a, S_ref)
        got = _casadi_step(cas, gradient, x, m_got, a, S_got)
        compare(ref, got)
        m_ref, m_got = ref["mem_next"], got["mem_next"]
        if recurrent:
            S_ref, S_got = ref["S_next"], got["S_next"]
    worst = max(errs.values())
    parts = ", ".join(f"{k} {v:.1e}" for k, v in errs.items())
    return oracle_result(
        sympy_gradient_oracle, f"SRWNN vs sympy SRWNN: y, mem_next, dy_dA"
        f"{', dmem_dA' if recurrent else ''} (N_w = {n_wavelets}, {gradient})", worst,
        tolerance, f"max |CasADi - sympy| over {n_points} random points and a {steps}-step "
        f"rollout from zero memory: {parts}")


def network_gradient_oracle(
    approximator: Approximator, *, n_points: int = 4, seed: int = 0, h: float = 1e-6,
    tolerance: float = 1e-6,
) -> CheckResult:
    """A network's own ``dy_dA`` output against central differences of its ``y``.

    At random inputs and memories, and weights drawn by the approximator's ``init`` (or
    uniform in [-1, 1]) plus noise, the memory held (the truncated gradient the laws use).
    The error is normwise relative.
    """
    approximator = Approximator.of(approximator)
    f, init = approximator.function, approximator.init
    n_x, n_mem, n_A = (f.numel_in(i) for i in range(3))
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(n_points):
        A = (np.asarray(init(rng), dtype=float).reshape(-1) if init is not None
             else rng.uniform(-1, 1, n_A))
        A = A + 0.1 * rng.normal(size=n_A) * np.maximum(np.abs(A), 0.1)
        x, m = rng.uniform(-1, 1, n_x) * 0.5, rng.uniform(-0.5, 0.5, n_mem)
        ad = np.asarray(f(x, m, A)[2]).ravel()
        fd = np.empty(n_A)
        for i in range(n_A):
            step = h * max(1.0, abs(A[i]))
            up, dn = A.copy(), A.copy()
            up[i] += step
            dn[i] -= step
            fd[i] = (float(f(x, m, up)[0]) - float(f(x, m, dn)[0])) / (2 * step)
        scale = max(float(np.max(np.abs(fd))), float(np.max(np.abs(ad))), 1e-12)
        worst = max(worst, float(np.max(np.abs(fd - ad))) / scale)
    return oracle_result(
        network_gradient_oracle,
        f"{approximator.name}: its dy_dA vs finite differences of its y", worst, tolerance,
        f"max normwise relative |FD - dy_dA| over {n_points} random points = {worst:.2e} "
        "(memory held)")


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
) -> CheckResult:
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
    return oracle_result(
        finite_difference_oracle,
        f"dOmega_hat/dA_hat vs finite differences (N_w = {n_wavelets}, {gradient})", worst,
        tolerance, f"max normwise relative |FD - AD| over {n_points} points = {worst:.2e}"
        + (f" ({steps}-step rollout)" if gradient == "recurrent" else ""))


# ---- the registry's checks ---------------------------------------------------------------

def srwnn_oracle_results(design: Design, quick: bool) -> list[CheckResult]:
    """The SRWNN against sympy (values, memory, gradients, a rollout) and FD, at N_w in
    {1, 2} and both gradient modes."""
    n = 2 if quick else 4
    out = []
    for nw in PROOF_WAVELETS:
        for grad in PROOF_GRADIENTS:
            out.append(sympy_gradient_oracle(nw, grad, n_inputs=design.approximator.n_inputs,
                                             n_points=n))
            out.append(finite_difference_oracle(nw, grad,
                                                n_inputs=design.approximator.n_inputs,
                                                n_points=max(1, n - 1)))
    return out


def network_oracle_results(design: Design, quick: bool) -> list[CheckResult]:
    """The design's network's ``dy_dA`` against central differences of its ``y``."""
    return [network_gradient_oracle(design.approximator, n_points=2 if quick else 4)]


__all__ = ["finite_difference_oracle", "network_gradient_oracle", "network_oracle_results",
           "oracle_result", "random_points", "srwnn_oracle_results", "sympy_gradient_oracle",
           "sympy_srwnn"]
