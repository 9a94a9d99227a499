"""benchmarks/mutation: the mutants are current, and the machinery plants a bug in a copy
(never in the working tree) and sees the check that catches it fail."""

from __future__ import annotations

import dataclasses
import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TOOL = ROOT / "benchmarks" / "mutation"


def _load(name: str):
    if name not in sys.modules:
        sys.path.insert(0, str(TOOL))
        spec = importlib.util.spec_from_file_location(name, TOOL / f"{name}.py")
        mod = importlib.util.module_from_spec(spec)
        sys.modules[name] = mod
        spec.loader.exec_module(mod)
    return sys.modules[name]


mutants = _load("mutants")
run = _load("run")

#: The side condition of the sigma bound, as a one-line command (a fast stand-in for verify).
SIDE = ("python", "-c", "import sys; from srwnn.verification.proofs.side_conditions import "
        "side_conditions_hold as h; ok, why = h(); print(why); sys.exit(0 if ok else 1)")


def test_every_mutant_still_applies_once() -> None:
    assert len(mutants.MUTANTS) >= 20
    for m in mutants.MUTANTS:
        text = (ROOT / m.file).read_text()
        assert text.count(m.old) == 1, m.name
        assert m.new != m.old and m.why, m.name


def test_a_mutant_is_planted_in_a_copy_and_caught(tmp_path: Path) -> None:
    m = dataclasses.replace(mutants.by_name("H1 sigma side condition"), commands=(SIDE,))
    before = (ROOT / m.file).read_text()
    base = run.baseline([m], tmp_path)
    assert [o.returncode for o in base.values()] == [0]
    row = run.run_mutant(m, tmp_path)
    assert (ROOT / m.file).read_text() == before  # the working tree is never written
    assert row.caught and row.outcomes[0].returncode == 1, row
    table = run.markdown([row], base)
    assert "| H1 sigma side condition |" in table and "NOT CAUGHT" not in table
    assert "`python -c import sys;" in table  # the cell names the command that caught it
    # --render: a saved --json run gives the same table
    again = run.Row.from_dict(json.loads(json.dumps(dataclasses.asdict(row))))
    assert run.markdown([again], base) == table


def test_the_copy_is_what_runs(tmp_path: Path) -> None:
    dest = run.scratch_copy(tmp_path / "copy")
    assert all(Path(p).resolve().is_relative_to(dest.resolve())
               for p in run.imported_from(dest))
    m = mutants.by_name("RK4 stage")
    run.apply(m, dest)
    assert m.new in run.copied_path(dest, m.file).read_text()
    with pytest.raises(ValueError, match="occurs 0 times"):
        run.apply(m, dest)  # already applied: stale


def test_owned_holes_are_listed_not_run(tmp_path: Path) -> None:
    owned = dataclasses.replace(mutants.by_name("H3 C output finiteness"), owner="cpkg")
    row = run.run_mutant(owned, tmp_path)
    assert row.caught is None and row.owner == "cpkg" and not row.outcomes
