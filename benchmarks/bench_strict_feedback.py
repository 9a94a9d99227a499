"""Order-n backstepping's explosion of complexity: derivation time, graph size, C step time.

Usage: python benchmarks/bench_strict_feedback.py [--quick] [--orders 2,3,4,5,6]

Issue 18 item 2. For the benchmark chain (srwnn.symbolic.plants.strict_feedback.chain_plant)
at n = 2..6 and three designs (an SRWNN at step n; an SRWNN at every step; the same with
dynamic surface control), prints a JSON list of rows (srwnn.numeric.bench.strict_feedback
for the keys; each names its design). --quick: 3 repeats, orders 2..4.
"""

from __future__ import annotations

import argparse
import sys

from srwnn.numeric.bench.strict_feedback import order_sweep
from srwnn.numeric.files import json_text


def main() -> int:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="orders 2..4, 3 repeats")
    ap.add_argument("--orders", default=None, help="comma-separated orders (default 2..6)")
    args = ap.parse_args()
    orders = (tuple(int(k) for k in args.orders.split(",")) if args.orders
              else (2, 3, 4) if args.quick else (2, 3, 4, 5, 6))
    rows = order_sweep(orders, repeats=3 if args.quick else 5,
                       log=lambda m: print(m, file=sys.stderr))
    sys.stdout.write(json_text(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
