"""The sampled certificate per design and precision, against its falsifier (issue 16).

Long (minutes): ``python benchmarks/certify_study.py [--out FILE]``; prints one JSON object
with, per design and precision, E1_max, E2_max, the worst observed |E1| (Monte Carlo of 10^4
runs plus CMA-ES on the compiled loop), the tightness, the seconds, and what the
continuous-time proof (verification/proofs/ultimate_bound.py) gives for the same gains.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from srwnn.symbolic.design import paper_design
from srwnn.verification.certificates.certify import certify
from srwnn.verification.proofs.ultimate_bound import ultimate_bound

DESIGNS = {
    "Table 1 + sigma": dict(modification="sigma"),
    "Table 1 + projection": dict(modification="projection"),
    "tuned projection (K1 5, K2 2, lambda1 1e-5, lambda2 0)": dict(
        modification="projection", k1=5.0, k2=2.0, lambda1=1e-5, lambda2=0.0),
}


def study(reference_bounds: str, designs: dict, runs: int) -> dict:
    """Every row of the table (module docstring)."""
    rows = []
    for name, changes in designs.items():
        design = paper_design(**changes)
        try:
            cont = ultimate_bound(design.params)
        except ZeroDivisionError:  # the continuous proof divides by lambda2 (projection)
            cont = {}
        for precision in ("double", "single"):
            c = certify(design, reference_bounds, precision=precision, falsify_runs=runs)
            d = c.to_dict()
            rows.append({
                "design": name, "precision": precision, "proved": d["proved"],
                "E1_max_deg": d["E1_max_deg"], "E2_max_deg_s": d["E2_max_deg_s"],
                "worst_observed_deg": d["worst_observed_deg"], "tightness": d["tightness"],
                "seconds": d["seconds"], "falsify_seconds": (d["falsification"] or {}).get(
                    "seconds"), "runs": (d["falsification"] or {}).get("runs"),
                "delta_rounding_bound": d["delta_rounding_bound"],
                "weight_set": d["weight_set"], "reason": d["reason"],
                "violated": (d["falsification"] or {}).get("violated"),
                "continuous_E1_max_deg": (math.degrees(cont["E1_max"])
                                          if cont.get("E1_max") else None)})
            print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
    return {"reference_bounds": reference_bounds, "rows": rows}


def main() -> None:
    """Run the study and print (or write) the JSON."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--reference-bounds", default="0.2,0.05,0.02")
    ap.add_argument("--runs", type=int, default=10_000)
    ap.add_argument("--out", default=None)
    ap.add_argument("--only", default=None, help="comma-separated design numbers (0-based)")
    args = ap.parse_args()
    designs = DESIGNS
    if args.only:
        keep = {int(i) for i in args.only.split(",")}
        designs = {k: v for i, (k, v) in enumerate(DESIGNS.items()) if i in keep}
    res = study(args.reference_bounds, designs, args.runs)
    text = json.dumps(res, indent=1, allow_nan=False)
    if args.out:
        with open(args.out, "x") as fh:
            fh.write(text)
    print(text)


if __name__ == "__main__":
    main()
