"""`srwnn simulate`: simulate a scenario (single seed or Monte Carlo)."""

from __future__ import annotations

import argparse
import sys

HELP = "simulate a scenario (single seed or Monte Carlo)"
DESCRIPTION = HELP + " (not built yet)."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""


def run(args: argparse.Namespace) -> int:
    """Not built yet: say so in one line and exit 2."""
    print("srwnn simulate: not built yet", file=sys.stderr)
    return 2
