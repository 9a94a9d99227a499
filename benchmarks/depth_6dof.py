"""The order-3 depth law (issue 18 item 4) on its chain model and on the coupled 6-DOF REMUS.

Usage: python benchmarks/depth_6dof.py [--figure FILE.png]

A dive profile (0 -> 5 m at 5 s, -> 10 m at 60 s, -> 2 m at 120 s, through Fossen's
third-order reference model, 0.5 m/s and 0.05 m/s^2 limits), 180 s, T = 0.05 s, gains
K = (0.2, 0.6, 1.0), no network: on the chain model (w = 0), on the 6-DOF with the stern plane
at +-15 deg (the issue's) and at +-25 deg (the inner depth loop's of srwnn's 6-DOF plant).
Prints a JSON list: RMS depth error (m), max |pitch| (deg), stern-plane travel (sum of
|ds(k+1) - ds(k)|, deg), saturated fraction; each row names its design.
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

import srwnn
from srwnn.numeric.files import json_text
from srwnn.symbolic.plants.remus_depth import remus_depth_plant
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
