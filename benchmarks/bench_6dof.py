"""Time a 200 s closed-loop rollout on the library plants: compiled C vs real time and the VM.

Usage: python benchmarks/bench_6dof.py [--quick] [--scenario NAME] [--plants P1,P2]

Issue 10 item 6: the 6-DOF REMUS 100 rollout (Table 1 design, N_w = 1, rudder 15 deg, T = 0.1 s,
10 RK4 substeps) should run >= 4000x real time on one core and >= 100x CasADi's VM. Prints a
JSON list, one object per plant (srwnn.numeric.bench.plants.rollout_speed for the keys; each
names its design).
"""

from __future__ import annotations

import argparse
import sys

from srwnn.numeric.bench.plants import bench_plants
from srwnn.numeric.files import json_text
from srwnn.symbolic.design import paper_design


def main() -> int:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 repeats instead of 5")
    ap.add_argument("--scenario", default="zigzag", help="named scenario (default zigzag)")
    ap.add_argument("--plants", default="remus-yaw,sway-yaw,6dof",
                    help="comma-separated library plants (default all three)")
    args = ap.parse_args()
    rows = bench_plants(paper_design(), tuple(args.plants.split(",")), args.scenario,
                        repeats=3 if args.quick else 5)
    sys.stdout.write(json_text(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
