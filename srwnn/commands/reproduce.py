"""`srwnn reproduce`: the main job."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

HELP = "the main job: derive, verify, simulate both scenarios, Monte Carlo, figures, report"
DESCRIPTION = HELP + ". Until every part is built it runs the parts that exist."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--out", type=Path, default=Path("results"), help="output folder")


def run(args: argparse.Namespace) -> int:
    """Run the parts of the main job that exist (for now: one run of each scenario)."""
    import numpy as np

    from srwnn.numeric.initial import initial_weights
    from srwnn.numeric.rollout import rollout_function, state_layout
    from srwnn.symbolic.controller import controller_layout
    from srwnn.symbolic.params import ControllerParams
    from srwnn.symbolic.scenarios import paper_scenario

    params = ControllerParams()
    out = {}
    for dist in (False, True):
        sc = paper_scenario(dist)
        n = sc.n_samples(params.T)
        z0 = state_layout(params).pack(
            [sc.psi0, sc.r0], initial_weights(controller_layout(params), 0)
        )
        _, log = rollout_function(params, sc, n)(z0, np.arange(n) * params.T)
        out["with" if dist else "without"] = float(np.mean(np.asarray(log)[4] ** 2))
    print(json.dumps({"mse_E1": out}))
    return 0
