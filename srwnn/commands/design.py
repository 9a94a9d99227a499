"""`srwnn design`: print the design the options and ``--design FILE`` resolve to."""

from __future__ import annotations

import argparse
import sys

from srwnn.options import add_design_arguments, design_from_args

HELP = "print the resolved design (params, plant, network, disturbance, Lyapunov candidate)"
DESCRIPTION = """\
Resolve the design exactly as simulate, codegen and reproduce do and print it: the paper's
design, then a --design FILE, then the command-line options, each overriding the one before.

A --design FILE is TOML; every key is optional:

  design = "mymod:my_design"     a Design, or a zero-argument callable returning one
  plant = "mymod:plant"          a PlantModel (or a zero-argument callable returning one)
  approximator = "mymod:net"     an Approximator (or a zero-argument callable)
  disturbance = "mymod:d"        a callable (t, x) -> d (yaw acceleration); false for none
  lyapunov = "mymod:v"           the Lyapunov candidate (V3 of eq. 27 by default)
  name = "my design"
  [params]                       ControllerParams fields: k1, k2, lambda1, lambda2, beta, T,
  k1 = 1.0                       delta_max (rad, or "25deg", or inf), n_wavelets, gradient,
  delta_max = "25deg"            plant_split

Modules named by module:attribute are imported with the TOML file's folder on sys.path.
An unreadable or malformed file, an unknown key, a missing module or attribute, or an object
of the wrong type exits 2 with one line naming the key.

examples:
  srwnn design --show
  srwnn design --show --json --k1 2 --wavelets 4
  srwnn design --show --design examples/nomoto.toml
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--show", action="store_true", help="print the resolved design")
    parser.add_argument("--json", action="store_true",
                        help="print it as one (strict) JSON object")
    add_design_arguments(parser)


def _lines(obj: object, indent: int = 0) -> list[str]:
    pad = "  " * indent
    out: list[str] = []
    for key, value in obj.items():  # type: ignore[union-attr]
        if isinstance(value, dict):
            out.append(f"{pad}{key}:")
            out.extend(_lines(value, indent + 1))
        else:
            out.append(f"{pad}{key}: {value}")
    return out


def run(args: argparse.Namespace) -> int:
    """Print the resolved design."""
    from srwnn.cli import CLIError
    from srwnn.numeric.files import json_text

    if not args.show:
        raise CLIError("nothing to do: pass --show (see srwnn design --help)")
    description = design_from_args(args).describe()
    if args.json:
        sys.stdout.write(json_text(description))
    else:
        print("\n".join(_lines(description)))
    return 0
