"""The order-3 depth law (issue 18 item 4) on its chain model and on the coupled 6-DOF REMUS.

Usage: python benchmarks/depth_6dof.py [--figure FILE.png]

A dive profile (0 -> 5 m at 5 s, -> 10 m at 60 s, -> 2 m at 120 s, through Fossen's
third-order reference model, 0.5 m/s and 0.05 m/s^2 limits), 180 s, T = 0.05 s, gains
K = (0.2, 0.6, 1.0), no network: on the chain model (w = 0), on the 6-DOF with the stern plane
at +-15 deg (the issue's) and at +-25 deg (the inner depth loop's of srwnn's 6-DOF plant).
The baseline, on the same 6-DOF body and profile, sampled the same way: srwnn's inner depth
loop (symbolic/plants/remus6dof.py DepthLoop: a pitch loop under a depth loop, the structure
of Fossen's remus100 depth autopilot, its stated gains k_theta = 2, k_q = 3, k_z = 0.2,
theta_d within 20 deg) with the time-varying depth command. Prints a JSON list: RMS depth
error (m), max |pitch| (deg), stern-plane travel (sum of |ds(k+1) - ds(k)|, deg), saturated
fraction; each row names its controller.
"""

from __future__ import annotations

import argparse
import math
import sys

import casadi as ca
import numpy as np

import srwnn
from srwnn.numeric.files import json_text
from srwnn.numeric.integrators import rk4
from srwnn.symbolic.plants.remus6dof import DepthLoop
from srwnn.symbolic.plants.remus_depth import Q_, THETA_, Z_, remus_depth_plant
from srwnn.symbolic.scenarios.reference import ReferenceModel, StepSequence

DIVE = StepSequence(0.0, ((5.0, 5.0), (60.0, 5.0), (120.0, -8.0)),
                    ReferenceModel(omega=0.3, rate_max=0.5, accel_max=0.05))


def run(label: str, plant: srwnn.StrictFeedbackPlant, limit: float) -> tuple[dict, object]:
    """One row and its run."""
    d = srwnn.backstepping_design(plant, [0.2, 0.6, 1.0], None,
                                  params=srwnn.ControllerParams(T=0.05, delta_max=limit),
                                  name=f"depth {label}")
    sc = srwnn.Scenario(name="dive", disturbance=False, horizon=180.0, heading=DIVE)
    r = srwnn.simulate(d, sc)
    return {"case": label, "design": d.identity(), "rms_depth_m": float(math.sqrt(r.mse)),
            "stern_travel_deg": float(np.degrees(np.sum(np.abs(np.diff(r.delta))))),
            "saturated_fraction": r.saturated_fraction,
            "max_abs_stern_deg": float(np.degrees(r.max_abs_delta))}, (d, sc, r)


def depth_loop_run(limit: float, T: float = 0.05, horizon: float = 180.0,
                   substeps: int = 10) -> dict[str, object]:
    """The inner depth loop's law, sampled (ZOH, RK4 substeps) on the same body."""
    plant = remus_depth_plant(stern_limit=limit)
    body, loop = plant.body, DepthLoop()
    x, t = ca.SX.sym("x", 13), ca.SX.sym("t")
    theta_d = ca.fmin(ca.fmax(loop.k_z * (x[Z_] - DIVE(t)), -loop.theta_max), loop.theta_max)
    cmd = loop.k_theta * (x[THETA_] - theta_d) + loop.k_q * x[Q_]
    ds = ca.fmin(ca.fmax(cmd, -limit), limit)
    h = T / substeps
    nxt = rk4(lambda j, xs: body.rhs(xs, ds, t), x, h, substeps)
    step = ca.Function("s", [x, t], [nxt, ca.vertcat(x[Z_] - DIVE(t), x[THETA_], ds,
                                                    ca.fabs(cmd) > limit)])
    n = int(round(horizon / T))
    _, log = step.mapaccum(n)(np.array(body.x0), (np.arange(n) * T)[None, :])
    log = np.asarray(log)
    return {"case": f"inner depth loop (pitch under depth), 6-DOF, +-{math.degrees(limit):g} "
            "deg", "controller": "DepthLoop (k_theta 2, k_q 3, k_z 0.2)",
            "rms_depth_m": float(np.sqrt(np.mean(log[0] ** 2))),
            "stern_travel_deg": float(np.degrees(np.sum(np.abs(np.diff(log[2]))))),
            "saturated_fraction": float(np.mean(log[3] > 0.5)),
            "max_abs_stern_deg": float(np.degrees(np.max(np.abs(log[2])))),
            "max_abs_pitch_deg": float(np.degrees(np.max(np.abs(log[1]))))}


def main() -> int:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figure", default=None, help="write the depth figure (PNG)")
    args = ap.parse_args()
    rows, runs = [], []
    for label, plant, lim in (
            ("chain model (w = 0), +-15 deg", remus_depth_plant(on_6dof=False), 15.0),
            ("6-DOF, +-15 deg", remus_depth_plant(), 15.0),
            ("6-DOF, +-25 deg", remus_depth_plant(stern_limit=math.radians(25.0)), 25.0)):
        row, rr = run(label, plant, math.radians(lim))
        d, sc, r = rr
        pitch = r.r  # heading[1] is sin(theta) for the depth chain
        row["max_abs_pitch_deg"] = float(np.degrees(np.max(np.abs(np.arcsin(
            np.clip(pitch, -1, 1))))))
        rows.append(row)
        runs.append((label, r))
        print(label, {k: v for k, v in row.items() if k != "design"}, file=sys.stderr)
    for lim in (15.0, 25.0):
        rows.append(depth_loop_run(math.radians(lim)))
        print(rows[-1]["case"], {k: v for k, v in rows[-1].items() if k != "case"},
              file=sys.stderr)
    sys.stdout.write(json_text(rows))
    if args.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
        ax[0].plot(runs[0][1].t, runs[0][1].psi_d, "k--", label="z_d")
        for label, r in runs:
            ax[0].plot(r.t, r.psi, label=label)
            ax[1].plot(r.t, np.degrees(np.arcsin(np.clip(r.r, -1, 1))), label=label)
            ax[2].plot(r.t, np.degrees(r.delta), label=label)
        ax[0].set_ylabel("depth z (m, down)")
        ax[0].invert_yaxis()
        ax[1].set_ylabel("pitch (deg)")
        ax[2].set_ylabel("stern plane (deg)")
        ax[2].set_xlabel("t (s)")
        ax[0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(args.figure, dpi=80)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
