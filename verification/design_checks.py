"""The checks of the registry (:mod:`srwnn.verification.checks`), each as CheckResults.

Every function takes ``(design, quick)`` and returns a list of
:class:`srwnn.verification.checks.CheckResult`; which apply to a design is the registry's
decision, not theirs.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from srwnn.symbolic.design import Design, as_design
from srwnn.symbolic.law_derivation import derive_adaptation_laws
from srwnn.symbolic.laws.error_dynamics import symbolic_gains
from srwnn.verification.checks import CheckResult
from srwnn.verification.proofs.theorem1 import (
    PROOF_GRADIENTS,
    PROOF_WAVELETS,
    ProofResult,
    _design,
    adaptation_hooks,
    bound_proofs,
    cancellation_check,
    paper_adaptation_laws,
    sympy_closed_loop,
    theorem1_verdict,
    vanishes,
)

#: Sampling periods at which the sampled update is checked (the default T is 0.1 s).
UPDATE_PERIODS = (0.05, 0.2)

_P = "srwnn.verification"


def _from_proof(r: ProofResult, source: str) -> CheckResult:
    return CheckResult(r.name, r.passed, r.value, f"{r.figure}: {r.detail}", source)


def _betas(design: Design) -> tuple[float, float]:
    return max(design.params.beta, 1.0), 0.0


def cancellation_results(design: Design, quick: bool) -> list[CheckResult]:
    """Every A_tilde term of V3_dot cancels with the design's laws (beta symbolic and 0)."""
    src = f"{_P}.proofs:cancellation_check"
    return [_from_proof(cancellation_check(design.replace(beta=b)), src)
            for b in _betas(design)]


def cancellation_sweep(design: Design, quick: bool) -> list[CheckResult]:
    """The same proofs for the SRWNN with N_w in {1, 2} and both gradient modes."""
    src = f"{_P}.proofs:cancellation_check"
    out = []
    p = design.params
    for nw in PROOF_WAVELETS:
        for grad in PROOF_GRADIENTS:
            if (nw, grad) == (p.n_wavelets, p.gradient):
                continue  # the design itself: cancellation_results
            variant = design.replace(n_wavelets=nw, gradient=grad)
            out += [_from_proof(cancellation_check(variant.replace(beta=b)), src)
                    for b in _betas(design)]
    return out


def own_gradient_results(design: Design, quick: bool) -> list[CheckResult]:
    """Eq. (25) fed the network's own ``dy_dA``: a wrong ``dy_dA`` leaves A_tilde terms."""
    src = f"{_P}.proofs:cancellation_check"
    out = []
    for b in _betas(design):
        r = cancellation_check(design.replace(beta=b), adaptation=paper_adaptation_laws)
        name = r.name.replace("A_tilde cancellation", "A_tilde cancellation with the "
                              "network's own dy_dA in eq. (25)")
        out.append(CheckResult(name, r.passed, r.value, f"{r.figure}: {r.detail}", src))
    return out


def rejection_result(design: Design, quick: bool) -> list[CheckResult]:
    """The cancellation check rejects three deliberately wrong adaptation laws."""
    rejected = []
    for name, hook in adaptation_hooks().items():
        r = cancellation_check(design, adaptation=hook)
        rejected.append((name, not r.passed, r.figure))
    n_ok = sum(ok for _, ok, _ in rejected)
    return [CheckResult(
        name="cancellation check rejects wrong designs", passed=n_ok == len(rejected),
        figure=n_ok,
        detail=f"{n_ok}/{len(rejected)} rejected: " + "; ".join(
            f"{n}: {'rejected' if ok else 'NOT rejected'} ({fig})" for n, ok, fig in rejected),
        source=f"{_P}.proofs:cancellation_check")]


def bound_results(design: Design, quick: bool) -> list[CheckResult]:
    """The V3_dot bound, Theorem 1 for beta = 0, and what beta > 0 leaves."""
    return [CheckResult(r.name, r.passed, None, f"{r.figure}: {r.detail}",
                        f"{_P}.proofs:bound_proofs") for r in bound_proofs(design)]


def derived_law_check(design: Design) -> CheckResult:
    """Prove that the laws derived from V3 alone equal eqs. (25)-(26) for every gain value.

    For the SRWNN the gradient in eq. (25) is CasADi's; for a user's network it is the
    network's own ``dy_dA`` output, so a wrong one makes the laws differ.
    """
    design = as_design(design)
    gains = symbolic_gains(("k1", "k2", "lambda1", "lambda2", "beta"))
    d = derive_adaptation_laws(design.replace(beta=max(design.params.beta, 1.0)), gains=gains)
    cl = d.closed
    A_25, th_26 = paper_adaptation_laws(cl.domega_dA, cl.E2, cl.law.Lambda_u,
                                        lambda1=gains["lambda1"], lambda2=gains["lambda2"])
    s = sympy_closed_loop(design, closed=cl, extra={
        "diff_A": d.A_hat_dot - A_25, "diff_theta": d.theta_u_hat_dot - th_26,
    }, extra_inputs={"rate_A": d.rate_A, "rate_theta": d.rate_theta})
    E2 = s.sym["E2"]
    diffs = list(s.expr["diff_A"]) + list(s.expr["diff_theta"])
    differing = sum(not vanishes(sp.sympify(e), E2) for e in diffs)
    grad = "CasADi's dOmega_hat/dA_hat" if design.is_srwnn else "the network's own dy_dA"
    return CheckResult(
        name=f"derived laws = eqs. (25)-(26) ({_design(design)})",
        passed=differing == 0, figure=differing,
        detail=f"{differing}/{len(diffs)} entries differ: A_hat_dot and theta_u_hat_dot "
        "solved from V3 (eq. 27) alone, by cancelling the A_tilde and theta_u_tilde "
        f"coefficients of the worst-case V3_dot, against lambda1 E2 x {grad} and "
        "lambda2 |E2| Lambda_u (gains symbolic)",
        source=f"{_P}.design_checks:derived_law_check",
    )


def derived_law_results(design: Design, quick: bool) -> list[CheckResult]:
    """:func:`derived_law_check` for the design (the SRWNN: every N_w, gradient pair)."""
    if not design.is_srwnn:
        return [derived_law_check(design)]
    return [derived_law_check(design.replace(n_wavelets=nw, gradient=grad))
            for nw in PROOF_WAVELETS for grad in PROOF_GRADIENTS]


def _oracle(r: object, source: str) -> CheckResult:
    return CheckResult(r.name, r.passed, r.error, f"{r.detail} (tolerance {r.tolerance:g})",
                       source)


def srwnn_oracles(design: Design, quick: bool) -> list[CheckResult]:
    """The SRWNN against sympy (values, memory, gradients, a rollout) and FD."""
    from srwnn.verification.oracles.gradient import (
        finite_difference_oracle,
        sympy_gradient_oracle,
    )

    n = 2 if quick else 4
    out = []
    for nw in PROOF_WAVELETS:
        for grad in PROOF_GRADIENTS:
            out.append(_oracle(sympy_gradient_oracle(nw, grad, n_points=n),
                               f"{_P}.gradient_oracles:sympy_gradient_oracle"))
            out.append(_oracle(finite_difference_oracle(nw, grad, n_points=max(1, n - 1)),
                               f"{_P}.gradient_oracles:finite_difference_oracle"))
    return out


def network_oracle(design: Design, quick: bool) -> list[CheckResult]:
    """A user network's ``dy_dA`` against central differences of its ``y``."""
    from srwnn.verification.oracles.gradient import network_gradient_oracle

    r = network_gradient_oracle(design.network, n_points=2 if quick else 4)
    return [_oracle(r, f"{_P}.gradient_oracles:network_gradient_oracle")]


def _controller_points(design: Design, n: int, seed: int = 3) -> list[list[np.ndarray]]:
    """Random controller inputs ``(x, ref, A, mem, theta_u[, dmem_dA])``."""
    net = design.network
    rng = np.random.default_rng(seed)
    from srwnn.symbolic.design import is_recurrent

    out = []
    for _ in range(n):
        A = (np.asarray(net.init(rng), dtype=float).reshape(-1) if net.init is not None
             else rng.uniform(-1, 1, net.n_A))
        pt = [rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 3), A,
              rng.uniform(-0.5, 0.5, net.n_mem), np.abs(rng.uniform(0, 0.5, 3))]
        if is_recurrent(design):
            pt.append(rng.normal(size=(net.n_mem, net.n_A)))
        out.append(pt)
    return out


def sampled_update_check(design: Design, T: float, n_points: int = 3) -> CheckResult:
    """The sampled step at period ``T`` against one Euler step of the continuous rates.

    ``controller_step_function`` of the design with period ``T`` must give
    ``A_next = A + T A_dot``, ``theta_u_next = theta_u + T theta_u_dot`` and the same
    ``delta`` and ``mem_next`` as ``controller_rates_function`` (normwise relative error).
    """
    from srwnn.symbolic.controller import controller_rates_function, controller_step_function

    d = design.replace(T=T)
    step, rates = controller_step_function(d), controller_rates_function(d)
    worst = 0.0
    for pt in _controller_points(d, n_points):
        s = dict(zip(step.name_out(), (np.asarray(v) for v in step(*pt)), strict=True))
        r = dict(zip(rates.name_out(), (np.asarray(v) for v in rates(*pt)), strict=True))
        A, th = pt[2], pt[4]
        pairs = [(s["A_next"].ravel(), A + T * r["A_dot"].ravel()),
                 (s["theta_u_next"].ravel(), th + T * r["theta_u_dot"].ravel()),
                 (s["delta"].ravel(), r["delta"].ravel()),
                 (s["mem_next"].ravel(), r["mem_next"].ravel())]
        for got, want in pairs:
            if want.size:
                scale = max(1.0, float(np.max(np.abs(want))))
                worst = max(worst, float(np.max(np.abs(got - want))) / scale)
    tol = 1e-12
    return CheckResult(
        name=f"sampled update = A + T A_dot (T = {T:g} s)", passed=worst <= tol,
        figure=worst,
        detail=f"controller_step_function at T = {T:g} s against T x controller_rates_function"
        f" at {n_points} random points: max relative error {worst:.1e} (tolerance {tol:g}) "
        "in A_next, theta_u_next, delta and mem_next",
        source=f"{_P}.design_checks:sampled_update_check")


def sampled_update_results(design: Design, quick: bool) -> list[CheckResult]:
    """:func:`sampled_update_check` at each of :data:`UPDATE_PERIODS`."""
    return [sampled_update_check(design, T) for T in UPDATE_PERIODS]


def certificate_results(design: Design, quick: bool) -> list[CheckResult]:
    """Interval certificates of the V3_dot bound (gains of the design)."""
    from srwnn.verification.certificates.region import DEFAULT_BOX, certify_region

    params = design.params
    src = f"{_P}.certificate:certify_region"
    depth = 12 if quick else 15
    cert = certify_region(params, DEFAULT_BOX, max_depth=depth)
    ce = cert.counterexample
    consistent = cert.certified or (ce is not None and ce["value_float"] >= 0)
    bb = cert.residual_bounding_box
    residual = (f"; residual |E2| <= {max(abs(bb[1][0]), abs(bb[1][1])):.3g}, radius "
                f"{cert.residual_radius:.3g}" if bb else "")
    out = [CheckResult(
        name=f"region certificate, V3_dot bound < 0 (beta = {params.beta:g})",
        passed=consistent and cert.certified_fraction > 0,
        figure=cert.certified_fraction,
        detail=f"{100 * cert.certified_fraction:.1f}% certified{residual}. {cert.summary()}",
        source=src)]
    zero = certify_region(params.replace(beta=0.0), DEFAULT_BOX, target="theorem1",
                          max_depth=depth)
    out.append(CheckResult(
        name="region certificate, beta = 0: bound <= -K1 E1^2 - K2 E2^2",
        passed=zero.certified, figure=zero.certified_fraction,
        detail=f"{100 * zero.certified_fraction:.0f}% of the box certified. {zero.summary()}",
        source=src))
    if params.beta > 0:
        pos = certify_region(params, DEFAULT_BOX, target="theorem1", max_depth=6,
                             max_evaluations=2000)
        ce = pos.counterexample
        refuted = not pos.certified and ce is not None and ce["value_float"] > 0
        out.append(CheckResult(
            name=f"region certificate, beta = {params.beta:g}: Theorem 1's bound refuted",
            passed=refuted, figure=None if ce is None else ce["value_float"],
            detail=(f"counterexample excess {ce['value_float']:.3g}" if ce else
                    "no counterexample") + f". {pos.summary()}",
            source=src))
    return out


def attribution_result(design: Design, quick: bool) -> list[CheckResult]:
    """Every way a real run makes V3_dot positive, with its derived evidence."""
    from srwnn.verification.proofs.attribution import attribution

    terms = attribution(design)
    n_active = sum(t.active for t in terms)
    return [CheckResult(
        name="attribution of positive V3_dot terms",
        passed=all(t.established for t in terms), figure=n_active,
        detail=f"{n_active}/{len(terms)} active: " + "; ".join(
            f"{t.name}: {'active' if t.active else 'inactive'}, {t.figure}" for t in terms),
        source=f"{_P}.attribution:attribution")]


def verdict_result(design: Design, quick: bool) -> list[CheckResult]:
    """What Theorem 1 gives for this design (every proof behind it passed)."""
    v = theorem1_verdict(design)
    return [CheckResult(
        name="Theorem 1 verdict", passed=bool(v["proved"]), figure=None,
        detail=("beta = 0: holds; beta > 0: UUB only. " if v["proved"] else "NOT proved. ")
        + str(v["applies"]), source=f"{_P}.proofs:theorem1_verdict")]


def _sentence(detail: dict) -> str:
    """The scalar entries of a trajectory check's detail, as one readable sentence."""
    parts = []
    for k, v in detail.items():
        if isinstance(v, bool):
            parts.append(f"{k.replace('_', ' ')}: {'yes' if v else 'no'}")
        elif isinstance(v, (int, float)):
            parts.append(f"{k.replace('_', ' ')} {v:.3g}" if math.isfinite(v)
                         else f"{k.replace('_', ' ')} {v}")
    return "; ".join(parts)


def _trajectory_result(check: object, fn: str) -> CheckResult:
    return CheckResult(check.name, check.passed, check.figure, _sentence(check.detail),
                       f"{_P}.trajectory:{fn}")


def trajectory_results(design: Design, quick: bool) -> list[CheckResult]:
    """Cases (a) and (c) of :mod:`srwnn.verification.trajectory.lyapunov` (``quick``: 5 s for
    a)."""
    from srwnn.verification.trajectory import lyapunov as tr

    horizon = 5.0 if quick else 20.0
    return [_trajectory_result(tr.check_continuous_decrease(design, horizon=horizon),
                               "check_continuous_decrease"),
            _trajectory_result(tr.check_sampling_remainder(design),
                               "check_sampling_remainder")]


def boundary_layer_result(design: Design, quick: bool) -> list[CheckResult]:
    """Case (b) of :mod:`srwnn.verification.trajectory.lyapunov` (beta > 0; ``quick``: 5 s)."""
    from srwnn.verification.trajectory import lyapunov as tr

    c = tr.check_boundary_layer_bound(design, horizon=5.0 if quick else 20.0)
    return [_trajectory_result(c, "check_boundary_layer_bound")]


__all__ = ["UPDATE_PERIODS", "derived_law_check", "sampled_update_check"]
