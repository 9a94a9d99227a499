"""What holds for the law structures beyond eq. (24) (issue 17, item 2), proved exactly.

For a design whose law (:mod:`srwnn.symbolic.laws.structures`) writes V3 (eq. 27) in its own
errors ``(e1, e2)`` (the compensated tracking errors ``v1 = z1 - xi1``, ``v2 = z2 - xi2`` of
command-filtered backstepping; the augmented error ``e1 = E1 + k_I chi`` and ``E2`` of the
integral law), V3_dot is derived by CasADi along the law's own closed loop (its states at
their rates, :func:`srwnn.symbolic.laws.closed_loop.closed_loop`), translated into sympy
and shown, for every value of the symbolic gains (K1, K2, lambda1, lambda2, beta, and the
integral gain):

1. every A_tilde term cancels (the coefficient of each A_tilde entry is identically 0);
2. ``V3_dot = -K1 e1^2 - K2 e2^2 + e2 alpha - delta_u_hat e2 r(e2)
   + theta_u_tilde^T Lambda_u |e2|`` exactly, ``r(e2) = e2 / (|e2| + beta)`` (``sign`` for
   ``beta = 0``): the adaptation laws solved from V3 in ``(e1, e2)`` are eqs. (25)-(26) with
   ``E2 -> e2`` (the compensated error drives the adaptation);
3. hence, with Assumption 4 (:func:`srwnn.verification.proofs.theorem1.alpha_lemma`),
   ``V3_dot <= -K1 e1^2 - K2 e2^2 + delta_u_hat beta |e2| / (|e2| + beta)``;
4. for command-filtered backstepping: V3_dot does not depend on the applied command at all
   (``dV3_dot / d delta_applied = 0``), so the rudder saturation and rate limit, and the
   filters' magnitude and rate limits (which enter only the filter's own rate), never reach
   V3_dot or the weights.

What this does not give, stated in the results: the heading error is ``z1 = e1 + xi1``
(command filter) or ``E1 = e1 - k_I chi`` (integral); the first tracks only while ``xi1``
decays (the limits inactive), the second is ``e1`` through the stable filter
``chi_dot = -k_I chi + e1``. As for eq. (24), ``beta > 0`` leaves the boundary-layer term,
so the bound gives uniform ultimate boundedness only while ``delta_u_hat`` stays bounded.

Coordinates: every law's ``e2`` is the yaw rate minus a function of the other signals
(``de2/dr = 1``, checked), so sympy reads ``r = e2 + c``; the wrapped heading is read on its
chart |E1| < pi (:func:`srwnn.verification.proofs.sympy_loop.proof_chart`). Deliberately
wrong structures (:func:`wrong_laws`) must make the proof fail, and do.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import casadi as ca
import sympy as sp

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.closed_loop import closed_loop
from srwnn.symbolic.laws.control_law import ControlLaw
from srwnn.symbolic.laws.error_dynamics import symbolic_gains
from srwnn.symbolic.laws.structures import Law, LawContext, LawSignals
from srwnn.symbolic.laws.structures.command_filtered import CommandFiltered
from srwnn.symbolic.laws.structures.integral import IntegralLaw
from srwnn.verification.proofs.cancellation import proof_betas
from srwnn.verification.proofs.designs import design_label
from srwnn.verification.proofs.sympy_bridge import function_to_sympy
from srwnn.verification.proofs.sympy_loop import GAINS, proof_chart, real_symbol, vanishes
from srwnn.verification.result import CheckResult, source_of


def claimed(cl: object, beta: object) -> ca.SX:
    """The claim of item 2 in the closed loop's CasADi symbols (typed from the statement)."""
    e1, e2 = cl.E1, cl.E2
    k1, k2 = cl.gains["k1"], cl.gains["k2"]
    s = cl.symbols
    lam = cl.law.Lambda_u
    dhat = ca.dot(s.theta_u_hat, lam)
    robust = ca.sign(e2) if isinstance(beta, (int, float)) and beta == 0 else e2 / (
        ca.fabs(e2) + beta)
    return (-k1 * e1**2 - k2 * e2**2 + e2 * s.alpha - dhat * e2 * robust
            + ca.dot(s.theta_u_hat - s.theta_u_star, lam) * ca.fabs(e2))


def bound_claim(cl: object, beta: object) -> ca.SX:
    """``-K1 e1^2 - K2 e2^2 + delta_u_hat beta |e2|/(|e2|+beta) + (e2 alpha - |e2| delta_u)``."""
    e1, e2 = cl.E1, cl.E2
    base = -cl.gains["k1"] * e1**2 - cl.gains["k2"] * e2**2
    dhat = ca.dot(cl.symbols.theta_u_hat, cl.law.Lambda_u)
    if not (isinstance(beta, (int, float)) and beta == 0):
        base = base + dhat * beta * ca.fabs(e2) / (ca.fabs(e2) + beta)
    return base + e2 * cl.symbols.alpha - ca.fabs(e2) * cl.delta_u


@dataclass(frozen=True)
class LawProof:
    """The outcome of :func:`law_proof`: the counts the results report."""

    a_tilde_left: int
    closed_form: bool
    bound: bool
    command_free: bool | None
    unit_rate: bool


def law_proof(design: Design, *, law: Law | None = None) -> LawProof:
    """Prove items 1-4 of the module docstring for ``design`` (its law, or ``law``).

    Gains K1, K2, lambda1, lambda2 (beta when ``beta > 0``) and the integral gain are kept
    symbolic; the command filter's settings stay numbers (they do not reach V3_dot).
    """
    design = proof_chart(require_design(design))
    if law is not None:
        design = design.replace(law=law)
    beta = design.params.beta
    names = GAINS if beta > 0 else tuple(g for g in GAINS if g != "beta")
    gains: dict[str, object] = dict(symbolic_gains(names))
    if "integral_gain" in design.law.settings():
        gains["integral_gain"] = ca.SX.sym("integral_gain")
    cl = closed_loop(design, gains=gains)
    s = cl.symbols
    syms, in_names = s.inputs()
    beta_g = cl.gains["beta"]
    x2 = s.x[1]
    unit = ca.jacobian(cl.E2, s.x)[1]
    unit_rate = not ca.depends_on(unit, ca.vertcat(*[ca.vec(v) for v in syms])) and float(
        ca.evalf(unit)) == 1.0
    c = -ca.substitute(cl.E2 - x2, x2, 0)  # e2 = r - c
    outs = {"diff": cl.vdot3 - claimed(cl, beta_g),
            "diff_bound": cl.vdot3 - bound_claim(cl, beta_g),
            "coef_A": ca.jacobian(cl.vdot3, s.A_star).T,
            "c": c}
    if s.delta_applied is not None:
        outs["d_delta"] = ca.jacobian(cl.vdot3, s.delta_applied)
    free = [v for v in gains.values() if isinstance(v, ca.SX)]
    f = ca.Function("law_proof", [*syms, *free], list(outs.values()),
                    [*in_names, *[str(v) for v in free]], list(outs))
    e2 = real_symbol("e2")
    values: list[list[sp.Expr]] = []
    for i, name in enumerate(f.name_in()):
        values.append([real_symbol(f"{name}_{k}") for k in range(f.nnz_in(i))])
    x_index = f.name_in().index("x")
    c_sym = function_to_sympy(f, values)[list(outs).index("c")][0, 0]
    values[x_index][1] = e2 + c_sym  # read the yaw rate as e2 + c
    full = dict(zip(outs, function_to_sympy(f, values), strict=True))
    star = f.name_in().index("A_star")
    hat = f.name_in().index("A_hat")
    sliced_vals = [list(v) for v in values]
    sliced_vals[star] = list(values[hat])
    sliced = dict(zip(outs, function_to_sympy(f, sliced_vals), strict=True))
    left = sum(not vanishes(sp.sympify(cf), e2) for cf in full["coef_A"])
    closed_form = left == 0 and vanishes(sliced["diff"][0, 0], e2)
    bound = left == 0 and vanishes(sliced["diff_bound"][0, 0], e2)
    command = None
    if "d_delta" in sliced:
        command = vanishes(full["d_delta"][0, 0], e2)
    return LawProof(a_tilde_left=left, closed_form=closed_form, bound=bound,
                    command_free=command, unit_rate=unit_rate)


def _detail(design: Design, p: LawProof, beta_txt: str) -> str:
    law = design.law
    parts = [f"{p.a_tilde_left} A_tilde terms left",
             "V3_dot = -K1 e1^2 - K2 e2^2 + e2 alpha - delta_u_hat e2 r(e2) + "
             "theta_u_tilde^T Lambda_u |e2| " + ("holds exactly" if p.closed_form
                                                 else "does NOT hold"),
             "hence V3_dot <= -K1 e1^2 - K2 e2^2 + delta_u_hat beta |e2|/(|e2|+beta) "
             "under Assumption 4" + ("" if p.bound else " NOT shown")]
    if p.command_free is not None:
        parts.append("the applied command " + ("does not enter" if p.command_free else
                                               "ENTERS") + " V3_dot (saturation and rate "
                     "limits never drive the weights)")
    if not p.unit_rate:
        parts.append("de2/dr is not 1: the coordinates do not apply")
    holds = {"command-filtered": "what it does not give: the heading error is e1 + xi1, "
                                 "which tracks only while xi1 decays (limits inactive)",
             "integral": "the heading error E1 = e1 - k_I chi, chi_dot = -k_I chi + e1: a "
                         "stable filter of e1"}.get(law.name, "")
    return (f"{law.title} ({design_label(design)}), {beta_txt}: " + "; ".join(parts)
            + (f"; {holds}" if holds else ""))


def passed(p: LawProof) -> bool:
    """Whether every item held."""
    return (p.a_tilde_left == 0 and p.closed_form and p.bound and p.unit_rate
            and p.command_free is not False)


def law_structure_results(design: Design, quick: bool) -> list[CheckResult]:
    """Items 1-4 for the design's law, beta symbolic and beta = 0."""
    design = require_design(design)
    out = []
    for b in proof_betas(design):
        d = design.replace(beta=b)
        p = law_proof(d)
        beta_txt = "beta symbolic" if b > 0 else "beta = 0"
        out.append(CheckResult(
            name=f"V3_dot of the {design.law.name} law ({beta_txt})", passed=passed(p),
            figure=p.a_tilde_left, detail=_detail(d, p, beta_txt),
            source=source_of(law_structure_results), data=dataclasses.asdict(p)))
    return out


# ---- deliberately wrong structures, which the proof must reject ---------------------------

@dataclass(frozen=True)
class UncompensatedRudder(CommandFiltered):
    """Command filter whose xi2 ignores the command's limit (``B_bar (delta - delta0)``
    dropped): the saturation would drive the weights again."""

    def build(self, ctx: LawContext) -> LawSignals:
        sig = super().build(ctx)

        def rates(applied: ca.SX) -> ca.SX:
            r = sig.rates(applied)
            return ca.vertcat(r[0], r[1], r[2], -ctx.k2 * ctx.aux[3], r[4])

        return LawSignals(law=sig.law, rates=rates)


@dataclass(frozen=True)
class UncompensatedError(CommandFiltered):
    """Command filter whose V3 and adaptation use the raw ``z2`` instead of ``v2``."""

    def build(self, ctx: LawContext) -> LawSignals:
        sig = super().build(ctx)
        law = dataclasses.replace(sig.law, e2=sig.law.E2)
        return LawSignals(law=law, rates=sig.rates)


@dataclass(frozen=True)
class FlippedIntegral(IntegralLaw):
    """Integral law whose command has ``-s_dot`` for ``+s_dot``."""

    def build(self, ctx: LawContext) -> LawSignals:
        sig = super().build(ctx)
        law = sig.law
        # delta = (... + s_dot ...) / B: flip by subtracting twice the s_dot part
        e1, E2 = law.e1, law.E2
        unsat = law.delta_unsat
        s_dot = (unsat * ctx.B_bar + ctx.F_bar + ctx.omega_hat + law.robust
                 + ctx.k2 * E2 + e1)
        bad = unsat - 2 * s_dot / ctx.B_bar
        wrong = ControlLaw(E1=law.E1, E1_dot=law.E1_dot, s=law.s, E2=E2,
                           Lambda_u=law.Lambda_u, delta_u_hat=law.delta_u_hat,
                           robust=law.robust, delta_unsat=bad, delta=bad, e1=e1, e2=E2)
        return LawSignals(law=wrong, rates=sig.rates, windup=sig.windup)


def wrong_laws(design: Design) -> dict[str, Law]:
    """The wrong structures of the design's law kind (none for another law)."""
    if design.law.name == "command-filtered":
        s = design.law.settings()
        return {"xi2 without the command difference": UncompensatedRudder(**s),
                "adaptation by the uncompensated z2": UncompensatedError(**s)}
    if design.law.name == "integral":
        return {"s_dot with the wrong sign": FlippedIntegral(**design.law.settings())}
    return {}


def law_rejection_results(design: Design, quick: bool) -> list[CheckResult]:
    """The proof rejects each deliberately wrong structure of the design's law kind."""
    design = require_design(design).replace(beta=proof_betas(design)[0])
    rejected = []
    for name, law in wrong_laws(design).items():
        rejected.append((name, not passed(law_proof(design, law=law))))
    n_ok = sum(ok for _, ok in rejected)
    return [CheckResult(
        name=f"{design.law.name} law proof rejects wrong structures",
        passed=bool(rejected) and n_ok == len(rejected), figure=n_ok,
        detail=f"{n_ok}/{len(rejected)} rejected: " + "; ".join(
            f"{n}: {'rejected' if ok else 'NOT rejected'}" for n, ok in rejected),
        source=source_of(law_rejection_results), data={n: ok for n, ok in rejected})]


__all__ = ["FlippedIntegral", "LawProof", "UncompensatedError", "UncompensatedRudder",
           "bound_claim", "claimed", "law_proof", "law_rejection_results",
           "law_structure_results", "passed", "wrong_laws"]
