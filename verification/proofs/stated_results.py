"""The stated-term check and the registry's groups of it: the design, the SRWNN's variants,
and wrong laws rejected.

:func:`stated_terms_check` (the generalised cancellation of issue 15 item 3, the claim in
:mod:`srwnn.verification.proofs.stated_terms`) combines the exact proof
(:mod:`srwnn.verification.proofs.stated_exact`) with the numeric evaluation and says which
established it. It applies to every modification. Each registry group shares one wall-clock
budget
(:data:`GROUP_BUDGET`): once it is spent, the remaining exact proofs report "undecided" and
the numeric evaluation decides, so ``srwnn verify`` never hangs in sympy.
"""

from __future__ import annotations

import dataclasses
import time

import casadi as ca

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.error_dynamics import AdaptationHook
from srwnn.symbolic.laws.modifications import Modification, RateContext
from srwnn.symbolic.networks.approximator import srwnn_parameter_layout
from srwnn.verification.proofs.cancellation import adaptation_hooks, proof_betas
from srwnn.verification.proofs.designs import design_label, srwnn_variants
from srwnn.verification.proofs.stated_exact import EXACT_BUDGET, exact_proof
from srwnn.verification.proofs.stated_terms import (
    NUMERIC_POINTS,
    NUMERIC_TOL,
    numeric_evaluation,
)
from srwnn.verification.result import CheckResult, source_of

#: Wall-clock budget of the exact proofs of one registry check, s.
GROUP_BUDGET = 90.0


class Deadline:
    """What is left of a group's budget, handed out to its proofs one by one."""

    def __init__(self, seconds: float = GROUP_BUDGET) -> None:
        self.end = time.perf_counter() + seconds

    def next(self) -> float:
        """The budget of the next proof (at most :data:`EXACT_BUDGET`; a millisecond once
        the group's is spent, so that the proof reports undecided at once)."""
        return max(min(EXACT_BUDGET, self.end - time.perf_counter()), 1e-3)


def stated_terms_check(design: Design, *, adaptation: AdaptationHook | None = None,
                       symbolic: tuple[str, ...] | None = None,
                       budget: float = EXACT_BUDGET, points: int = NUMERIC_POINTS
                       ) -> CheckResult:
    """The A_tilde and theta_tilde terms of V3_dot are exactly the modification's stated terms.

    Parameters
    ----------
    design : Design
    adaptation : callable, optional
        Laws that replace the design's (a wrong law must make the check fail).
    symbolic : tuple of str, optional
        Gains kept symbolic in the exact proof (all four, and beta if > 0, by default; the
        modification's settings always are).
    budget : float
        Wall-clock budget of each exact step, s.
    points : int
        Points of the numeric evaluation.

    Returns
    -------
    CheckResult
        ``figure`` the numeric evaluation's largest relative residual; ``data`` holds
        ``established_by`` ("exact proof", "numeric evaluation" or None), ``exact``,
        ``steps``, ``max_residual``, ``points``, ``active_points`` and any
        ``counterexample``.
    """
    design = require_design(design)
    mod = design.modification
    exact = exact_proof(design, adaptation=adaptation, symbolic=symbolic, budget=budget)
    num = numeric_evaluation(design, adaptation=adaptation, points=points)
    numeric_ok = num["max_residual"] <= NUMERIC_TOL
    vacuous = mod.name != "none" and num["active"] == 0
    if exact["verdict"] == "proved" and numeric_ok:
        by = "exact proof"
    elif exact["verdict"] == "undecided" and numeric_ok and not vacuous:
        by = "numeric evaluation"
    else:
        by = None
    beta = design.params.beta
    beta_txt = "beta symbolic" if beta > 0 else "beta = 0"
    label = design_label(design)
    what = "0 (no modification)" if mod.name == "none" else f"the {mod.name} stated terms"
    if by == "exact proof":
        verdict = (f"exact: every coefficient equals {what} for every value of the gains and "
                   f"settings ({', '.join(f'{k} {v}' for k, v in exact['steps'].items())})")
    elif by:
        verdict = (f"established by the numeric evaluation (exact proof undecided: "
                   f"{exact['why']})")
    else:
        why = []
        if exact["verdict"] != "proved":
            why.append(f"exact proof {exact['verdict']}: {exact['why']}")
        if not numeric_ok:
            why.append(f"numeric residual {num['max_residual']:.3g} > {NUMERIC_TOL:g}")
        elif vacuous:
            why.append("the modification never acted at the numeric points")
        verdict = "FAILED: " + "; ".join(why)
    detail = (f"{label}, {beta_txt}: dV3_dot/dA_tilde = -(d2V/dA_tilde2) Delta_A and "
              f"dV3_dot/dtheta_tilde = (d2V/dtheta_tilde2) Delta_theta with Delta the "
              f"modification's stated_change: {verdict}; numeric: largest relative residual "
              f"{num['max_residual']:.2g} at {num['points']} points ({num['active']} where "
              f"the modification acts)")
    return CheckResult(
        name=(f"A_tilde and theta_tilde terms cancel ({label}, {beta_txt})" if mod.name == "none"
              else f"A_tilde and theta_tilde terms = {what} ({label}, {beta_txt})"),
        passed=by is not None, figure=num["max_residual"], detail=detail,
        source=source_of(stated_terms_check),
        data={"established_by": by, "exact": exact["verdict"], "steps": exact["steps"],
              "max_residual": num["max_residual"],
              "points": num["points"], "active_points": num["active"],
              "counterexample": num["counterexample"], "witness": exact["witness"]})


def stated_terms_results(design: Design, quick: bool) -> list[CheckResult]:
    """The design's A_tilde and theta_tilde terms are its modification's stated terms, with
    beta symbolic and beta = 0 (the sign controller)."""
    clock = Deadline()
    return [stated_terms_check(design.replace(beta=b), budget=clock.next())
            for b in proof_betas(design)]


def stated_terms_sweep(design: Design, quick: bool) -> list[CheckResult]:
    """The same for the SRWNN with N_w in {1, 2} and both gradient modes (beta symbolic)."""
    own = (srwnn_parameter_layout(design.approximator).n_wavelets,
           design.approximator.gradient)
    clock = Deadline()
    beta = proof_betas(design)[0]
    out = []
    for variant in srwnn_variants(design):
        net = variant.approximator
        if (srwnn_parameter_layout(net).n_wavelets, net.gradient) == own:
            continue  # the design itself: stated_terms_results
        out.append(stated_terms_check(variant.replace(beta=beta), budget=clock.next()))
    return out


def flipped_rates(modification: Modification) -> Modification:
    """``modification`` with the change its ``rates()`` make applied with the wrong sign."""
    base = type(modification)

    @dataclasses.dataclass(frozen=True)
    class FlippedRates(base):
        def rates(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
                  ) -> tuple[ca.SX, ca.SX]:
            Am, tm = super().rates(A_dot, theta_dot, ctx)
            return 2 * A_dot - Am, 2 * theta_dot - tm

    return FlippedRates(**modification.settings())


def flipped_statement(modification: Modification) -> Modification:
    """``modification`` whose ``stated_change()`` has the wrong sign."""
    base = type(modification)

    @dataclasses.dataclass(frozen=True)
    class FlippedStatement(base):
        def stated_change(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
                          ) -> tuple[ca.SX, ca.SX]:
            Am, tm = super().stated_change(A_dot, theta_dot, ctx)
            return -Am, -tm

    return FlippedStatement(**modification.settings())


def wrong_laws(design: Design) -> dict[str, tuple[Design, AdaptationHook | None]]:
    """The deliberately wrong variants of the design the check must reject: ``name ->
    (design, adaptation hook)``."""
    hooks = adaptation_hooks()
    d = design.replace(beta=proof_betas(design)[0])
    mod = design.modification
    out: dict[str, tuple[Design, AdaptationHook | None]] = {
        "dropped_component": (d, hooks["dropped_component"])}
    if mod.name == "none":
        out["flipped_sign"] = (d, hooks["flipped_sign"])
        out["double_lambda1"] = (d, hooks["double_lambda1"])
    else:
        out["flipped_rates"] = (d.replace(modification=flipped_rates(mod)), None)
        out["flipped_stated_change"] = (d.replace(modification=flipped_statement(mod)), None)
    return out


def stated_rejection_results(design: Design, quick: bool) -> list[CheckResult]:
    """The stated-term check rejects deliberately wrong laws of this design: a wrong eq. (25)
    (a dropped gradient component; for ``none`` also a flipped sign and a doubled
    lambda1), and for a modification its rates or its stated change with the sign
    flipped."""
    clock = Deadline()
    rejected = []
    for name, (wrong, hook) in wrong_laws(design).items():
        r = stated_terms_check(wrong, adaptation=hook, budget=clock.next())
        rejected.append((name, not r.passed, r.data.get("exact")))
    n_ok = sum(ok for _, ok, _ in rejected)
    return [CheckResult(
        name="stated-term check rejects wrong laws", passed=n_ok == len(rejected),
        figure=n_ok,
        detail=f"{n_ok}/{len(rejected)} rejected: " + "; ".join(
            f"{n}: {'rejected' if ok else 'NOT rejected'} (exact proof {how})"
            for n, ok, how in rejected),
        source=source_of(stated_rejection_results),
        data={n: ok for n, ok, _ in rejected})]


__all__ = ["GROUP_BUDGET", "Deadline", "flipped_rates", "flipped_statement",
           "stated_rejection_results", "stated_terms_check", "stated_terms_results",
           "stated_terms_sweep", "wrong_laws"]
