"""The error a subcommand raises for a user error the CLI prints as one line (exit 2)."""

from __future__ import annotations


class CLIError(Exception):
    """A user error found by a subcommand: printed as one line, exit status 2."""


__all__ = ["CLIError"]
