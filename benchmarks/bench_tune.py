"""Benchmark of `srwnn tune`'s evaluation: evaluations per second on 1 and 2 Dask workers,
and the scheduling overhead per task against the batch size, for the paper's design (JSON on
stdout, naming the design).

usage: python benchmarks/bench_tune.py [--quick]
"""

import sys

from srwnn.numeric.files import json_text
from srwnn.numeric.tuning.distributed import tune_benchmark
from srwnn.symbolic.design import paper_design


def main() -> int:
    quick = "--quick" in sys.argv[1:]
    sys.stdout.write(json_text(tune_benchmark(paper_design(), quick=quick)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
