"""The ``srwnn`` command line.

Each subcommand lives in :mod:`srwnn.commands` as a module with ``HELP`` (one line),
``DESCRIPTION`` (the ``--help`` text), ``add_arguments(parser)`` and ``run(args) -> int``.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from srwnn import __version__
from srwnn.cli_errors import CLIError
from srwnn.symbolic.errors import SrwnnError

#: Subcommands in the order ``--help`` lists them.
SUBCOMMANDS = ("design", "derive", "verify", "certify", "simulate", "compare", "tune",
               "identify", "codegen", "export-fmu", "check-package", "bench", "reproduce")

EPILOG = """\
typical session:
  srwnn design --show      print the resolved design and its fingerprint (--design FILE and
                           options applied; every --json output names it the same way)
  srwnn derive             print dOmega_hat/dA_hat, V3_dot and the derived adaptation laws
  srwnn verify             run every check (exact proofs, certificates, oracles)
  srwnn simulate --json    run the paper scenario and print its figures as JSON
  srwnn codegen --out c/   write the C controller package
  srwnn reproduce --out results/   the main job: everything above plus report.md

Bad input exits with status 2 and a one-line message; `srwnn COMMAND --help` for details.
"""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, as argparse does, no usage dump
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the ``srwnn`` argument parser with all subcommands."""
    parser = _Parser(
        prog="srwnn",
        description="Design, verify and export SRWNN adaptive backstepping controllers "
        "(the AUV steering controller of the ICROS 2007 paper is the reference design).",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"srwnn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in SUBCOMMANDS:
        mod = importlib.import_module(f"srwnn.commands.{name.replace('-', '_')}")
        p = sub.add_parser(
            name, help=mod.HELP, description=mod.DESCRIPTION,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit status.

    Bad input (``ValueError``, :class:`CLIError`, an existing output), run-time failures
    (:class:`~srwnn.symbolic.errors.SrwnnError`) and operating-system errors (``OSError``: a
    read-only folder, a parent that is a file, a full disk) print one line on stderr; bad
    input exits 2, run-time and OS failures 1.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return int(args._run(args))
    except (ValueError, CLIError, FileExistsError) as exc:
        print(f"srwnn {args.command}: error: {_first_line(exc)}", file=sys.stderr)
        return 2
    except SrwnnError as exc:
        print(f"srwnn {args.command}: error: {_first_line(exc)}", file=sys.stderr)
        return 1
    except OSError as exc:  # after FileExistsError (an OSError too), which is bad input
        print(f"srwnn {args.command}: error: {_os_error(exc)}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"srwnn {args.command}: interrupted", file=sys.stderr)
        return 130


def _first_line(exc: BaseException) -> str:
    """The message's first line: the promise is one line, and a message built from a
    library's text (CasADi lists every overload of a call it refused) may run over several."""
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    return lines[0] if lines else type(exc).__name__


def _os_error(exc: OSError) -> str:
    """One line for an OS error: its text, the path(s) it names."""
    text = exc.strerror or str(exc) or type(exc).__name__
    paths = [p for p in (exc.filename, exc.filename2) if p is not None]
    where = (": " + " -> ".join(str(p) for p in paths)) if paths else ""
    return " ".join(f"{text}{where}".split())


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
