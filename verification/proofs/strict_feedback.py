"""Exact proofs for the order-n strict-feedback law (issue 18 item 3), gains symbolic.

On the closed loop of :func:`srwnn.symbolic.laws.strict_feedback.derivation.
strict_feedback_closed_loop` (V_n_dot by CasADi AD, the laws solved from V_n), translated into
sympy instruction by instruction, sympy proves for every value of K_1..K_n, lambda1,
lambda2 and beta:

1. the identity ``V_n_dot = -sum K_i z_i^2 + sum_i [z_i eps_i - delta_hat_i z_i r(z_i) +
   theta_tilde_i^T Lambda_i |z_i|]`` (sum over the approximated steps; ``r(z) = z/(|z| +
   beta)``, or ``sign(z)`` for beta = 0), which is free of A*: every weight-error term
   cancels. With dynamic surface control the identity has the stated filter term
   ``+ sum_(i<n) g_i z_i (abar_i - alpha_i)`` besides.
2. ``V_n_dot = bound + sum_i (z_i eps_i - |z_i| delta_i)`` with ``bound = -sum K_i z_i^2 +
   sum_i delta_hat_i beta |z_i| / (|z_i| + beta)``; the bracket is <= 0 under Assumption 4
   (:func:`srwnn.verification.proofs.theorem1.alpha_lemma`), so V_n_dot <= bound, and for
   beta = 0, V_n_dot <= -sum K_i z_i^2.

The closed forms are the claims, typed from the statement (never used to compute the law).
Each identity is first evaluated at random points (a value far above rounding refutes it at
once: that is how a wrong virtual-control derivative fails); otherwise sympy expands it with
every ``|.|`` and ``sign(.)`` of the same argument as one symbol, which proves it for every
value of them (and so for their true values). The proof chain
(:func:`proof_chain_design`: a polynomial chain and a polynomial network at step n) keeps
sympy's expansion small enough to prove n = 2, 3, 4 in seconds; the design's own proof
runs on its own plant and networks.
"""

from __future__ import annotations

from collections.abc import Mapping

import casadi as ca
import numpy as np
import sympy as sp

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.control_law import boundary_layer
from srwnn.symbolic.laws.strict_feedback.chain import DerivativeHook
from srwnn.symbolic.laws.strict_feedback.derivation import (
    StepAdaptationHook,
    strict_feedback_closed_loop,
)
from srwnn.symbolic.laws.strict_feedback.design import backstepping_design
from srwnn.symbolic.laws.strict_feedback.loop import StrictFeedbackClosedLoop, symbolic_sf_gains
from srwnn.symbolic.plants.strict_feedback import StrictFeedbackPlant
from srwnn.verification.proofs.sympy_bridge import function_to_sympy, input_symbols
from srwnn.verification.proofs.sympy_loop import normalise
from srwnn.verification.proofs.theorem1 import alpha_lemma
from srwnn.verification.result import CheckResult, source_of

#: Orders the proof chain is proved at.
PROOF_ORDERS = (2, 3, 4)

#: Relative size above which a random-point value of an identity refutes it.
REFUTE_TOLERANCE = 1e-7


def polynomial_network(n_inputs: int, quadratic: bool = True) -> ca.Function:
    """``y = A_0 + sum_k A_k x_k (+ A_(n+1) x_1^2)``: a small polynomial network (no memory)."""
    n_A = n_inputs + (2 if quadratic else 1)
    x, mem, A = ca.SX.sym("x", n_inputs), ca.SX.sym("mem", 0), ca.SX.sym("A", n_A)
    y = A[0] + ca.dot(A[1:n_inputs + 1], x)
    if quadratic:
        y = y + A[n_inputs + 1] * x[0] ** 2
    return ca.Function(f"poly{n_inputs}", [x, mem, A], [y, mem, ca.jacobian(y, A).T],
                       ["x", "mem", "A"], ["y", "mem_next", "dy_dA"])


def proof_chain_plant(order: int) -> StrictFeedbackPlant:
    """``x_1' = 0.3 x_1^2 + x_2``, ``x_i' = 0.3 x_(i-1) x_i + x_(i+1)``,
    ``x_n' = 0.3 x_(n-1) x_n + (2 + x_1^2) u``: every step reads the earlier states."""
    f = [lambda x: 0.3 * x[0] ** 2] + [(lambda x, i=i: 0.3 * x[i - 1] * x[i])
                                       for i in range(1, order)]
    g = [(lambda x: 1.0) for _ in range(order - 1)] + [lambda x: 2.0 + x[0] ** 2]
    return StrictFeedbackPlant(f, g, name=f"proof chain (n = {order})")


def proof_chain_design(order: int, *, derivatives: str = "exact",
                       steps: tuple[int, ...] | None = None) -> Design:
    """The proof chain of ``order`` with a polynomial network at ``steps`` (default: n; a
    linear one below n, whose derivatives the later virtual controls carry)."""
    steps = (order,) if steps is None else steps
    return backstepping_design(proof_chain_plant(order), [1.0] * order,
                               {i: polynomial_network(i, quadratic=i == order)
                                for i in steps},
                               derivatives=derivatives, name=f"proof chain n={order}")


def claimed_vdot(cl: StrictFeedbackClosedLoop, errors: ca.SX | None = None) -> ca.SX:
    """The claim of item 1, typed from the statement in the loop's own signals (``errors``
    for ``z_1..z_n`` if given: the bound's algebra is proved for every value of them)."""
    design, chain, s = cl.design, cl.chain, cl.symbols
    law, g = design.law, cl.gains
    zs = list(chain.z) if errors is None else [errors[k] for k in range(law.order)]
    out = ca.SX(0)
    for i in range(1, law.order + 1):
        out = out - g[f"k{i}"] * zs[i - 1] ** 2
    th = law.theta_slices()
    for k, (i, _) in enumerate(law.steps):
        z = zs[i - 1]
        lam = ca.vertcat(1, *[ca.fabs(s.x[j]) for j in range(i)])
        dhat = ca.dot(s.theta_u_hat[th[i]], lam)
        out = out + (z * s.residual[k] - dhat * z * boundary_layer(z, g["beta"])
                     + ca.dot(s.theta_u_hat[th[i]] - s.theta_u_star[th[i]], lam) * ca.fabs(z))
    if law.derivatives == "dsc":
        gg = design.plant.g(s.x)
        filt = s.mem[law.filter_slice()]
        for i in range(1, law.order):
            out = out + gg[i - 1] * zs[i - 1] * (filt[i - 1] - chain.alpha[i - 1])
    return out


def claimed_bound(cl: StrictFeedbackClosedLoop, errors: ca.SX) -> tuple[ca.SX, ca.SX]:
    """``(bound, slack)`` of item 2, typed from the statement, at the errors ``errors``."""
    design, chain, s, g = cl.design, cl.chain, cl.symbols, cl.gains
    law = design.law
    zs = [errors[k] for k in range(law.order)]
    bound = ca.SX(0)
    for i in range(1, law.order + 1):
        bound = bound - g[f"k{i}"] * zs[i - 1] ** 2
    slack = ca.SX(0)
    th = law.theta_slices()
    beta = g["beta"]
    for k, (i, _) in enumerate(law.steps):
        z = zs[i - 1]
        lam = ca.vertcat(1, *[ca.fabs(s.x[j]) for j in range(i)])
        dhat = ca.dot(s.theta_u_hat[th[i]], lam)
        if not (isinstance(beta, (int, float)) and beta == 0):
            bound = bound + dhat * beta * ca.fabs(z) / (ca.fabs(z) + beta)
        slack = slack + z * s.residual[k] - ca.fabs(z) * ca.dot(s.theta_u_star[th[i]], lam)
    if law.derivatives == "dsc":
        gg = design.plant.g(s.x)
        filt = s.mem[law.filter_slice()]
        for i in range(1, law.order):
            bound = bound + gg[i - 1] * zs[i - 1] * (filt[i - 1] - chain.alpha[i - 1])
    return bound, slack


def _function(cl: StrictFeedbackClosedLoop, outputs: Mapping[str, ca.SX],
              extra: ca.SX | None = None) -> ca.Function:
    syms, names = cl.symbols.inputs()
    free = [(k, v) for k, v in cl.gains.items() if isinstance(v, ca.SX)]
    more = [] if extra is None else [extra]
    return ca.Function("sf_proof", syms + [v for _, v in free] + more,
                       list(outputs.values()),
                       names + [k for k, _ in free] + (["errors"] if more else []),
                       list(outputs))


def vanishes_split(expr: sp.Expr, errors: list[sp.Symbol]) -> bool:
    """Whether ``expr`` is identically 0, splitting each error's sign (> 0, < 0, = 0).

    The errors in ``|.|`` and ``sign(.)`` are the only ones split; every case is expanded
    exactly, so ``True`` is a proof for every real value of them.
    """
    expr = normalise(expr)
    inside = set()
    for a in expr.atoms(sp.Abs, sp.sign):
        inside |= a.free_symbols & set(errors)
    split = sorted(inside, key=lambda s: s.name)
    cases = [{}]
    for z in split:
        e = sp.Symbol(f"{z.name}_mag", positive=True)
        cases = [{**c, z: v} for c in cases for v in (e, -e, sp.Integer(0))]
    for case in cases:
        c = sp.expand(normalise(expr.subs(case)))
        if c != 0 and sp.cancel(sp.together(c)) != 0:
            return False
    return True


def refuted(f: ca.Function, seed: int = 0) -> float:
    """Largest ``|f|`` relative to the scale of its terms at random points (gains > 0)."""
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(4):
        args = []
        for i in range(f.n_in()):
            v = rng.uniform(0.3, 1.0, f.nnz_in(i)) * rng.choice([-1.0, 1.0], f.nnz_in(i))
            if f.name_in(i).startswith(("k", "lambda", "beta")):
                v = np.abs(v)
            args.append(v)
        out = [float(np.asarray(o).ravel()[0]) for o in f(*args)]
        worst = max(worst, abs(out[0]) / max(1.0, abs(out[1])))
    return worst


def identically_zero(f: ca.Function) -> bool:
    """Whether the first output of ``f`` is identically 0, by sympy (module docstring)."""
    ins = input_symbols(f)
    expr = function_to_sympy(f, ins)[0][0, 0]
    expr = normalise(expr)
    atoms = sorted(expr.atoms(sp.Abs, sp.sign), key=sp.default_sort_key)
    expr = expr.xreplace({a: sp.Symbol(f"atom{k}", real=True) for k, a in enumerate(atoms)})
    expanded = sp.expand(expr)
    return expanded == 0 or sp.cancel(sp.together(expanded)) == 0


def sf_label(design: Design) -> str:
    """How a strict-feedback design is named in the results."""
    law = design.law
    steps = ", ".join(str(i) for i, _ in law.steps) or "none"
    return (f"{design.plant.name}, n = {law.order}, networks at steps {steps}, "
            f"{law.derivatives} derivatives")


def identity_check(design: Design, *, beta_zero: bool = False,
                   derivative: DerivativeHook | None = None,
                   adaptation: StepAdaptationHook | None = None,
                   exact: bool = True) -> CheckResult:
    """Prove item 1 (and so the cancellation of every weight-error term) for ``design``.

    ``exact=False`` stops after the random points (a check that can fail, not a proof: the
    quick mode's, for a design whose own expansion is long)."""
    design = require_design(design)
    names = tuple(n for n in symbolic_sf_gains(design) if not (beta_zero and n == "beta"))
    gains: dict[str, object] = dict(symbolic_sf_gains(design, names))
    if beta_zero:
        gains["beta"] = 0.0
    cl = strict_feedback_closed_loop(design, gains=gains, derivative=derivative,
                                     adaptation=adaptation)
    claim = claimed_vdot(cl)
    f = _function(cl, {"D": cl.vdot - claim, "scale": ca.fabs(cl.vdot) + ca.fabs(claim)})
    gap = refuted(f)
    proved = gap <= REFUTE_TOLERANCE and (not exact or identically_zero(f))
    beta_txt = ("beta = 0" if beta_zero else "beta symbolic") + ("" if exact else
                                                                 ", random points only")
    label = sf_label(design)
    detail = (f"{label}, K_1..K_{design.law.order}, lambda1, lambda2"
              f"{'' if beta_zero else ', beta'} symbolic: "
              + ("V_n_dot equals the closed form exactly; no A_tilde term is left"
                 if proved and exact else
                 "V_n_dot equals the closed form at 4 random points to rounding (not proved: "
                 "quick mode)" if proved else
                 (f"refuted: V_n_dot - closed form = {gap:.3g} (relative) at a random point"
                  if gap > REFUTE_TOLERANCE else "sympy left a nonzero remainder")))
    return CheckResult(
        name=f"V_n identity and A_tilde cancellation ({label}, {beta_txt})", passed=proved,
        figure=gap, detail=detail, source=source_of(identity_check),
        data={"order": design.law.order, "refuted_by": gap, "proved": proved})


def bound_check(design: Design, *, beta_zero: bool = False) -> CheckResult:
    """Prove item 2: the closed form equals ``bound + slack`` (the slack <= 0 by the lemma)."""
    design = require_design(design)
    names = tuple(n for n in symbolic_sf_gains(design) if not (beta_zero and n == "beta"))
    gains: dict[str, object] = dict(symbolic_sf_gains(design, names))
    if beta_zero:
        gains["beta"] = 0.0
    cl = strict_feedback_closed_loop(design, gains=gains)
    Z = ca.SX.sym("errors", design.law.order)  # the algebra holds for every z: prove it so
    claim = claimed_vdot(cl, Z)
    bound, slack = claimed_bound(cl, Z)
    f = _function(cl, {"D": claim - bound - slack, "scale": ca.fabs(claim) + ca.fabs(bound)},
                  extra=Z)
    lemma = alpha_lemma()
    ins = input_symbols(f)
    expr = function_to_sympy(f, ins)[0][0, 0]
    ok = (refuted(f) <= REFUTE_TOLERANCE and vanishes_split(expr, list(ins[-1]))
          and lemma.passed)
    n = design.law.order
    what = (f"V_n_dot <= -sum_i K_i z_i^2 (i = 1..{n})" if beta_zero else
            "V_n_dot <= -sum_i K_i z_i^2 + sum delta_hat_i beta |z_i|/(|z_i|+beta)")
    dsc = (" + sum g_i z_i (abar_i - alpha_i) (the DSC filter errors)"
           if design.law.derivatives == "dsc" else "")
    return CheckResult(
        name=f"V_n bound ({sf_label(design)}, {'beta = 0' if beta_zero else 'beta symbolic'})",
        passed=ok, figure=None,
        detail=(f"{what}{dsc}: V_n_dot = bound + sum (z_i eps_i - |z_i| delta_i), the bracket "
                "<= 0 under Assumption 4" + ("" if ok else ": the identity FAILED")),
        source=source_of(bound_check), data={"order": n, "identity": ok})


def wrong_derivatives() -> dict[str, DerivativeHook]:
    """Virtual-control derivatives with a term missing, the mistakes of a hand derivation.

    ``dropped_rates``: alpha_(i-1)' without ``d alpha / d A_hat A_hat'`` and ``d alpha /
    d theta theta'`` (the adaptation's contribution); ``dropped_reference``: without the
    reference's; ``dropped_state``: without the states'.
    """

    def drop(term: str) -> DerivativeHook:
        def hook(step: int, terms: Mapping[str, ca.SX]) -> ca.SX:
            out = ca.SX(0)
            for k, v in terms.items():
                if not (k == term and step > 1):
                    out = out + v
            return out
        return hook

    return {"dropped_rates": drop("weights"), "dropped_reference": drop("reference"),
            "dropped_state": drop("state")}


def sf_derivation(design: Design) -> dict[str, object]:
    """What ``srwnn derive`` prints of a strict-feedback design: the law, the laws' form at
    each step, and items 1 and 2 proved on the design itself (beta symbolic and 0)."""
    design = require_design(design)
    law = design.law
    # the laws' form as stated (tests/symbolic/test_strict_feedback.py checks the solved laws
    # equal it)
    steps = {str(i): {"network": net.name, "n_A": net.n_A,
                      "A_hat_dot": f"lambda1 z_{i} dOmega_hat_{i}/dA_{i}",
                      "theta_u_hat_dot": f"lambda2 |z_{i}| [1, |x_1|..|x_{i}|]"}
             for i, net in law.steps}
    results = sf_identity_results(design, False)
    text = [f"law: order {law.order} strict-feedback backstepping, gains "
            f"{list(law.gains)}, {law.derivatives} derivatives",
            "laws solved from V_n (step by step): " + ("; ".join(
                f"step {i}: A_hat_dot = {v['A_hat_dot']}, theta_u_hat_dot = "
                f"{v['theta_u_hat_dot']}" for i, v in steps.items()) or "none (no network)")]
    text += [f"{'PASS' if r.passed else 'FAIL'} {r.name}: {r.detail}" for r in results]
    return {"law": law.describe(), "steps": steps,
            "proofs": [r.to_dict() for r in results], "proved": all(r.passed for r in results),
            "text": text}


# ---- the registry's checks ---------------------------------------------------------------

def sf_identity_results(design: Design, quick: bool) -> list[CheckResult]:
    """Items 1 and 2 on the design itself (beta symbolic and beta = 0); ``quick``: item 1 at
    random points only (its own networks can make sympy's expansion long: an SRWNN at step
    3 takes about 40 s)."""
    return [identity_check(design, exact=not quick),
            identity_check(design, beta_zero=True, exact=not quick),
            bound_check(design), bound_check(design, beta_zero=True)]


def sf_order_sweep(design: Design, quick: bool) -> list[CheckResult]:
    """Items 1 and 2 on the proof chain at n = 2, 3, 4 (the design's derivative mode).

    The networks sit at step n; and at n = 3 with networks at steps 2 and 3 (the laws
    coupled through ``d alpha_2 / d A_hat_2``), beta = 0: with beta symbolic sympy's
    expansion of that case did not finish in 400 s (the derivative of the boundary layer
    ``z / (|z| + beta)`` of step 2; docs/strict-feedback.md)."""
    mode = design.law.derivatives
    out = []
    for n in PROOF_ORDERS:
        d = proof_chain_design(n, derivatives=mode)
        out += [identity_check(d), identity_check(d, beta_zero=True), bound_check(d),
                bound_check(d, beta_zero=True)]
    out.append(identity_check(proof_chain_design(3, derivatives=mode, steps=(2, 3)),
                              beta_zero=True))
    return out


def sf_rejection_results(design: Design, quick: bool) -> list[CheckResult]:
    """Each wrong virtual-control derivative, and a flipped weight law, fails item 1
    (on the proof chain, n = 3, networks at steps 2 and 3)."""
    d = proof_chain_design(3, steps=(2, 3))
    rows = []
    for name, hook in wrong_derivatives().items():
        r = identity_check(d, derivative=hook)
        rows.append((name, not r.passed, r.figure))

    def flipped(step, grad, z, lam, *, lambda1, lambda2):
        return -lambda1 * grad * z, lambda2 * ca.fabs(z) * lam

    r = identity_check(d, adaptation=flipped)
    rows.append(("flipped_weight_law", not r.passed, r.figure))
    n_ok = sum(ok for _, ok, _ in rows)
    return [CheckResult(
        name="V_n identity rejects wrong derivatives and laws", passed=n_ok == len(rows),
        figure=n_ok,
        detail=f"{n_ok}/{len(rows)} rejected: " + "; ".join(
            f"{k}: {'rejected' if ok else 'NOT rejected'} ({fig:.2g})" for k, ok, fig in rows),
        source=source_of(sf_rejection_results), data={k: ok for k, ok, _ in rows})]


__all__ = ["PROOF_ORDERS", "REFUTE_TOLERANCE", "bound_check", "claimed_bound", "claimed_vdot",
           "identically_zero", "identity_check", "polynomial_network", "proof_chain_design",
           "proof_chain_plant", "refuted", "sf_derivation", "sf_identity_results",
           "sf_label",
           "sf_order_sweep", "sf_rejection_results", "wrong_derivatives"]
