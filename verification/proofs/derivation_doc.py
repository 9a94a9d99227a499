"""The derivation of issue 3 as data, text, JSON and the generated docs/derivation.md.

Everything shown is computed: dOmega_hat/dA_hat by CasADi AD, V3_dot by AD along the closed
loop, the adaptation laws solved from V3 (:mod:`srwnn.symbolic.law_derivation`), all
translated exactly into sympy (:mod:`srwnn.verification.proofs.sympy_bridge`). Output is
deterministic, so ``docs/derivation.md`` can be regenerated and compared byte for byte::

    srwnn derive --latex > docs/derivation.md
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import sympy as sp

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.law_derivation import derive_adaptation_laws
from srwnn.symbolic.laws.closed_loop import closed_loop
from srwnn.symbolic.laws.error_dynamics import symbolic_gains
from srwnn.symbolic.laws.law import DELTA_PREV
from srwnn.symbolic.laws.signals import aux_names, measured_names
from srwnn.symbolic.laws.structures import DEFAULT_LAW
from srwnn.symbolic.networks.approximator import srwnn_parameter_layout
from srwnn.verification.certificates.region import DEFAULT_BOX, certify_region
from srwnn.verification.proofs.designs import is_paper_srwnn
from srwnn.verification.proofs.sympy_bridge import sx_to_sympy
from srwnn.verification.proofs.sympy_loop import normalise, sympy_closed_loop, vanishes
from srwnn.verification.proofs.theorem1 import theorem1_verdict

#: Default path of the generated document, relative to the repository root.
DOC_PATH = Path("docs") / "derivation.md"


@dataclass(frozen=True)
class Derivation:
    """The derived objects of one design, in sympy.

    Attributes
    ----------
    design : Design
        The design derived, as given (its beta decides which case of Theorem 1 applies).
    weight_names : list of str
        Names of the entries of A (eq. 9 order).
    gradient : list of sympy.Expr
        dOmega_hat/dA_hat in the plant coordinates ``psi, r``.
    vdot3 : sympy.Expr
        V3_dot along the closed loop, expanded, in error coordinates.
    coef_A_tilde : list of sympy.Expr
        The coefficient of each A_tilde entry in V3_dot (all 0 when the design is right).
    A_hat_dot, theta_u_hat_dot : list of sympy.Expr
        The laws solved from V3 alone, in error coordinates.
    law_is_lambda1_E2_gradient : bool
        Whether each derived ``A_hat_dot`` entry equals ``lambda1 E2 dOmega_hat/dA_hat`` (the
        law's error ``e2`` for E2 when the law is not eq. 24).
    residual : sympy.Expr
        Worst-case V3_dot with the derived laws inserted (nan if its A* coefficients
        did not vanish, which would make the slice A* = A_hat unrepresentative).
    symbols : dict
        Each symbol's name and meaning.
    """

    design: Design
    weight_names: list[str]
    gradient: list[sp.Expr]
    vdot3: sp.Expr
    coef_A_tilde: list[sp.Expr]
    A_hat_dot: list[sp.Expr]
    theta_u_hat_dot: list[sp.Expr]
    law_is_lambda1_E2_gradient: bool
    residual: sp.Expr
    symbols: dict[str, str]


def _is_paper_design(design: Design) -> bool:
    """The SRWNN on the REMUS yaw plant: described in the paper's words."""
    return is_paper_srwnn(design) and design.plant.kind == "remus-yaw"


def _srwnn_parts(design: Design, nw: str = "N_w = {}") -> str:
    """``N_w = 1, truncated gradient, linear plant split`` of the paper's design."""
    n = srwnn_parameter_layout(design.approximator).n_wavelets
    return (f"{nw.format(n)}, {design.approximator.gradient} gradient, "
            f"{design.plant.options['split']} plant split")


def _heading(design: Design) -> str:
    """The first line of :func:`derivation_text` (the law named when it is not eq. 24)."""
    law = ("" if design.law.name == DEFAULT_LAW else
           f"; law: {design.law.title}, V3 written in its errors e1, e2")
    if _is_paper_design(design):
        return f"SRWNN backstepping design: {_srwnn_parts(design)}{law}"
    return f"Backstepping design with {design.approximator.name} on {design.plant.name}{law}"


def _state_meanings(design: Design) -> dict[str, str]:
    """What the controller's own states (``aux_k``) and the measured extras stand for."""
    out = {}
    for k, name in enumerate(aux_names(design)):
        what = ("the previous rudder command the input map reads" if name == DELTA_PREV
                else f"state {name} of the {design.law.title}")
        out[f"aux_{k}"] = f"{what} (aux[{k}], a controller state)"
    for name in measured_names(design):
        out[name] = f"measured {name}, a plant state the network's input map reads"
    return out


def _weight_and_memory_names(design: Design) -> tuple[list[str], list[tuple[str, str]]]:
    """Names of A's entries and of the memory entries with meanings (SRWNN: eqs. 7, 9)."""
    if is_paper_srwnn(design):
        layout = srwnn_parameter_layout(design.approximator)
        mems = []
        for q in range(layout.n_pairs):
            j, k = divmod(q, layout.n_inputs)
            mems.append((f"phi_{j + 1}{k + 1}_prev",
                         f"memory phi_{j + 1}{k + 1}(n-1) of the self-feedback (eq. 7)"))
        return layout.names(), mems
    net = design.approximator
    return ([f"a_{k + 1}" for k in range(net.n_A)],
            [(f"mem_{q + 1}_prev", f"network memory entry {q + 1}") for q in range(net.n_mem)])


def _rename(design: Design) -> dict[str, tuple[str, str]]:
    """Readable symbol names for the weights, memory and bound parameters, with meanings."""
    names, mems = _weight_and_memory_names(design)
    what = "SRWNN weight" if is_paper_srwnn(design) else "network weight"
    mapping: dict[str, tuple[str, str]] = {}
    for k, n in enumerate(names):
        mapping[f"A_hat_{k}"] = (f"{n}", f"estimate of the {what} {n} (A_hat, eq. 9)")
        mapping[f"A_star_{k}"] = (f"{n}_star", f"optimal weight {n} (A*, eq. 21)")
    for q, (n, meaning) in enumerate(mems):
        mapping[f"mem_{q}"] = (n, meaning)
    for i in range(3):
        mapping[f"theta_u_hat_{i}"] = (f"theta_u{i + 1}_hat",
                                       f"estimate of theta_u entry {i + 1} (eq. 23)")
        mapping[f"theta_u_star_{i}"] = (f"theta_u{i + 1}_star",
                                        f"unknown bound weight theta_u* entry {i + 1} (eq. 23)")
    return mapping


BASE_MEANINGS = {
    "E1": "tracking error psi - psi_d (eq. 12)",
    "E2": "virtual-control error r - s = r + K1 E1 - psi_d_dot (eq. 14)",
    "psi": "heading x1 = E1 + psi_d (rad)",
    "r": "yaw rate x2 = E2 - K1 E1 + psi_d_dot (rad/s)",
    "psi_d": "reference heading",
    "psi_d_dot": "reference yaw rate",
    "psi_d_ddot": "reference yaw acceleration",
    "alpha": "reconstruction error plus higher-order terms of eq. (22)",
    "k1": "backstepping gain K1 (eq. 14)",
    "k2": "backstepping gain K2 (eq. 24)",
    "lambda1": "weight adaptation gain (eq. 25)",
    "lambda2": "bound adaptation gain (eq. 26)",
    "beta": "boundary-layer width (eq. 24)",
}


def derive(design: Design) -> Derivation:
    """Derive gradient, V3_dot, laws and residual for the design with every gain symbolic."""
    design = require_design(design)
    # beta is a symbol here, so its value never enters; a nonzero one only keeps the
    # quotient form of the robust term. The Derivation reports the design as given (its
    # beta decides which case of Theorem 1 applies).
    quotient = design.replace(beta=1.0) if design.params.beta == 0 else design
    names, mems = _weight_and_memory_names(design)
    gains = symbolic_gains()
    d = derive_adaptation_laws(quotient, gains=gains)
    cl = d.closed
    s = sympy_closed_loop(
        quotient, closed=cl,
        # the laws never depend on A* (derive_adaptation_laws checks it); the residual is
        # taken on the slice A* = A_hat after its A* coefficients are proved to vanish
        extra={"law_A": d.A_hat_dot, "law_theta": d.theta_u_hat_dot, "residual": d.residual,
               "coef_residual": ca.jacobian(d.residual, cl.symbols.A_star).T},
        extra_inputs={"rate_A": d.rate_A, "rate_theta": d.rate_theta},
    )
    # V3_dot of the closed loop with the product's laws (eqs. 25-26), not the free rates
    real = sympy_closed_loop(quotient, closed=closed_loop(quotient, gains=gains))
    mapping = _rename(design)
    sub = {}
    symbols = {**BASE_MEANINGS, **_state_meanings(design)}
    for vals in real.sym.values():
        if isinstance(vals, list):
            for v in vals:
                if v.name in mapping:
                    new, meaning = mapping[v.name]
                    sub[v] = sp.Symbol(new, real=True)
                    symbols[new] = meaning
    for v in real.sym.get("dmem_dA", []) or []:
        symbols[v.name] = "memory sensitivity d(mem)/dA (recurrent gradient)"
    E2 = s.sym["E2"]

    def clean(e: sp.Expr) -> sp.Expr:
        return sp.expand(normalise(sp.sympify(e))).xreplace(sub)

    # gradient in plant coordinates
    psi, r = sp.Symbol("psi", real=True), sp.Symbol("r", real=True)
    sx_in = [cl.symbols.x, cl.symbols.A_hat, cl.symbols.mem]
    values = [[psi, r, *real.sym.get("extras", [])],
              [sp.Symbol(mapping[f"A_hat_{k}"][0], real=True) for k in range(len(names))],
              [sp.Symbol(mapping[f"mem_{q}"][0], real=True) for q in range(len(mems))]]
    if cl.symbols.dmem_dA is not None:
        sx_in.append(cl.symbols.dmem_dA)
        values.append(list(real.sym["dmem_dA"]))
    if cl.symbols.aux is not None:  # a network fed the kept rudder command
        sx_in.append(cl.symbols.aux)
        values.append(list(real.sym["aux"]))
    [grad] = sx_to_sympy([cl.domega_dA], sx_in, values)
    law_A = list(s.expr["law_A"])
    residual_free_of_A_star = all(vanishes(c, E2) for c in s.expr["coef_residual"])
    # eq. (25) with the error V3 is written in: E2 for eq. (24), the law's e2 for another
    e2 = E2 if design.law.name == DEFAULT_LAW else s.expr["E2"]
    ratio_ok = all(
        vanishes(la - s.sym["lambda1"] * e2 * g, E2)
        for la, g in zip(law_A, s.expr["domega_dA"], strict=True)
    )
    return Derivation(
        design=design, weight_names=names, gradient=list(grad),
        vdot3=clean(real.expr["vdot3"]),
        coef_A_tilde=[clean(c) for c in real.expr["coef_A_tilde"]],
        A_hat_dot=[e.xreplace(sub) for e in law_A],
        theta_u_hat_dot=[clean(e) for e in s.expr["law_theta"]],
        law_is_lambda1_E2_gradient=ratio_ok,
        residual=clean(s.expr["residual"]) if residual_free_of_A_star else sp.nan,
        symbols=symbols,
    )


def derivation_json(d: Derivation) -> dict[str, object]:
    """The ``srwnn derive --json`` object: expressions as sympy ``srepr`` strings."""
    verdict = theorem1_verdict(d.design)
    return {
        "vdot3": sp.srepr(d.vdot3),
        "residual": sp.srepr(d.residual),
        "adaptation_laws": {
            "A_hat_dot": sp.srepr(sp.ImmutableMatrix(d.A_hat_dot)),
            "theta_u_hat_dot": sp.srepr(sp.ImmutableMatrix(d.theta_u_hat_dot)),
        },
        "theorem1": {k: verdict[k] for k in ("beta_zero", "beta_positive", "bound", "proved",
                                             "applies")},
        "symbols": dict(sorted(d.symbols.items())),
        **({} if d.design.law.name == DEFAULT_LAW else {"law": d.design.law.describe()}),
    }


def derivation_text(d: Derivation) -> str:
    """Plain-text report of the derivation (what ``srwnn derive`` prints)."""
    head = _heading(d.design)
    e2 = "E2" if d.design.law.name == DEFAULT_LAW else "e2 (the law's error)"
    lines = [f"{head}; K1, K2, lambda1, lambda2, beta kept symbolic", ""]
    lines.append("dOmega_hat/dA_hat (CasADi AD, eq. 9 order), in psi, r:")
    lines += [f"  d/d{n} = {sp.sstr(g)}" for n, g in zip(d.weight_names, d.gradient,
                                                       strict=True)]
    n_zero = sum(c == 0 for c in d.coef_A_tilde)
    lines += ["", f"A_tilde coefficients of V3_dot: {n_zero}/{len(d.coef_A_tilde)} "
              "identically 0", "",
              "V3_dot (AD along the closed loop, error coordinates):", f"  {sp.sstr(d.vdot3)}",
              "", "Adaptation laws solved from V3 alone:",
              f"  A_hat_dot = lambda1 {e2} dOmega_hat/dA_hat  (entrywise: "
              f"{'equal' if d.law_is_lambda1_E2_gradient else 'NOT equal'}, sympy)"]
    lines += [f"  theta_u{i + 1}_hat_dot = {sp.sstr(e)}"
              for i, e in enumerate(d.theta_u_hat_dot)]
    lines += ["", "Residual (worst-case V3_dot with the derived laws):",
              f"  {sp.sstr(d.residual)}"]
    verdict = theorem1_verdict(d.design)
    lines += ["", "Theorem 1:", f"  beta = 0: {verdict['beta_zero']}",
              f"  beta > 0: {verdict['beta_positive']}", f"  proved: {verdict['proved']}",
              f"  verdict: {verdict['applies']}"]
    return "\n".join(lines) + "\n"


def _latex_name(name: str) -> str | None:
    """LaTeX for the derivation's symbol names (None: sympy's default)."""
    fixed = {"k1": "K_1", "k2": "K_2", "E1": "E_1", "E2": "E_2", "psi_d": "\\psi_d",
             "psi_d_dot": "\\dot\\psi_d", "psi_d_ddot": "\\ddot\\psi_d",
             "lambda1": "\\lambda_1", "lambda2": "\\lambda_2"}
    if name in fixed:
        return fixed[name]
    if name.startswith("theta_u") and name.endswith(("_hat", "_star")):
        i = name[len("theta_u"):].split("_")[0]
        return f"\\hat\\theta_{{u,{i}}}" if name.endswith("_hat") else f"\\theta^*_{{u,{i}}}"
    if name.startswith("phi_") and name.endswith("_prev"):
        return f"\\phi_{{{name[4:-5]}}}(n-1)"
    return None


def _tex(e: sp.Expr) -> str:
    names = {s: _latex_name(s.name) for s in e.free_symbols}
    return sp.latex(e, symbol_names={s: n for s, n in names.items() if n is not None})


def derivation_markdown(design: Design) -> str:
    """Generate docs/derivation.md (LaTeX math) for the design."""
    d = derive(design)
    design = d.design
    verdict = theorem1_verdict(design)
    cert = certify_region(design, DEFAULT_BOX)
    zero = certify_region(design.replace(beta=0.0), DEFAULT_BOX, target="theorem1")
    srwnn = is_paper_srwnn(design)
    net = "SRWNN" if srwnn else design.approximator.name
    out = [
        f"# Derivation of the {net} adaptive backstepping design",
        "",
        "<!-- Generated by srwnn.verification.proofs.derivation_doc.derivation_markdown; do not "
        "edit. Regenerate with `srwnn derive --latex > docs/derivation.md`. -->",
        "",
        (f"Design: {_srwnn_parts(design, '$N_w = {}$')}." if _is_paper_design(design)
         else f"Design: {net} on {design.plant.name}.")
        + " The gains $K_1, K_2, \\lambda_1, \\lambda_2, \\beta$ are kept as symbols, so "
        "every identity below holds for all their values. Every expression is computed: "
        "CasADi differentiates the definitions and the graph is translated into sympy "
        "instruction by instruction.",
        "",
        f"## 1. Gradient of the {net} output" + (" (eqs. 6-9)" if srwnn else ""),
        "",
        "$\\partial\\hat\\Omega/\\partial\\hat A$ by CasADi AD, in the plant coordinates "
        "$\\psi, r$ (memory $\\phi_{jk}(n-1)$ held):",
        "",
    ]
    for n, g in zip(d.weight_names, d.gradient, strict=True):
        out += [f"- $\\partial\\hat\\Omega/\\partial {sp.latex(sp.Symbol(n))} = {_tex(g)}$"]
    out += [
        "",
        "## 2. V3_dot along the closed loop (eqs. 11, 22, 24-27)",
        "",
        "Error coordinates: $\\psi = E_1 + \\psi_d$, $r = E_2 - K_1 E_1 + \\dot\\psi_d$; "
        "$\\Omega$ replaced by its error model (22) with $\\alpha$ free; the law (24) "
        "unsaturated; $V_3 = \\tfrac12 E_1^2 + \\tfrac12 E_2^2 + \\tilde A^T\\tilde A/"
        "(2\\lambda_1) + \\tilde\\theta_u^T\\tilde\\theta_u/(2\\lambda_2)$.",
        "",
        f"Coefficients of $\\tilde A$ in $\\dot V_3$: "
        f"{sum(c == 0 for c in d.coef_A_tilde)} of {len(d.coef_A_tilde)} identically zero.",
        "",
        "$$\\dot V_3 = " + _tex(d.vdot3) + "$$",
        "",
        "## 3. Adaptation laws solved from V3 alone",
        "",
        "With $\\dot{\\hat A}$ and $\\dot{\\hat\\theta}_u$ unknown, the worst case of "
        "$|\\alpha| \\le \\delta_u = \\theta_u^{*T}\\Lambda_u$ (eq. 23) is applied and the "
        "coefficients of $\\tilde A$ and $\\tilde\\theta_u$ are set to zero:",
        "",
        "- $\\dot{\\hat A} = \\lambda_1 E_2\\, \\partial\\hat\\Omega/\\partial\\hat A$ entrywise "
        f"({'proved equal' if d.law_is_lambda1_E2_gradient else 'NOT equal'}): eq. (25).",
    ]
    for i, e in enumerate(d.theta_u_hat_dot):
        out.append(f"- $\\dot{{\\hat\\theta}}_{{u,{i + 1}}} = {_tex(e)}$")
    out += [
        "",
        "These are eq. (26) with $\\Lambda_u = [1, |\\psi|, |r|]^T$.",
        "",
        "## 4. Residual and what Theorem 1 gives",
        "",
        "Worst-case $\\dot V_3$ with the derived laws:",
        "",
        "$$" + _tex(d.residual) + "$$",
        "",
        f"- Bound: ${verdict['bound']}$",
        f"- $\\beta = 0$: {verdict['beta_zero']}",
        f"- $\\beta > 0$: {verdict['beta_positive']}",
        f"- This design: {verdict['applies']}",
        "",
        "## 5. Region certificate (arb interval branch-and-bound)",
        "",
        f"Box $E_1 \\in [{DEFAULT_BOX[0][0]:g}, {DEFAULT_BOX[0][1]:g}]$, $E_2 \\in "
        f"[{DEFAULT_BOX[1][0]:g}, {DEFAULT_BOX[1][1]:g}]$, $\\hat\\delta_u \\in "
        f"[{DEFAULT_BOX[2][0]:g}, {DEFAULT_BOX[2][1]:g}]$.",
        "",
        f"- {cert.summary()}.",
        f"- {zero.summary()}.",
        "",
    ]
    return "\n".join(out)


def write_derivation_doc(design: Design, path: str | Path = DOC_PATH, *,
                         overwrite: bool = False) -> Path:
    """Write :func:`derivation_markdown` to ``path``.

    Raises
    ------
    FileExistsError
        If ``path`` exists and ``overwrite`` is false.
    """
    path = Path(path)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path} exists; pass overwrite=True to replace it")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(derivation_markdown(design), encoding="utf-8")
    return path


__all__ = ["DOC_PATH", "Derivation", "derivation_json", "derivation_markdown",
           "derivation_text", "derive", "write_derivation_doc"]
