# %%
"""Simulate the paper scenario, then a Monte Carlo over the initial weights, and plot.

Run: python examples/simulate_and_monte_carlo.py [OUT_DIR]
"""

import json
import math
import sys
from pathlib import Path

import srwnn

# %%
design = srwnn.paper_design()  # Section IV / Table 1, rudder limit 0.5 rad
scenario = srwnn.paper_scenario(disturbance=True)

run = srwnn.simulate(design, scenario, seed=0)
print(json.dumps({"mse": run.mse, "max_abs_delta": run.max_abs_delta,
                  "saturated_fraction": run.saturated_fraction}))

# %%
mc = srwnn.monte_carlo(design, scenario, seeds=20)
print(f"20 seeds: MSE(E1) median {mc.mse_median:.3g}, 5-95 % [{mc.mse_p05:.3g}, "
      f"{mc.mse_p95:.3g}]")

# %%
# The paper's printed unit, 0.5 deg, one option away:
deg = srwnn.simulate(design.replace(delta_max=math.radians(0.5)), scenario, seed=0)
print(f"rudder limit read as 0.5 deg: MSE(E1) {deg.mse:.3g}")

# %%
# OUT_DIR from the command line; a notebook's kernel has its own argv (-f FILE)
if len(sys.argv) > 1 and "ipykernel" not in sys.modules:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7, 3))
    ax.plot(run.t, run.psi_d, "k--", label="psi_d")
    ax.plot(run.t, run.psi, label="psi")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("heading (rad)")
    ax.legend()
    fig.tight_layout()
    target = out / "tracking.png"
    if target.exists():
        raise SystemExit(f"{target} exists; not overwriting it")
    fig.savefig(target, dpi=120)
    print(f"wrote {target}")
