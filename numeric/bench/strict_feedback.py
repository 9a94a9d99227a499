"""The explosion of complexity of order-n backstepping, measured (issue 18 item 2).

For the benchmark chain (:func:`srwnn.symbolic.plants.strict_feedback.chain_plant`) at each
order n, three designs: ``top`` (an SRWNN at step n, exact derivatives), ``every`` (an SRWNN at
every step, exact derivatives: each virtual control's derivative differentiates the earlier
networks too) and ``dsc`` (an SRWNN at every step, dynamic surface control). Per design: the
time to derive the laws and build the controller step (``derive_s``), the size of the step's
SX graph (``nodes``, CasADi's ``n_nodes``; ``instructions``), the generated C (``c_bytes``),
the compile time (``compile_s``) and the compiled step's time (``step_ns``, median of the C
timing loop). Nothing is asserted: the table is docs/strict-feedback.md's.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np

from srwnn.numeric.bench.timing import autorange, median_seconds, step_timer
from srwnn.numeric.codegen.sources import generate_sources
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design
from srwnn.symbolic.laws.strict_feedback.design import backstepping_design
from srwnn.symbolic.networks.approximator import srwnn_approximator
from srwnn.symbolic.plants.strict_feedback import chain_plant
from srwnn.symbolic.scenarios.catalog import Scenario

#: The designs of the sweep: (networks at every step, derivatives).
CONFIGS: dict[str, tuple[bool, str]] = {"top": (False, "exact"), "every": (True, "exact"),
                                        "dsc": (True, "dsc")}


def sweep_design(order: int, config: str) -> Design:
    """The benchmark chain of ``order`` with the networks and derivatives of ``config``."""
    every, mode = CONFIGS[config]
    steps = range(1, order + 1) if every else (order,)
    return backstepping_design(chain_plant(order, x0=[0.3] + [0.0] * (order - 1)),
                               [1.0] * order,
                               {i: srwnn_approximator(1, n_inputs=i) for i in steps},
                               derivatives=mode, name=f"chain n={order} {config}")


def step_inputs(design: Design, seed: int = 0) -> list[np.ndarray]:
    """A representative step input: the network draw, a state and reference of size 0.3."""
    law, net = design.law, design.approximator
    rng = np.random.default_rng(seed)
    return [np.full(law.order, 0.3), 0.3 * np.ones(law.order + 1),
            np.asarray(net.init(rng), dtype=float), np.full(net.n_mem, 0.1),
            np.full(law.n_theta(design), 0.02)]


def measure(order: int, config: str, *, repeats: int = 5,
            timed: bool = True) -> dict[str, object]:
    """The row of one design (module docstring)."""
    t0 = time.perf_counter()
    design = sweep_design(order, config)
    step = controller_step_function(design)
    derive_s = time.perf_counter() - t0
    scenario = Scenario(name="bench", disturbance=False, horizon=1.0,
                        heading=lambda t: 0.3 + 0.0 * t)
    source, _, _, _ = generate_sources(design, scenario)
    row: dict[str, object] = {
        "order": order, "config": config, "design": design.identity(),
        "derive_s": derive_s, "nodes": int(step.n_nodes()),
        "instructions": int(step.n_instructions()), "c_bytes": len(source)}
    if timed:
        t1 = time.perf_counter()
        timer = step_timer(design, scenario)
        row["compile_s"] = time.perf_counter() - t1
        ins = step_inputs(design)
        n_iter = max(1000, autorange(lambda: timer.ns_per_step(ins, 1000)) * 1000)
        ns = [timer.ns_per_step(ins, n_iter) for _ in range(repeats)]
        row["step_ns"] = float(np.median(ns))
    return row


def order_sweep(orders: Sequence[int] = (2, 3, 4, 5, 6),
                configs: Sequence[str] = tuple(CONFIGS), *, repeats: int = 5,
                timed: bool = True, log: Callable[[str], None] | None = None
                ) -> list[dict[str, object]]:
    """One row per (order, config)."""
    rows = []
    for config in configs:
        for n in orders:
            rows.append(measure(n, config, repeats=repeats, timed=timed))
            if log is not None:
                log(f"{config} n={n}: " + ", ".join(
                    f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}"
                    for k, v in rows[-1].items() if k not in ("design", "config", "order")))
    return rows


__all__ = ["CONFIGS", "measure", "median_seconds", "order_sweep", "step_inputs",
           "sweep_design"]
