"""`srwnn derive`: derive dOmega_hat/dA_hat, V3_dot and the adaptation laws."""

from __future__ import annotations

import argparse
import sys

HELP = "derive dOmega_hat/dA_hat, V3_dot and the adaptation laws"
DESCRIPTION = HELP + " (not built yet)."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""


def run(args: argparse.Namespace) -> int:
    """Not built yet: say so in one line and exit 2."""
    print("srwnn derive: not built yet", file=sys.stderr)
    return 2
