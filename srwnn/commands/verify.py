"""`srwnn verify`: run every verification check."""

from __future__ import annotations

import argparse
import sys

HELP = "run every verification check"
DESCRIPTION = HELP + " (not built yet)."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""


def run(args: argparse.Namespace) -> int:
    """Not built yet: say so in one line and exit 2."""
    print("srwnn verify: not built yet", file=sys.stderr)
    return 2
