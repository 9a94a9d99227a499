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
