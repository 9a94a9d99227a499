"""Instructions per compiled step, counted by valgrind's callgrind (``srwnn bench``).

Timings on a shared machine move by about 10 % from run to run; instruction counts do not.
The step (or the hand-fused floor, ``csrc/floor_step_nw1.c``) is linked with the timing
loop of ``srwnn_bench.c`` and a small main (``csrc/srwnn_bench_main.c``) into a program; the
count of a run of ``N`` steps minus that of a run of none, over ``N``, is the cost of one
step and its loop iteration (libm's ``exp`` included). Measured, never asserted.
"""

from __future__ import annotations

import functools
import re
import shutil
import subprocess
import tempfile
from importlib import resources
from pathlib import Path

import numpy as np

from srwnn.numeric.codegen.compile import compile_cached
from srwnn.numeric.codegen.sources import BASENAME, generate_sources
from srwnn.symbolic.design import Design, require_design

#: Steps of the counted run.
N_COUNTED = 20_000


@functools.lru_cache(maxsize=1)
def callgrind_available() -> tuple[bool, str]:
    """Whether ``valgrind --tool=callgrind`` runs here, and why not if not."""
    exe = shutil.which("valgrind")
    if exe is None:
        return False, "valgrind is not installed"
    proc = subprocess.run([exe, "--tool=callgrind", "--version"], capture_output=True,
                          text=True, check=False)
    return (proc.returncode == 0, "" if proc.returncode == 0 else proc.stderr.strip()[:200])


def _csrc(name: str) -> Path:
    return Path(str(resources.files("srwnn.numeric.codegen").joinpath("csrc", name)))


def _count(exe: Path, n: int, inputs: list[str]) -> int:
    proc = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                           str(exe), str(n), *inputs], capture_output=True, text=True,
                          check=False, timeout=300)
    m = re.search(r"Collected\s*:\s*(\d+)", proc.stderr)
    if proc.returncode != 0 or m is None:
        raise RuntimeError(f"callgrind run failed: {proc.stderr.strip()[-200:]}")
    return int(m.group(1))


def instructions_per_step(design: Design, inputs: list[np.ndarray],
                          step_source: Path | None = None) -> float:
    """Instructions of one step of ``design``'s generated C (or of ``step_source``, a C file
    defining ``srwnn_step`` against the design's header) on ``inputs``, with its loop.

    Raises
    ------
    RuntimeError
        If valgrind fails.
    """
    with tempfile.TemporaryDirectory(prefix="srwnn-ir-") as name:
        tmp = Path(name)
        source, header, _, _ = generate_sources(require_design(design))
        (tmp / f"{BASENAME}.c").write_text(source)
        (tmp / f"{BASENAME}.h").write_text(header)
        step = tmp / f"{BASENAME}.c" if step_source is None else Path(step_source)
        exe = compile_cached([step, _csrc("srwnn_bench.c"), _csrc("srwnn_bench_main.c"),
                              tmp / f"{BASENAME}.h"], shared=False, include_dirs=[tmp],
                             name="srwnn-ir")
    args = [float(v).hex() for a in inputs for v in np.asarray(a, dtype=float).ravel()]
    return (_count(exe, N_COUNTED, args) - _count(exe, 0, args)) / N_COUNTED
