"""Step time of each robust modification vs none, and the 1 h drift study; print JSON.

Usage: python benchmarks/bench_modifications.py [--drift] [--seeds N] [--horizon S]

Keys: ``design`` (the paper design's identity), ``step`` (modification -> ns_per_step, ns_median,
ratio, meets_goal; fastest of 15 interleaved rounds, goal <= 1.3x) and, with ``--drift``, ``drift``
(modification -> growth, bounded, theta_slope, theta_final, A_norm_final, mse) over the paper
scenario with d_r.
"""

from __future__ import annotations

import argparse
import sys

from srwnn.numeric.bench.modifications import modification_step_ratios
from srwnn.numeric.files import json_text
from srwnn.symbolic.design import paper_design


def main() -> int:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--drift", action="store_true", help="also the long drift study")
    ap.add_argument("--seeds", type=int, default=100, help="drift seeds (default 100)")
    ap.add_argument("--horizon", type=float, default=3600.0, help="drift horizon, s (3600)")
    args = ap.parse_args()
    design = paper_design()
    out: dict[str, object] = {"design": design.identity(),
                              "step": modification_step_ratios(design)}
    if args.drift:
        from srwnn.verification.trajectory.drift import drift_study

        study = drift_study(horizon=args.horizon, seeds=args.seeds, progress=True)
        out["drift"] = {m: {k: v for k, v in d.items() if k != "run"} for m, d in study.items()}
    print(json_text(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
