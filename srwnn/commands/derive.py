"""`srwnn derive`: derive dOmega_hat/dA_hat, V3_dot and the adaptation laws."""

from __future__ import annotations

import argparse
import sys

from srwnn.numeric.files import json_text
from srwnn.options import add_design_arguments, design_from_args
from srwnn.symbolic.laws.structures import DEFAULT_LAW

HELP = "derive dOmega_hat/dA_hat, V3_dot and the adaptation laws"
DESCRIPTION = """\
Derive, for the design (the paper's SRWNN adaptive backstepping design by default), the
network gradient dOmega_hat/dA_hat (CasADi AD; eqs. 6-9 for the SRWNN), V3_dot along the
continuous closed loop (AD of eq. 27 with the law (24) and the error model (22)), the
adaptation laws solved from V3 alone (for the SRWNN they come out as eqs. 25-26) and the
residual, the worst-case V3_dot with those laws. The gains K1, K2,
lambda1, lambda2 and beta stay symbolic; expressions are exact sympy translations of the
CasADi graphs, in the error coordinates psi = E1 + psi_d, r = E2 - K1 E1 + psi_d_dot.

examples:
  srwnn derive                     readable report for Table 1 (N_w = 1)
  srwnn derive --wavelets 2 --json one JSON object
  srwnn derive --latex > docs/derivation.md   regenerate the derivation document
  srwnn derive --modification sigma   also the proved ultimate bound V3_dot <= -c V3 + b
  srwnn derive --design examples/nomoto.toml   the laws of your own network

JSON keys:
  design           {"fingerprint", "name"}: the design (as `srwnn design --show --json`)
  vdot3            V3_dot (sympy srepr string)
  residual         worst-case V3_dot with the derived laws (srepr)
  adaptation_laws  {"A_hat_dot", "theta_u_hat_dot"}: the derived laws (srepr of matrices)
  theorem1         {"beta_zero", "beta_positive", "bound", "proved", "applies"}: what is
                   proved, and what of it applies to this design
  symbols          each symbol's name and meaning
  law              a law structure other than eq. (24) (--law): its name and settings; V3
                   is then written in its errors e1, e2 (--latex and --bounds refused)
  ultimate_bound   with --modification on eq. (24): {"c", "b", "E1_max", "E2_max",
                   "weight_error_max", "proved", "conditions", "assumptions", ...}
                   (verification/proofs/ultimate_bound.py)
Parse an expression back with sympy.sympify(obj["vdot3"]).
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--bounds", default=None, metavar="M,THETA,P0,P1",
                        help="with --modification: ||A*|| <= M, ||theta*|| <= THETA, "
                        "|psi_d| <= P0, |psi_d_dot| <= P1 (default 2,1,3,1.3)")
    out = parser.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="print one JSON object")
    out.add_argument("--latex", action="store_true",
                     help="print the Markdown/LaTeX document (docs/derivation.md)")
    add_design_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Derive and print; return 0."""
    design = design_from_args(args)
    return REPORTS[design.law.kind](design, args)


def strict_feedback_report(design: object, args: argparse.Namespace) -> int:
    """An order-n design: its laws solved from V_n, and the V_n identity and bound proved on
    it (verification/proofs/strict_feedback.py; docs/strict-feedback.md)."""
    from srwnn.verification.proofs.strict_feedback import sf_derivation  # sympy: the run only

    if args.latex or args.bounds is not None:
        raise ValueError("--latex/--bounds: the derivation document and the ultimate bounds "
                         "are the heading law's; a strict-feedback design prints its V_n "
                         "proofs (--json for one object)")
    out = {"design": design.identity(), **sf_derivation(design)}
    if args.json:
        sys.stdout.write(json_text(out))  # strict: a non-finite figure is null
    else:
        print(f"design {design.name} ({design.fingerprint()[:12]})")
        for line in out["text"]:
            print(line)
    return 0


def heading_report(design: object, args: argparse.Namespace) -> int:
    """The paper's law: the derivation of V3 and its laws."""
    from srwnn.verification.proofs import ultimate_bound as ub  # sympy: loaded by the run only
    from srwnn.verification.proofs.derivation_doc import (
        derivation_json,
        derivation_markdown,
        derivation_text,
        derive,
    )

    eq24 = design.law.name == DEFAULT_LAW
    if not eq24 and (args.latex or args.bounds is not None):
        raise ValueError(f"--latex/--bounds: the derivation document (with its region "
                         f"certificates) and the ultimate bound are eq. (24)'s; this design "
                         f"runs the {design.law.title} (--json, or srwnn verify for its own "
                         "proof)")
    bound = None
    if design.modification.name != "none" and eq24:  # issue 9: the modified loop's bound
        bound = ub.ultimate_bound(design, ub.parse_bounds(args.bounds, "--bounds"))
    elif args.bounds is not None:
        raise ValueError("--bounds: applies to the ultimate bound of a robust modification; "
                         "pass --modification (sigma, e, projection, deadzone) too")
    # the derivation shows the laws solved from V3; the modification is the stated term added
    # to them, whose bound is printed after it
    solved = design.replace(modification="none")
    if args.latex:
        print(derivation_markdown(solved) + (ub.ultimate_bound_markdown(bound) if bound else ""),
              end="")
        return 0
    d = derive(solved)
    if args.json:
        out = {"design": design.identity(), **derivation_json(d)}
        if bound:
            out["ultimate_bound"] = ub.ultimate_bound_json(bound)
        sys.stdout.write(json_text(out))  # strict: a non-finite figure is null
    else:
        print(f"design {design.name} ({design.fingerprint()[:12]})")
        print(derivation_text(d) + (ub.ultimate_bound_text(bound) if bound else ""), end="")
        if not eq24 and design.modification.name != "none":
            print(f"\nUltimate bound: not derived (the argument of issue 9 is eq. (24)'s; "
                  f"the {design.modification.title}'s stated terms on this law are checked "
                  "by srwnn verify)")
    return 0


#: The report of each law, by the design's law's name.
REPORTS = {"heading": heading_report, "strict-feedback": strict_feedback_report}
