"""Design options shared by the subcommands that run a design (simulate, codegen)."""

from __future__ import annotations

import argparse
import math

from srwnn.symbolic.params import (
    GRADIENT_MODES,
    MODIFICATIONS,
    PLANT_SPLITS,
    ControllerParams,
)

#: (option, field, type, help) of the numeric design options.
_NUMERIC = (
    ("--k1", "k1", "backstepping gain K1 of eq. (14) (default 0.5)"),
    ("--k2", "k2", "backstepping gain K2 of eq. (24) (default 0.3)"),
    ("--lambda1", "lambda1", "SRWNN adaptation gain of eq. (25) (default 0.001)"),
    ("--lambda2", "lambda2", "error-bound adaptation gain of eq. (26) (default 0.01)"),
    ("--beta", "beta", "boundary-layer width of eq. (24), 0 for sign(E2) (default 0.7)"),
    ("--period", "T", "sampling period T in s (default 0.1)"),
    # robust modifications (issue 9; symbolic/modification.py)
    ("--sigma1", "sigma1", "leakage of A_hat in the sigma/e modification (default 0.1)"),
    ("--sigma2", "sigma2", "leakage of theta_u_hat in the sigma/e modification (default 5)"),
    ("--weight-bound", "weight_bound", "projection radius M_A on A_hat, d_jk kept in "
     "[0.05, M_A] (default 3)"),
    ("--theta-u-max", "theta_u_max", "projection box |theta_u_hat_i| <= X (default 2)"),
    ("--deadzone", "deadzone", "dead-zone width e0 on |E2| in rad/s (default 0.01)"),
)


def rudder_limit(text: str) -> float:
    """Parse ``--delta-max``: radians (``0.5``), degrees (``0.5deg``) or ``inf``."""
    raw = text.strip().lower()
    try:
        if raw in ("inf", "none"):
            return math.inf
        if raw.endswith("deg"):
            return math.radians(float(raw[:-3]))
        return float(raw.removesuffix("rad"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"delta_max must be a number of rad, NUMBERdeg or inf, got {text!r}"
        ) from None


def add_design_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the design options; any left out keeps its Section IV / Table 1 default."""
    g = parser.add_argument_group("design (defaults: Section IV and Table 1)")
    g.add_argument("--wavelets", type=int, default=None, metavar="N",
                   help="number of SRWNN wavelets N_w (default 1)")
    g.add_argument("--gradient", choices=GRADIENT_MODES, default=None,
                   help="dOmega_hat/dA_hat: the paper's truncated one or the recurrent one")
    for opt, field, text in _NUMERIC:
        g.add_argument(opt, dest=field, type=float, default=None, metavar="X", help=text)
    g.add_argument("--delta-max", type=rudder_limit, default=None, metavar="LIMIT",
                   help="rudder limit: 0.5 (rad, default), 0.5deg (the paper's printed unit) "
                   "or inf")
    g.add_argument("--plant-split", choices=PLANT_SPLITS, default=None,
                   help="what the controller knows of the plant (default linear; "
                   "docs/paper-notes.md section 1)")
    g.add_argument("--modification", choices=MODIFICATIONS, default=None,
                   help="robust term added to the adaptation laws: none (the paper's, "
                   "default), sigma, e, projection, deadzone (docs/robust-modifications.md)")


def params_from_args(args: argparse.Namespace) -> ControllerParams:
    """The validated :class:`ControllerParams` the design options describe."""
    fields = {"n_wavelets": args.wavelets, "gradient": args.gradient,
              "delta_max": args.delta_max, "plant_split": args.plant_split,
              "modification": getattr(args, "modification", None)}
    fields.update({field: getattr(args, field) for _, field, _ in _NUMERIC})
    return ControllerParams(**{k: v for k, v in fields.items() if v is not None})
