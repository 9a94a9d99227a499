"""Every controller of `srwnn compare` on every registered plant and manoeuvre, plus the
SRWNN with each network input map. Tables on stderr, one JSON object on stdout.

    python benchmarks/compare_plants.py [--plants remus-yaw,sway-yaw,6dof]
        [--scenarios paper,zigzag,...] [--seeds 20] [--out DIR]

Defaults: every plant of srwnn.symbolic.plants.library.PLANTS, every scenario of
srwnn.symbolic.scenarios.catalog.SCENARIOS and of srwnn.symbolic.scenarios.compare, 20 seeds.
The design on each plant is the paper's (Table 1) with that plant; "designs" names each by
its identity (plant -> fingerprint, name). A plant/scenario pair that cannot be built is
reported in "skipped" with the reason.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from srwnn.numeric.compare.report import format_input_map_table, format_table
from srwnn.numeric.compare.tables import compare_rows, input_map_rows
from srwnn.numeric.files import json_text, write_json
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.plants.library import PLANTS, get_plant
from srwnn.symbolic.scenarios.catalog import SCENARIOS
from srwnn.symbolic.scenarios.compare import COMPARE_SCENARIOS


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plants", default=",".join(PLANTS))
    ap.add_argument("--scenarios", default=",".join([*SCENARIOS, *COMPARE_SCENARIOS]))
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--out", type=Path, default=None, help="also write DIR/compare_plants.json")
    args = ap.parse_args()
    out = {"designs": {}, "rows": [], "input_maps": [], "skipped": [], "seeds": args.seeds,
           "seconds": {}}
    for plant in filter(None, args.plants.split(",")):
        try:
            design = paper_design().replace(plant=get_plant(plant), name=f"paper on {plant}")
        except ValueError as exc:  # e.g. a plant the paper's disturbance cannot act on
            out["skipped"].append({"plant": plant, "scenario": None, "reason": str(exc)})
            print(f"skipped {plant}: {exc}", file=sys.stderr)
            continue
        out["designs"][plant] = design.identity()
        for sc in filter(None, args.scenarios.split(",")):
            t0 = time.perf_counter()
            try:
                rows = compare_rows(design, sc, args.seeds, progress=True)
                maps = input_map_rows(design, sc, args.seeds)
            except (ValueError, RuntimeError) as exc:  # e.g. a scenario a plant cannot run
                out["skipped"].append({"plant": plant, "scenario": sc, "reason": str(exc)})
                print(f"skipped {plant}/{sc}: {exc}", file=sys.stderr)
                continue
            out["seconds"][f"{plant}/{sc}"] = time.perf_counter() - t0
            out["rows"] += rows
            out["input_maps"] += maps
            print(format_table(rows) + format_input_map_table(maps), file=sys.stderr)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        write_json(args.out / "compare_plants.json", out, overwrite=True)
    sys.stdout.write(json_text(out, indent=None))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
