"""Proved ultimate bounds ``V3_dot <= -c V3 + b`` of the robust modifications (issue 9).

Each modification names the argument that bounds its loop (``Modification.bound``); the
known arguments are :data:`srwnn.verification.proofs.bound_forms.ARGUMENTS`. A modification
that names none has no proved bound: :func:`ultimate_bound` says "no proved bound for
modification X" and the checks registry skips the check with that reason (never a KeyError,
never a failure). Each step below is an identity sympy reduces to 0 or an inequality shown as
a sum of squares (or a product of nonnegative symbols); none is a comment.

Assumptions (Assumption 4 made explicit): ``|alpha| <= delta_u = theta_u*^T Lambda_u``;
``||A*|| <= M``; ``||theta_u*|| <= Theta``; ``|psi_d| <= P0``, ``|psi_d_dot| <= P1`` (the
paper's reference: P0 = 3, P1 = 1.3); the law (24) unsaturated, continuous time.

1-2. the structure of V3_dot by AD and the modification's stated term
   (:mod:`srwnn.verification.proofs.bound_structure`);
3. ``sigma A_tilde^T A_hat = sigma/2 (||A*||^2 - ||A_tilde||^2 - ||A_hat||^2)`` and
   ``-sigma theta_tilde^T theta_hat = -sigma/2 (||theta_tilde||^2 + ||theta_hat||^2 -
   ||theta*||^2)``;
4. Assumption 4 lemma; ``|E2| delta_u - delta_hat E2^2/(|E2|+beta) + theta_tilde^T Lambda
   |E2| = delta_hat beta |E2| / (|E2|+beta) <= beta sum |theta_hat_i| Lambda_i``;
5. ``|x1| <= |E1| + P0``, ``|x2| <= |E2| + K1 |E1| + P1`` (triangle inequality, by squares);
6. Young's inequalities, as one sum-of-squares identity;
7. ``-c V3 + b - (the bound) = sum of nonnegative coefficients times squares``, the
   coefficients nonnegative exactly when ``c <= min(K1, K2, lambda1 sigma1, lambda2
   sigma2)`` and ``sigma2 >= 4 beta^2 max(1/K1, K1 + 1/(2 K2))`` (checked in exact
   rationals at the design's values; :func:`srwnn.verification.proofs.bound_forms.closed_forms`;
   that these typed conditions are exactly the ones the identity's coefficients need is
   proved for every value by :mod:`srwnn.verification.proofs.side_conditions`).

Projection: 2-3 are replaced by the projection lemma ``(theta - theta*)^T (Proj(theta, y) -
y) <= 0`` for ``theta*`` in the inner set, and the invariance of the outer set, which bounds
``|theta_hat_i| <= theta_u_max`` and ``||A_tilde||``; the graph's rates are checked against
the typed operator. The e argument is a disproof: its leakage vanishes with E2, so at
``E2 = 0`` V3_dot does not depend on A_tilde while ``-c V3`` goes to minus infinity with it;
the counterexample is evaluated on the CasADi graph (:func:`counterexample`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict

import numpy as np

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.closed_loop import closed_loop
from srwnn.verification.certificates.bound import certificate_checks
from srwnn.verification.oracles.modification_rates import rate_operator_check
from srwnn.verification.proofs.bound_algebra import (
    final_identity,
    projection_lemma,
    robust_term_steps,
    sigma_identities,
    triangle_lemma,
    young_projection,
    young_sigma,
)
from srwnn.verification.proofs.bound_forms import (
    BoundAssumptions,
    argument_of,
    closed_forms,
    missing_argument,
)
from srwnn.verification.proofs.bound_structure import structure_check
from srwnn.verification.proofs.designs import srwnn_variants
from srwnn.verification.proofs.side_conditions import side_conditions_hold
from srwnn.verification.proofs.theorem1 import alpha_lemma
from srwnn.verification.result import CheckResult, source_of


def parse_bounds(text: str | None, where: str = "bounds") -> BoundAssumptions:
    """``"M,THETA,P0,P1"`` (the ``--bounds`` option) as :class:`BoundAssumptions`.

    Raises
    ------
    ValueError
        Naming ``where``, unless four finite numbers in ``[0, MAX_GAIN]``.
    """
    if text is None:
        return BoundAssumptions()
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        vals = []
    if len(vals) != 4 or not all(math.isfinite(v) and v >= 0 for v in vals):
        raise ValueError(f"{where} must be four numbers >= 0 M,THETA,P0,P1, got {text!r}")
    M, Th, P0, P1 = vals
    try:
        return BoundAssumptions(psi_d_max=P0, psi_d_dot_max=P1, A_star_max=M,
                                theta_star_max=Th)
    except ValueError as exc:
        raise ValueError(f"{where} {text!r}: {exc}") from None


def counterexample(design: Design, c: float | None = None, b: float = 1e6
                   ) -> dict[str, float]:
    """A point where ``V3_dot > -c V3 + b`` for the design's loop (CasADi graph).

    At ``E2 = 0`` (exactly: psi_d = 0.5, E1 = 0.25, r = -K1 E1 + psi_d_dot) V3_dot does not
    depend on A_tilde where the leakage vanishes with E2 (and for sigma with sigma1 = 0),
    while V3 grows as ``||A_tilde||^2 / (2 lambda1)``; ``A* = A_hat + R e_1`` with R large
    breaks any ``c > 0`` (``c = min(K1, K2)`` by default) and any ``b``.
    """
    design = require_design(design)
    p, net = design.params, design.approximator
    c = min(p.k1, p.k2) if c is None else c
    f = closed_loop(design).function(("v3", "vdot3"))
    psi_d, E1, dpsi = 0.5, 0.25, 0.25
    # measured extras (the (v, r) map's v) and the controller's own states (a kept rudder
    # command) at 0: V3 depends on neither
    x = np.concatenate([[psi_d + E1, -p.k1 * E1 + dpsi], np.zeros(f.nnz_in(0) - 2)])
    ref = [psi_d, dpsi, 0.1]
    A = np.full(net.n_A, 0.3)
    th = np.array([0.2, 0.1, 0.1])
    mem = np.zeros(net.n_mem)
    extra = [np.zeros((net.n_mem, net.n_A))] if net.recurrent else []
    if "aux" in f.name_in():
        extra.append(np.zeros(f.nnz_in(f.name_in().index("aux"))))

    def at(R: float) -> tuple[float, float]:
        A_star = A.copy()
        A_star[0] += R
        v, vd = f(x, ref, A, mem, th, A_star, th, 0.0, *extra)
        return float(v), float(vd)

    v0, vd0 = at(0.0)
    R = math.sqrt(2 * p.lambda1 * (b + abs(vd0) + 1) / c) if p.lambda1 > 0 else 1.0
    v, vd = at(R)
    return {"R": R, "V3": v, "V3_dot": vd, "V3_dot_at_R0": vd0, "c": c, "b": b,
            "violation": vd - (-c * v + b)}


@functools.lru_cache(maxsize=16)
def proof_steps(design: Design, variants: tuple[Design, ...]) -> tuple[CheckResult, ...]:
    """Every step of the design's argument (structure at each of ``variants``), cached per
    design object."""
    arg = argument_of(design)
    mod = design.modification.name
    out = [structure_check(v) for v in variants]
    if arg.operator:
        out.append(rate_operator_check(design))
    n_A = design.approximator.n_A
    algebra: list[tuple[str, bool]] = [("Assumption 4 lemma", alpha_lemma().passed),
                                       ("robust-term identity and bound", robust_term_steps()),
                                       ("triangle inequality |x| <= |E| + P", triangle_lemma())]
    if arg.name == "sigma":
        algebra += [("sigma completing-the-square identities", sigma_identities(n_A)),
                    ("Young inequalities (sum of squares)", young_sigma()[0])]
    elif arg.name == "projection":
        algebra += [("projection lemma and invariance", projection_lemma()),
                    ("Young inequalities (sum of squares)", young_projection())]
    if arg.proves:
        algebra.append(("-c V3 + b - bound = nonnegative combination",
                        final_identity(arg.name)))
    src = source_of(proof_steps)
    out += [CheckResult(name=f"ultimate bound: {name} ({mod})", passed=bool(ok), figure=None,
                        detail=name + (" holds" if ok else " FAILED"), source=src)
            for name, ok in algebra]
    if arg.name == "sigma":  # the conditions the bound is evaluated with are step 7's
        ok, why = side_conditions_hold(arg.name)
        out.append(CheckResult(
            name=f"ultimate bound: side conditions = step 7's coefficients ({mod})",
            passed=ok, figure=None,
            detail="every coefficient of -c V3 + b - bound is nonnegative exactly under the "
            "conditions the bound is evaluated with: " + why,
            source=source_of(side_conditions_hold)))
    return tuple(out)


def _no_bound(out: dict[str, object], text: str, ce: dict | None) -> dict[str, object]:
    out.update(c=None, b=None, E1_max=None, E2_max=None,
               weight_error_max={"A_tilde": None, "theta_u_tilde": None}, proved=False,
               conditions={}, text=text, latex="", counterexample=ce)
    return out


def ultimate_bound(design: Design, bounds: BoundAssumptions | None = None, *,
                   variants: tuple[Design, ...] | None = None) -> dict[str, object]:
    """The proved ultimate bound of the design's modification at the stated ``bounds``.

    Parameters
    ----------
    design : Design
    bounds : BoundAssumptions, optional
    variants : tuple of Design, optional
        The designs the structure step is proved on (the design itself by default).

    Returns
    -------
    dict
        ``modification``, ``argument``, ``c``, ``b``, ``E1_max``, ``E2_max``
        (``sqrt(2 b / c)``), ``weight_error_max`` (``||A_tilde|| <= sqrt(2 lambda1 b /
        c)``, ``||theta_tilde|| <= sqrt(2 lambda2 b / c)``), ``proved``, ``conditions``,
        ``assumptions``, ``text``, ``latex``, ``steps`` and, where no bound holds,
        ``counterexample``. Numbers are None where there is no bound (strict JSON). A
        modification without a known argument: ``proved`` false, ``text`` "no proved bound
        for modification X", no steps.
    """
    design = require_design(design)
    bounds = BoundAssumptions() if bounds is None else bounds
    arg = argument_of(design)
    out: dict[str, object] = {"modification": design.modification.name,
                              "argument": None if arg is None else arg.name,
                              "assumptions": asdict(bounds), "steps": []}
    if arg is None:
        return _no_bound(out, missing_argument(design), None)
    steps = proof_steps(design, (design,) if variants is None else tuple(variants))
    out["steps"] = [s.to_dict() for s in steps]
    if not arg.proves:
        return _no_bound(out, "no bound V3_dot <= -c V3 + b: at E2 = 0 V3_dot does not "
                         f"depend on A_tilde ({arg.why}), so -c V3 + b falls below it as "
                         "||A_tilde|| grows", counterexample(design))
    cf = closed_forms(design, bounds)
    c, b = cf["c"], cf["b"]
    conditions = {k: bool(v) for k, v in cf["conditions"].items()}
    radius = math.sqrt(2 * b / c) if c > 0 else math.inf  # inf where b / c overflows
    if c > 0 and not math.isfinite(radius):  # the algebra holds, the figures are past a double
        conditions["b and sqrt(2 b / c) finite in double precision (these values overflow "
                   "them)"] = False
    # proved means a bound to state: never "proved" with c = 0, b or E1_max null
    proved = (all(conditions.values()) and all(s.passed for s in steps) and c > 0
              and math.isfinite(radius))
    finite = proved
    p = design.params
    out.update(
        c=c if c > 0 else None, b=b if math.isfinite(b) else None, proved=proved,
        conditions=conditions,
        text=cf["text"], latex=r"\dot V_3 \le -c V_3 + b,\quad " + cf["latex"],
        E1_max=radius if finite else None,
        E2_max=radius if finite else None,
        weight_error_max={
            "A_tilde": math.sqrt(2 * p.lambda1 * b / c) if finite else None,
            "theta_u_tilde": math.sqrt(2 * p.lambda2 * b / c) if finite else None},
        counterexample=None if c > 0 else counterexample(design, c=min(p.k1, p.k2)),
    )
    return out


def ultimate_bound_checks(design: Design, quick: bool = False) -> list[CheckResult]:
    """The ultimate-bound checks of a design, for ``srwnn verify`` (the checks registry).

    For a proving argument (sigma, projection): every proof step (the SRWNN at N_w = 1 and 2
    unless ``quick``) and the conditions at the design's gains; the check passes only if the
    bound is proved, and then the interval certificate of V3_dot < 0 outside the set
    (:mod:`srwnn.verification.certificates.bound`) is added. For a disproof (e) the claim
    checked is that no such bound holds: it passes when the counterexample violates
    ``V3_dot <= -c V3 + b``.

    Raises
    ------
    ValueError
        "no proved bound for modification X" for a modification without a known argument
        (the registry skips the check for it with that reason).
    """
    design = require_design(design)
    reason = missing_argument(design)
    if reason:
        raise ValueError(reason)
    arg = argument_of(design)
    variants = (design,) if quick else tuple(srwnn_variants(design, gradients=(
        design.approximator.gradient,)))
    res = ultimate_bound(design, variants=variants)
    checks = list(proof_steps(design, variants))
    mod, src = design.modification.name, source_of(ultimate_bound_checks)
    if arg.proves:
        bad = [k for k, v in res["conditions"].items() if not v]
        checks.append(CheckResult(
            name=f"ultimate bound proved ({mod})", passed=bool(res["proved"]),
            figure=res["c"],
            detail=(f"V3_dot <= -c V3 + b with c = {res['c']:.4g}, b = {res['b']:.4g}, "
                    f"E1_max = {res['E1_max']:.4g}" if res["proved"] else
                    "NOT proved" + (f": conditions fail: {'; '.join(bad)}" if bad else "")),
            source=src, data={"c": res["c"], "b": res["b"], "E1_max": res["E1_max"]}))
        if res["proved"]:
            checks += certificate_checks(design, quick=quick)
        return checks
    ce = res["counterexample"]
    checks.append(CheckResult(
        name=f"no ultimate bound of this form ({mod})", passed=ce["violation"] > 0
        and abs(ce["V3_dot"] - ce["V3_dot_at_R0"]) < 1e-9 * (1 + abs(ce["V3_dot"])),
        figure=ce["violation"],
        detail=f"counterexample: E2 = 0, ||A_tilde|| = {ce['R']:.3g}: V3_dot = "
        f"{ce['V3_dot']:.3g} (unchanged from A_tilde = 0) > -c V3 + b = "
        f"{-ce['c'] * ce['V3'] + ce['b']:.3g} for c = {ce['c']:.3g}, b = {ce['b']:.3g}",
        source=src, data=ce))
    return checks


def _fmt(v: object) -> str:
    return "none" if v is None else f"{v:.4g}"


def ultimate_bound_text(res: dict[str, object]) -> str:
    """Plain-text lines of :func:`ultimate_bound` for ``srwnn derive``."""
    a = res["assumptions"]
    lines = [
        f"ultimate bound ({res['modification']}): "
        + ("PROVED" if res["proved"] else "no bound V3_dot <= -c V3 + b"),
        f"  assumptions: |alpha| <= theta*^T Lambda_u, ||A*|| <= M = {a['A_star_max']:g}, "
        f"||theta*|| <= Theta = {a['theta_star_max']:g}, |psi_d| <= P0 = {a['psi_d_max']:g}, "
        f"|psi_d_dot| <= P1 = {a['psi_d_dot_max']:g}",
        f"  {res['text']}",
    ]
    if res["c"] is not None:
        w = res["weight_error_max"]
        lines.append(f"  c = {_fmt(res['c'])}, b = {_fmt(res['b'])}, E1_max = E2_max = "
                     f"{_fmt(res['E1_max'])}, ||A_tilde|| <= {_fmt(w['A_tilde'])}, "
                     f"||theta_tilde|| <= {_fmt(w['theta_u_tilde'])}")
    for name, ok in res["conditions"].items():
        lines.append(f"  condition {name}: {'holds' if ok else 'FAILS'}")
    ce = res.get("counterexample")
    if ce:
        lines.append(f"  counterexample: E2 = 0, ||A_tilde|| = {ce['R']:.3g}: V3_dot = "
                     f"{ce['V3_dot']:.3g} > -c V3 + b = {-ce['c'] * ce['V3'] + ce['b']:.3g} "
                     f"(c = {ce['c']:.3g}, b = {ce['b']:.3g}); any c > 0, b fail likewise")
    return "\n".join(lines) + "\n"


def ultimate_bound_markdown(res: dict[str, object]) -> str:
    """A Markdown/LaTeX section of :func:`ultimate_bound` for ``srwnn derive --latex``."""
    out = [f"\n## Ultimate bound ({res['modification']})\n"]
    if res["latex"]:
        out.append(f"$$ {res['latex']} $$\n")
    out.append("```\n" + ultimate_bound_text(res) + "```\n")
    return "\n".join(out)


def ultimate_bound_json(res: dict[str, object]) -> dict[str, object]:
    """Strict-JSON form of :func:`ultimate_bound` (the ``ultimate_bound`` key of derive)."""
    keep = ("modification", "argument", "c", "b", "E1_max", "E2_max", "weight_error_max",
            "proved", "conditions", "assumptions", "text", "latex", "counterexample")
    return {k: res[k] for k in keep}


__all__ = ["counterexample", "parse_bounds",
           "proof_steps", "ultimate_bound", "ultimate_bound_checks", "ultimate_bound_json",
           "ultimate_bound_markdown", "ultimate_bound_text"]
