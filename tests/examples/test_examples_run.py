"""Every script in examples/ runs to completion (they check their own claims)."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.py"))


def test_there_are_examples():
    assert len(EXAMPLES) >= 4


@pytest.mark.parametrize("script", [p for p in EXAMPLES if p.stem != "your_own_design"],
                         ids=lambda p: p.stem)
def test_example_runs(script, tmp_path):
    args = [sys.executable, str(script)]
    if script.stem == "simulate_and_monte_carlo":
        args.append(str(tmp_path / "out"))
    done = subprocess.run(args, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip()


def test_your_own_design_runs_end_to_end(tmp_path):
    """The user-design example derives, checks, simulates on both backends, exports C,
    builds it with its Makefile and finds the C example's MSE equal to Python's."""
    script = EXAMPLES[0].parent / "your_own_design.py"
    done = subprocess.run([sys.executable, str(script), str(tmp_path)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    out = done.stdout
    assert "FAIL" not in out and "(case a)" in out and "skipped: SRWNN vs sympy" in out
    assert "example_main: MSE" in out
    assert (tmp_path / "c" / "Makefile").exists() and (tmp_path / "c" / "example_main").exists()


def test_readme_quick_start_runs_as_printed_and_refuses_a_nan_heading(capsys):
    """The README's quick start runs as printed, top to bottom (issue 15 item 5): a Design,
    the checked step, a NaN heading refused with the message its comment shows."""
    import re

    readme = (EXAMPLES[0].parents[1] / "README.md").read_text()
    block = re.search(r"## Quick start\n\n```python\n(.*?)```", readme, re.S).group(1)
    assert "paper_design()" in block and "design.approximator" in block and ".init(" in block
    namespace: dict = {}
    exec(compile(block, "README.md", "exec"), namespace)  # no exception escapes it
    printed = capsys.readouterr().out.splitlines()
    shown = re.search(r"print\(err\)\s*# (.*)", block).group(1).strip()
    assert printed == [shown, namespace["design"].fingerprint()]
    assert isinstance(namespace["delta"], float) and len(namespace["A1"]) == 9


def test_example_design_files_name_scripts_that_exist():
    for toml in EXAMPLES[0].parent.glob("*.toml"):
        for line in toml.read_text().splitlines():
            if line.startswith("design = "):
                module = line.split('"')[1].split(":")[0]
                assert (toml.parent / f"{module}.py").exists(), (toml, module)
