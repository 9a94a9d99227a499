"""The mutation run (issue 20): plant each bug of mutants.py in a scratch copy, run the checks.

For every mutant a fresh copy of the package (``srwnn/`` with ``symbolic/``, ``numeric/``
and ``verification/`` placed inside it, the installed layout) is made in a temporary folder,
the one text replaced, and the mutant's commands run with ``PYTHONPATH`` pointing at the
copy and the copy as the working folder (the editable install's finder comes after the path
finder, so the copy is what is imported; the baseline run checks it). The working tree is
never written. The unmutated copy is run first with every command the mutants use: a
command that fails there would make every "caught" meaningless, and the run stops.

Each row says which checks failed (from ``--json``), the exit status and the seconds.

    python benchmarks/mutation/run.py                # the core set
    python benchmarks/mutation/run.py --all          # also the non-core mutants
    python benchmarks/mutation/run.py --only "RK4 stage" --json out.json --markdown out.md
    python benchmarks/mutation/run.py --render out.json --most 2   # the table again, no run
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

if __package__ in (None, ""):  # run as a script: the sibling module by path
    sys.path.insert(0, str(Path(__file__).resolve().parent))
from mutants import MUTANTS, Mutant  # noqa: E402

from srwnn.numeric.files import atomic_write_text, write_json  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]

#: Repository folder -> where it goes in the copy (the installed package layout).
LAYOUT = {"srwnn": "srwnn", "symbolic": "srwnn/symbolic", "numeric": "srwnn/numeric",
          "verification": "srwnn/verification"}

#: Seconds one command may take before it counts as a hang.
TIMEOUT = 900


@dataclass
class Outcome:
    """What one command gave on one copy."""

    command: str
    returncode: int
    seconds: float
    failed: list[str] = field(default_factory=list)
    note: str = ""


@dataclass
class Row:
    """One mutant's line of the table."""

    name: str
    file: str
    why: str
    owner: str
    caught: bool | None
    seconds: float
    outcomes: list[Outcome] = field(default_factory=list)
    tests: list[Outcome] = field(default_factory=list)

    def caught_by(self, most: int | None = None) -> str:
        """The failing command and its failing checks (or its last error line): ``srwnn
        <command>``: names; ``most`` caps the names shown (the JSON keeps them all)."""
        cells: list[str] = []
        for o in self.outcomes:
            if o.returncode == 0:
                continue
            head = o.command.split()[0] + ": "  # older runs named the command in each line
            names = (list(dict.fromkeys(n.removeprefix(head) for n in o.failed))
                     or [o.note or f"exit {o.returncode}"])
            more = len(names) - most if most is not None and len(names) > most else 0
            shown = names[:most] if more else names
            cells.append(f"`{shown_command(o.command)}`: " + "; ".join(shown)
                         + (f" (+{more} more)" if more else ""))
        return "; ".join(cells) or "—"

    @classmethod
    def from_dict(cls, obj: dict) -> Row:
        """A row of a ``--json`` file."""
        return cls(**{**obj, "outcomes": [Outcome(**o) for o in obj["outcomes"]],
                      "tests": [Outcome(**o) for o in obj["tests"]]})


def shown_command(command: str) -> str:
    """A command as the table shows it: ``srwnn ...`` (or ``python ...``), without
    ``--json``, which only the run needs."""
    shown = " ".join(a for a in command.split() if a != "--json")
    return shown if command.startswith("python ") else f"srwnn {shown}"


def scratch_copy(dest: Path, root: Path = ROOT) -> Path:
    """Copy the package into ``dest`` in its installed layout; return ``dest``."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.so", "*.o")
    for src, where in LAYOUT.items():
        shutil.copytree(root / src, dest / where, ignore=ignore, dirs_exist_ok=True)
    return dest


def copied_path(dest: Path, repo_path: str) -> Path:
    """Where the repository file ``repo_path`` is in a copy made by :func:`scratch_copy`."""
    top, _, rest = repo_path.partition("/")
    return dest / LAYOUT[top] / rest


def apply(mutant: Mutant, dest: Path) -> None:
    """Replace the mutant's text in the copy.

    Raises
    ------
    ValueError
        If the text does not occur exactly once (the mutant is stale).
    """
    path = copied_path(dest, mutant.file)
    text = path.read_text()
    count = text.count(mutant.old)
    if count != 1:
        raise ValueError(f"mutant {mutant.name!r}: {mutant.old!r} occurs {count} times in "
                         f"{mutant.file}")
    path.write_text(text.replace(mutant.old, mutant.new))


def _argv(command: tuple[str, ...], pkg: Path) -> list[str]:
    args = [a.replace("{pkg}", str(pkg)) for a in command]
    if args and args[0] == "python":
        return [sys.executable, *args[1:]]
    return [sys.executable, "-m", "srwnn", *args]


def failed_checks(stdout: str, stderr: str) -> tuple[list[str], str]:
    """The failing check names of a ``--json`` verify output or check-package's lines."""
    try:
        obj = json.loads(stdout)
    except ValueError:
        obj = None
    if isinstance(obj, dict) and isinstance(obj.get("checks"), list):
        return [c["name"] for c in obj["checks"] if not c.get("passed")], ""
    lines = [ln[len("FAILED: "):] for ln in stderr.splitlines() if ln.startswith("FAILED: ")]
    if lines:
        return [ln[:160] for ln in lines], ""
    tail = (stderr.strip().splitlines() or ["no output"])[-1]
    return [], tail[:200]


def run_commands(commands: tuple[tuple[str, ...], ...], dest: Path,
                 timeout: float = TIMEOUT) -> list[Outcome]:
    """Run ``commands`` on the copy in ``dest`` (stop at the first that fails)."""
    env = dict(os.environ, PYTHONPATH=str(dest), PYTHONDONTWRITEBYTECODE="1")
    pkg = dest / "pkg"
    out = []
    for command in commands:
        t0 = time.perf_counter()
        try:
            proc = subprocess.run(_argv(command, pkg), cwd=dest, env=env, capture_output=True,
                                  text=True, timeout=timeout)
            rc, so, se = proc.returncode, proc.stdout, proc.stderr
        except subprocess.TimeoutExpired:
            rc, so, se = -1, "", f"timed out after {timeout:g} s"
        failed, note = failed_checks(so, se) if rc != 0 else ([], "")
        out.append(Outcome(" ".join(command), rc, time.perf_counter() - t0, failed, note))
        if rc != 0:
            break
    return out


def imported_from(dest: Path) -> list[str]:
    """Where the copy's interpreter imports srwnn and its subpackages from."""
    probe = ("import srwnn, srwnn.symbolic, srwnn.numeric, srwnn.verification as v; "
             "print(srwnn.__file__); print(srwnn.symbolic.__file__); "
             "print(srwnn.numeric.__file__); print(v.__file__)")
    env = dict(os.environ, PYTHONPATH=str(dest), PYTHONDONTWRITEBYTECODE="1")
    proc = subprocess.run([sys.executable, "-c", probe], cwd=dest, env=env,
                          capture_output=True, text=True, timeout=120, check=True)
    return proc.stdout.split()


def baseline(mutants: list[Mutant], work: Path) -> dict[str, Outcome]:
    """Every distinct command on the unmutated copy; they must all pass.

    Raises
    ------
    RuntimeError
        If the copy is not what is imported, or a command fails on it.
    """
    dest = scratch_copy(work / "baseline")
    where = imported_from(dest)
    if not all(Path(p).resolve().is_relative_to(dest.resolve()) for p in where):
        raise RuntimeError(f"the copy is not what is imported: {where}")
    out: dict[str, Outcome] = {}
    for commands in dict.fromkeys(m.commands for m in mutants):
        for o in run_commands(commands, dest):
            out[o.command] = o
            if o.returncode != 0:
                raise RuntimeError(f"baseline: {o.command} fails on the unmutated copy "
                                   f"({o.failed or o.note})")
    return out


def run_mutant(mutant: Mutant, work: Path) -> Row:
    """Plant ``mutant`` in a fresh copy and run its commands."""
    if mutant.owner:
        return Row(mutant.name, mutant.file, mutant.why, mutant.owner, None, 0.0)
    dest = scratch_copy(work / mutant.name.replace(" ", "_").replace("/", "_"))
    apply(mutant, dest)
    t0 = time.perf_counter()
    outcomes = run_commands(mutant.commands, dest)
    caught = any(o.returncode != 0 for o in outcomes)
    tests = [] if caught else [run_commands((unit_test(t),), dest)[0] for t in mutant.tests]
    shutil.rmtree(dest, ignore_errors=True)
    return Row(mutant.name, mutant.file, mutant.why, "", caught,
               time.perf_counter() - t0, outcomes, tests)


def unit_test(path: str) -> tuple[str, ...]:
    """The command that runs one test file of the working tree against the copy."""
    return ("python", "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", str(ROOT / path))


def markdown(rows: list[Row], base: dict[str, Outcome], most: int | None = None) -> str:
    """The table of the run (``most`` caps the check names per command)."""
    lines = ["| mutant | file | planted bug | caught by (command: failing checks) | seconds |",
             "|---|---|---|---|---|"]
    for r in rows:
        by_test = [Path(o.command.split()[-1]).name for o in r.tests if o.returncode != 0]
        verdict = (f"theirs: {r.owner}" if r.owner else r.caught_by(most) if r.caught else
                   f"**only a unit test**: {', '.join(by_test)}" if by_test else
                   "**NOT CAUGHT**")
        secs = "—" if r.owner else f"{r.seconds:.0f}"
        cells = (r.name, f"`{r.file}`", r.why, verdict, secs)
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    lines.append("")
    lines.append("Baseline (unmutated copy): " + "; ".join(
        f"`{shown_command(c)}` {o.seconds:.0f} s" for c, o in base.items()))
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Run the mutants; print the table; 1 if any (not owned) mutant was not caught by the
    commands (verify, check-package), even if a unit test caught it."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--all", action="store_true", help="also the non-core mutants")
    parser.add_argument("--only", action="append", metavar="NAME", help="just these mutants")
    parser.add_argument("--json", type=Path, help="write the rows as JSON here")
    parser.add_argument("--markdown", type=Path, help="write the table here")
    parser.add_argument("--force", action="store_true", help="overwrite --json/--markdown")
    parser.add_argument("--most", type=int, metavar="N",
                        help="show at most N failing checks per command (the JSON has all)")
    parser.add_argument("--render", type=Path, metavar="JSON",
                        help="print the table of a saved --json run (runs nothing)")
    args = parser.parse_args(argv)
    if args.render:
        saved = json.loads(args.render.read_text())
        print(markdown([Row.from_dict(r) for r in saved["rows"]],
                       {c: Outcome(**o) for c, o in saved["baseline"].items()}, args.most)
              + f"\nTotal {saved['seconds']:.0f} s.")
        return 0
    chosen = [m for m in MUTANTS if (args.all or m.core or m.owner)
              and (not args.only or m.name in args.only)]
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="srwnn-mutation-") as tmp:
        work = Path(tmp)
        base = baseline([m for m in chosen if not m.owner], work)
        rows = []
        for m in chosen:
            rows.append(run_mutant(m, work))
            r = rows[-1]
            state = ("theirs" if m.owner else "caught" if r.caught else
                     "only a unit test" if any(o.returncode for o in r.tests) else
                     "NOT CAUGHT")
            print(f"{m.name}: {state} ({r.seconds:.0f} s)", file=sys.stderr, flush=True)
    table = markdown(rows, base, args.most)
    print(table)
    print(f"total {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    if args.markdown:
        atomic_write_text(args.markdown, table, overwrite=args.force)
    if args.json:
        write_json(args.json, {"rows": [asdict(r) for r in rows],
                               "baseline": {c: asdict(o) for c, o in base.items()},
                               "seconds": time.perf_counter() - t0}, overwrite=args.force)
    return 0 if all(r.caught or r.owner for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
