"""Time the controller FMU against the C step, and check the co-simulation; print JSON.

Usage: python benchmarks/bench_fmu.py [--quick]

Exports the paper design's controller and closed-loop FMUs (``srwnn export-fmu``'s
:func:`srwnn.numeric.fmu.build.export_fmu`), then

* ``fmu_step_ns`` / ``c_step_ns``: ns per sample of fmi2SetReal (5 inputs) + fmi2GetReal
  (delta) + fmi2DoStep against ns per ``srwnn_step`` call, timed by one C program
  (``benchmarks/fmu_step_bench.c``) built with the FMU's own ``sources/`` and the product
  flags: the same run, the same loop; medians of 5 (3 with --quick) repeats;
* ``fmpy_*``: FMPy's co-simulation of the 60 s paper scenario (the controller FMU under
  ``fmpy.simulate_fmu`` with the plant between the steps, and the closed-loop FMU) against
  ``simulate(backend="c")``: the largest differences and the wall-clock seconds;
* ``export_s``: seconds per export (cached compile after the first).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import numpy as np

from srwnn.numeric.codegen.compile import build_flags, run_compiler
from srwnn.numeric.fmu.build import export_fmu
from srwnn.numeric.fmu.cosim import cosimulate_closed_loop, cosimulate_controller
from srwnn.numeric.fmu.sources import C_FILES
from srwnn.numeric.simulate.run import simulate
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.scenarios.catalog import paper_scenario

HERE = Path(__file__).resolve().parent


def main() -> int:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 repeats of 100k samples")
    args = ap.parse_args()
    repeats, iters = (3, 100_000) if args.quick else (5, 200_000)
    design, scenario = paper_design(), paper_scenario()
    out: dict[str, object] = {}
    with tempfile.TemporaryDirectory(prefix="srwnn-bench-fmu-") as tmp:
        tmp = Path(tmp)
        t0 = time.perf_counter()
        ctrl = export_fmu(design, tmp / "ctrl.fmu", scenario)
        out["export_s"] = time.perf_counter() - t0
        loop = export_fmu(design, tmp / "loop.fmu", scenario, kind="closed-loop")
        src = tmp / "src"
        with zipfile.ZipFile(ctrl.path) as zf:
            zf.extractall(src)
        exe = tmp / "fmu_step_bench"
        run_compiler([HERE / "fmu_step_bench.c", *(src / "sources" / f for f in C_FILES)],
                     exe, build_flags(shared=False), [src / "sources"])
        runs = []
        for _ in range(repeats):
            done = subprocess.run([str(exe), ctrl.guid, str(iters)], capture_output=True,
                                  text=True, check=True)
            fmu_ns, step_ns, _ = done.stdout.split()
            runs.append((float(fmu_ns), float(step_ns)))
            print(f"fmu {fmu_ns} ns, step {step_ns} ns", file=sys.stderr)
        out["fmu_step_ns"] = statistics.median(r[0] for r in runs)
        out["c_step_ns"] = statistics.median(r[1] for r in runs)
        out["fmu_over_c_step"] = out["fmu_step_ns"] / out["c_step_ns"]
        out["samples_per_repeat"] = iters
        t0 = time.perf_counter()
        ref = simulate(design, scenario, seed=0, backend="c")
        out["simulate_c_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        cs = cosimulate_controller(ctrl.path, design, scenario, seed=0)
        out["fmpy_controller_loop_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        cl = cosimulate_closed_loop(loop.path)
        out["fmpy_closed_loop_s"] = time.perf_counter() - t0
    out["fmpy_controller_loop_max_diff"] = {
        "delta": float(np.max(np.abs(cs.delta - ref.delta))),
        "psi": float(np.max(np.abs(cs.psi - ref.psi))),
        "A_hat": float(np.max(np.abs(cs.states[:-1, :ref.A_hat.shape[1]] - ref.A_hat)))}
    out["fmpy_closed_loop_max_diff"] = {
        k: float(np.max(np.abs(cl.log[k] - getattr(ref, k)))) for k in ("delta", "psi", "E1")}
    out["samples"] = int(ref.t.size)
    out["mse"] = {"simulate_c": ref.mse, "fmpy_closed_loop": float(np.mean(cl.log["E1"] ** 2))}
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
