"""`srwnn design`: print the design the options and ``--design FILE`` resolve to."""

from __future__ import annotations

import argparse
import sys

from srwnn.cli_errors import CLIError
from srwnn.numeric.files import json_text
from srwnn.options import add_design_arguments, design_from_args

HELP = "print the resolved design (params, plant, network, modification, fingerprint)"
DESCRIPTION = """\
Resolve the design exactly as every other subcommand does and print it with its fingerprint
(the "design" object every JSON output of srwnn carries): the paper's design, then a
--design FILE, then the command-line options, each overriding the one before.

A --design FILE is TOML; every key is optional. A string names a Python object
(module:attribute), a table a part srwnn ships:

  name = "my design"             a label for reports
  design = "mymod:my_design"     a Design, or a function of no arguments annotated -> Design
  plant = "mymod:plant"          a PlantModel (or a function annotated -> PlantModel), or:
  [plant]                        a plant of the library
  name = "sway-yaw"                remus-yaw, sway-yaw, 6dof
  split = "exact"                  remus-yaw only: linear, exact, zero
  actuator_rate = 0.5              6dof only: the rudder actuator's rate limit, rad/s
  approximator = "mymod:net"     an Approximator or casadi.Function (or -> Approximator), or:
  [approximator]                 the SRWNN
  wavelets = 2                     N_w
  gradient = "truncated"           or recurrent
  inputs = "v-r"                   its input map: psi-r, wpsi-r, e1-e2, e1-r, r-delta_prev
                                   (the previous command, a controller state), v-r (the
                                   sway velocity, a measured plant state)
  start = "zero-output"            its initial weights: paper or zero-output
  [nominal]                      what the law is told: Nomoto's model (`srwnn identify`)
  model = "nomoto"                 K, T (and n2, n3, bias) as identify writes them
  [law]                          a heading law structure of the registry
  name = "command-filtered"        backstepping (eq. 24, default), command-filtered,
                                   integral; a strict-feedback design is a `design = ...`
  filter_omega = 4.0               its settings ("inf" for a limit switched off)
  [modification]                 a robust modification of the registry
  name = "sigma"                   none, sigma, e, projection, deadzone
  sigma1 = 0.2                     its settings
  disturbance = "mymod:d"        a function (t, x) -> d (yaw acceleration); false for none
  lyapunov = "mymod:v"           the Lyapunov candidate (V3 of eq. 27 by default)
  [params]                       ControllerParams fields only: k1, k2, lambda1, lambda2,
  k1 = 1.0                       beta, T, delta_max (rad, "25deg" or "inf")
  [tune]                         what `srwnn tune` records (ignored when loading)

A design file is trusted code: the modules it names are imported, with the file's folder on
sys.path, and run. Only the documented types are accepted, and a function is called only if
it takes no arguments and its return annotation names the key's type (a builtin, a class or
an unannotated function is refused uncalled). The file must be a regular file of at most
1 MiB. A malformed file, an unknown key, a missing module or attribute, a value out of range
or an object of the wrong type exits 2 with one line naming the key; user code that raises
(or calls sys.exit) while srwnn imports, calls or builds it exits 1 with one line.

examples:
  srwnn design --show
  srwnn design --show --json --k1 2 --wavelets 4
  srwnn design --show --design examples/nomoto.toml       the design of your_own_design.py
  srwnn design --show --design examples/sway_yaw.toml --modification sigma

--json prints {"design": {"fingerprint", "name"}, "name", "params", "plant",
"approximator", "modification", "disturbance", "lyapunov"} and "law" when it is not eq. (24)
(so the paper's description, and its fingerprint, are what they were).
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
    if not args.show:
        raise CLIError("nothing to do: pass --show (see srwnn design --help)")
    design = design_from_args(args)
    description = {"design": design.identity(), **design.describe()}
    if args.json:
        sys.stdout.write(json_text(description))
    else:
        print("\n".join(_lines({**design.describe(), "fingerprint": design.fingerprint()})))
    return 0
