"""Run every verification of issue 3 and report each as a :class:`CheckResult`.

The checks: the exact A_tilde cancellation for N_w in {1, 2} and both gradient modes (beta
symbolic and beta = 0), the rejection of three wrong designs by that same check, the V3_dot
bound and what Theorem 1 gives, the adaptation laws derived from V3 against eqs. (25)-(26),
the gradient oracles, the interval certificates and the attribution of the terms a real run
adds. ``srwnn verify`` prints them; ``srwnn reproduce`` puts them in its report.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import sympy as sp

from srwnn.symbolic.error_dynamics import symbolic_gains
from srwnn.symbolic.law_derivation import derive_adaptation_laws
from srwnn.symbolic.params import ControllerParams
from srwnn.verification.attribution import attribution
from srwnn.verification.certificate import DEFAULT_BOX, certify_region
from srwnn.verification.gradient_oracles import finite_difference_oracle, sympy_gradient_oracle
from srwnn.verification.proofs import (
    PROOF_GRADIENTS,
    PROOF_WAVELETS,
    adaptation_hooks,
    bound_proofs,
    cancellation_check,
    paper_adaptation_laws,
    sympy_closed_loop,
    theorem1_verdict,
    vanishes,
)


@dataclass(frozen=True)
class CheckResult:
    """One verification's outcome.

    Attributes
    ----------
    name : str
        What was checked.
    passed : bool
    figure : str
        The headline number of the check.
    detail : str
        One or two sentences: the claim and what was found.
    """

    name: str
    passed: bool
    figure: str
    detail: str

    def to_dict(self) -> dict[str, object]:
        """``{"name", "passed", "figure", "detail"}``."""
        return asdict(self)


def derived_law_check(params: ControllerParams) -> CheckResult:
    """Prove that the laws derived from V3 alone equal eqs. (25)-(26) for every gain value."""
    gains = symbolic_gains(("k1", "k2", "lambda1", "lambda2", "beta"))
    d = derive_adaptation_laws(params.replace(beta=max(params.beta, 1.0)), gains=gains)
    cl = d.closed
    A_25, th_26 = paper_adaptation_laws(cl.domega_dA, cl.E2, cl.law.Lambda_u,
                                   lambda1=gains["lambda1"], lambda2=gains["lambda2"])
    s = sympy_closed_loop(params, closed=cl, extra={
        "diff_A": d.A_hat_dot - A_25, "diff_theta": d.theta_u_hat_dot - th_26,
    }, extra_inputs={"rate_A": d.rate_A, "rate_theta": d.rate_theta})
    E2 = s.sym["E2"]
    diffs = list(s.expr["diff_A"]) + list(s.expr["diff_theta"])
    differing = sum(not vanishes(sp.sympify(e), E2) for e in diffs)
    design = f"N_w = {params.n_wavelets}, {params.gradient}"
    return CheckResult(
        name=f"derived laws = eqs. (25)-(26) ({design})",
        passed=differing == 0,
        figure=f"{differing}/{len(diffs)} entries differ",
        detail="A_hat_dot and theta_u_hat_dot solved from V3 (eq. 27) alone, by cancelling "
        "the A_tilde and theta_u_tilde coefficients of the worst-case V3_dot, equal "
        "lambda1 dOmega_hat/dA_hat E2 and lambda2 |E2| Lambda_u exactly (gains symbolic)",
    )


def _proof_checks(params: ControllerParams) -> list[CheckResult]:
    out = []
    for nw in PROOF_WAVELETS:
        for grad in PROOF_GRADIENTS:
            design = params.replace(n_wavelets=nw, gradient=grad)
            for beta in (max(params.beta, 1.0), 0.0):
                r = cancellation_check(design.replace(beta=beta))
                out.append(CheckResult(r.name, r.passed, r.figure, r.detail))
    rejected = []
    for name, hook in adaptation_hooks().items():
        r = cancellation_check(params, adaptation=hook)
        rejected.append((name, not r.passed, r.figure))
    out.append(CheckResult(
        name="cancellation check rejects wrong designs",
        passed=all(ok for _, ok, _ in rejected),
        figure=f"{sum(ok for _, ok, _ in rejected)}/{len(rejected)} rejected",
        detail="; ".join(f"{n}: {'rejected' if ok else 'NOT rejected'} ({fig})"
                         for n, ok, fig in rejected),
    ))
    for r in bound_proofs(params):
        out.append(CheckResult(r.name, r.passed, r.figure, r.detail))
    return out


def _oracle_checks(quick: bool) -> list[CheckResult]:
    out = []
    n_points = 2 if quick else 4
    for nw in PROOF_WAVELETS:
        for grad in PROOF_GRADIENTS:
            for r in (sympy_gradient_oracle(nw, grad, n_points=n_points),
                      finite_difference_oracle(nw, grad, n_points=max(1, n_points - 1))):
                out.append(CheckResult(
                    r.name, r.passed, f"{r.error:.1e} (tol {r.tolerance:g})", r.detail))
    return out


def _certificate_checks(params: ControllerParams, quick: bool) -> list[CheckResult]:
    depth = 12 if quick else 15
    out = []
    cert = certify_region(params, DEFAULT_BOX, max_depth=depth)
    ce = cert.counterexample
    consistent = cert.certified or (ce is not None and ce["value_float"] >= 0)
    bb = cert.residual_bounding_box
    out.append(CheckResult(
        name=f"region certificate, V3_dot bound < 0 (beta = {params.beta:g})",
        passed=consistent and cert.certified_fraction > 0,
        figure=(f"{100 * cert.certified_fraction:.1f}% certified; residual |E2| <= "
                f"{max(abs(bb[1][0]), abs(bb[1][1])):.3g}, radius {cert.residual_radius:.3g}"
                if bb else "100% certified"),
        detail=cert.summary(),
    ))
    zero = certify_region(params.replace(beta=0.0), DEFAULT_BOX, target="theorem1",
                          max_depth=depth)
    out.append(CheckResult(
        name="region certificate, beta = 0: bound <= -K1 E1^2 - K2 E2^2",
        passed=zero.certified,
        figure=f"{100 * zero.certified_fraction:.0f}% of the box certified",
        detail=zero.summary(),
    ))
    if params.beta > 0:
        pos = certify_region(params, DEFAULT_BOX, target="theorem1", max_depth=6,
                             max_evaluations=2000)
        refuted = not pos.certified and pos.counterexample is not None and (
            pos.counterexample["value_float"] > 0)
        out.append(CheckResult(
            name=f"region certificate, beta = {params.beta:g}: Theorem 1's bound refuted",
            passed=refuted,
            figure=(f"counterexample excess {pos.counterexample['value_float']:.3g}"
                    if pos.counterexample else "no counterexample"),
            detail=pos.summary(),
        ))
    return out


def run_checks(
    params: ControllerParams | None = None, *, quick: bool = False
) -> list[CheckResult]:
    """Run every verification.

    Parameters
    ----------
    params : ControllerParams, optional
        Design (Table 1 by default); the exact proofs also cover N_w in {1, 2} and both
        gradient modes whatever ``params`` says.
    quick : bool
        Fewer oracle points and shallower certificates (same proofs).

    Returns
    -------
    list of CheckResult
    """
    params = ControllerParams() if params is None else params
    results = _proof_checks(params)
    for nw in PROOF_WAVELETS:
        for grad in PROOF_GRADIENTS:
            results.append(derived_law_check(params.replace(n_wavelets=nw, gradient=grad)))
    results += _oracle_checks(quick)
    results += _certificate_checks(params, quick)
    terms = attribution(params)
    results.append(CheckResult(
        name="attribution of positive V3_dot terms",
        passed=all(t.established for t in terms),
        figure=f"{sum(t.active for t in terms)}/{len(terms)} active",
        detail="; ".join(f"{t.name}: {'active' if t.active else 'inactive'}, {t.figure}"
                         for t in terms),
    ))
    verdict = theorem1_verdict(params)
    results.append(CheckResult(
        name="Theorem 1 verdict", passed=bool(verdict["proved"]),
        figure="beta = 0: holds; beta > 0: UUB only" if verdict["proved"] else "NOT proved",
        detail=str(verdict["applies"]),
    ))
    return results


def all_passed(results: list[CheckResult]) -> bool:
    """Whether every check passed (and there was at least one)."""
    return bool(results) and all(r.passed for r in results)


__all__ = ["CheckResult", "all_passed", "derived_law_check", "run_checks"]
