"""Wall-clock time of `srwnn verify --modification M` for every registry modification on the
paper's plant and on sway-yaw (issue 15 item 3: each within 120 s here); print JSON.

Usage: python benchmarks/bench_verify.py [--quick] [--plant P ...] [--modification M ...]

Each command runs in its own process (as a user runs it, imports included). Keys: ``runs``
(one per plant x modification: ``plant``, ``modification``, ``seconds``, ``exit``,
``passed``, ``checks``, ``skipped``, ``established`` (how the stated-term checks were
established: exact proof or numeric evaluation), ``design`` (the identity the command
printed)) and ``command``. Times are measured, never asserted (a loaded machine is slower).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

from srwnn.numeric.files import json_text
from srwnn.symbolic.laws.modifications import MODIFICATIONS

PLANTS = ("remus-yaw", "sway-yaw")


def run_one(plant: str, modification: str, quick: bool) -> dict[str, object]:
    """One ``srwnn verify --json`` in a fresh process, timed."""
    argv = [sys.executable, "-m", "srwnn", "verify", "--json", "--plant", plant,
            "--modification", modification] + (["--quick"] if quick else [])
    t0 = time.perf_counter()
    proc = subprocess.run(argv, capture_output=True, text=True, timeout=3600)
    seconds = time.perf_counter() - t0
    try:
        obj = json.loads(proc.stdout)
    except ValueError:
        obj = {"checks": [], "skipped": [], "design": None}
    checks = obj["checks"]
    stated = [c for c in checks if c["name"].startswith("A_tilde and theta_tilde")]
    return {"plant": plant, "modification": modification, "seconds": seconds,
            "exit": proc.returncode, "passed": sum(c["passed"] for c in checks),
            "checks": len(checks), "skipped": len(obj["skipped"]),
            "established": sorted({str(c["data"].get("established_by")) for c in stated}),
            "design": obj["design"]}


def main() -> int:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="verify --quick")
    ap.add_argument("--plant", action="append", choices=PLANTS, help="(default: both)")
    ap.add_argument("--modification", action="append", choices=tuple(MODIFICATIONS),
                    help="(default: all)")
    args = ap.parse_args()
    runs = [run_one(p, m, args.quick) for p in args.plant or PLANTS
            for m in args.modification or MODIFICATIONS]
    print(json_text({"command": "srwnn verify" + (" --quick" if args.quick else ""),
                     "runs": runs}))
    return 0 if all(r["exit"] == 0 for r in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
