"""The options of ``srwnn tune``, every one checked before any work.

Counts (budget, seeds, population, batch, workers) are integers in range and, with the
horizons, within the memory bound of :mod:`srwnn.numeric.memory`; the search bounds lie in
the gains' valid ranges (:func:`srwnn.numeric.tuning.gains.parse_bounds`); the scheduler
address is ``tcp://HOST:PORT`` or ``tls://HOST:PORT``; the designs and scenarios resolve; the
``--max-bound`` constraint is available. Each error is a ``ValueError`` naming the option
(one line, exit status 2).
"""

from __future__ import annotations

import argparse
import dataclasses
import math

from srwnn.family_options import family_from_args
from srwnn.numeric.memory import check_memory, memory_estimate
from srwnn.numeric.state import state_layout
from srwnn.numeric.tuning import gains
from srwnn.numeric.tuning.cluster import scheduler_security
from srwnn.numeric.tuning.files import design_tables
from srwnn.numeric.tuning.kernel import OUT_FIELDS
from srwnn.numeric.tuning.pareto import parse_weights
from srwnn.options import check_period, design_from_args
from srwnn.symbolic.design import Design
from srwnn.symbolic.laws.law import require_heading_law
from srwnn.symbolic.scenarios.catalog import SCENARIOS, get_scenario
from srwnn.tune_family import checked_family


def count(name: str, value: int, low: int = 1) -> int:
    """``value`` if it is at least ``low``, else ``ValueError`` naming option ``name``."""
    if value < low:
        raise ValueError(f"{name} must be >= {low}, got {value!r}")
    return value


def wavelet_list(text: str) -> list[int]:
    """The N_w list of ``--wavelets N[,N...]``."""
    try:
        values = [int(v) for v in str(text).split(",") if v.strip()]
    except ValueError:
        raise ValueError(f"--wavelets must be integers N or N,N,..., got {text!r}") from None
    if not values or any(v < 1 for v in values) or len(set(values)) != len(values):
        raise ValueError(f"--wavelets must be distinct integers >= 1, got {text!r}")
    return values


def base_designs(args: argparse.Namespace) -> tuple[Design, list[Design]]:
    """The design (options, ``--design FILE``), and it once per N_w of ``--wavelets``."""
    design = design_from_args(args)
    require_heading_law(design, "tune")  # by its law, before what follows asks of it
    if args.wavelets is None:
        return design, [design]
    try:
        return design, gains.wavelet_designs(design, wavelet_list(args.wavelets))
    except ValueError as exc:
        raise ValueError(f"--wavelets: {exc}") from None


def scenarios(args: argparse.Namespace) -> tuple[list, list, list[str]]:
    """Training manoeuvres, held-out ones and the training names, at ``--horizon``."""
    names = [s.strip() for s in args.scenarios.split(",") if s.strip()]
    if not names:
        raise ValueError("--scenarios must name at least one scenario")
    train = [get_scenario(n) for n in names]
    held = [get_scenario(n) for n in SCENARIOS if n not in names]
    if args.horizon is not None:
        if not args.horizon > 0:
            raise ValueError(f"--horizon must be positive, got {args.horizon!r}")
        train = [dataclasses.replace(s, horizon=args.horizon) for s in train]
        held = [dataclasses.replace(s, horizon=args.horizon) for s in held]
    return train, held, names


def max_bound_constraint(limit: float | None, reference_bounds: str = "0.2,0.05,0.02"
                         ) -> tuple[object, dict[str, object]]:
    """``design -> bool``: the sampled certificate's E1_max (degrees) is at most ``limit``.

    The certificate of the loop as generated (verification/certificates/sampled.py) over the
    reference class ``reference_bounds``; a design it cannot prove is infeasible.
    """
    info: dict[str, object] = {"requested_deg": limit, "status": "checked",
                               "certificate": "sampled (verification/certificates/sampled.py)",
                               "reference_bounds": reference_bounds}
    if limit is None:
        return None, {**info, "status": "not requested"}
    if not (math.isfinite(limit) and limit > 0):
        raise ValueError(f"--max-bound must be a positive number of degrees, got {limit!r}")
    from srwnn.verification.certificates.sampled import certify
    from srwnn.verification.certificates.sampled_claim import ReferenceClass

    klass = ReferenceClass.parse(reference_bounds)
    checked: list[float] = []

    def ok(design: Design) -> bool:
        cert = certify(design, klass)
        value = cert.E1_max_deg if cert.proved else math.inf
        checked.append(value)
        return value <= limit

    info["bounds_checked_deg"] = checked
    return ok, info


def check_search_memory(args: argparse.Namespace, design: Design, names: tuple[str, ...],
                        n_train: int, n_long: int, n_held: int) -> None:
    """The memory a generation, the held-out scoring and the local workers need.

    A generation tiles every start state once per candidate (state, gains and the kernel's
    figures per run, a few copies on their way to and from the workers); the held-out sets
    score one design on ``--holdout-seeds`` of the training manoeuvres, their two shifted
    starts and the other manoeuvres; every local worker is a process
    (:mod:`srwnn.numeric.memory`).

    Raises
    ------
    ValueError
        Naming the option.
    """
    per_run = state_layout(design).size + len(names) + len(OUT_FIELDS)
    # CMA-ES's default population for d gains (cma's own formula)
    pop = args.popsize if args.popsize is not None else 4 + int(3 * math.log(len(names)))
    runs = args.train_seeds * n_train + min(2, args.train_seeds) * n_long
    check_memory(f"--popsize {pop} x --train-seeds {args.train_seeds}",
                 memory_estimate(floats=pop * runs * per_run, copies=4))
    check_memory(f"--holdout-seeds {args.holdout_seeds}", memory_estimate(
        floats=args.holdout_seeds * (3 * n_train + n_held) * per_run, copies=4))
    check_memory(f"--budget {args.budget}: the search history",
                 memory_estimate(numbers=args.budget // pop + 1))
    if args.scheduler is None:
        check_memory(f"--workers {args.workers}: the local worker processes",
                     memory_estimate(processes=args.workers))


def checked_options(args: argparse.Namespace) -> dict[str, object]:
    """Every option checked, before any work: counts, weights, bounds, designs, scenarios,
    the scheduler's address and the memory all of them need."""
    from srwnn.numeric.tuning import search as tuning  # cma: loaded by the run only
    from srwnn.numeric.tuning.distributed import BATCH_SIZE

    budget = count("--budget", args.budget)
    count("--train-seeds", args.train_seeds)
    count("--holdout-seeds", args.holdout_seeds)
    # an explicit 0 is refused, not read as "the default"
    batch = count("--batch-size", BATCH_SIZE if args.batch_size is None else args.batch_size)
    if args.scheduler is None:
        count("--workers", args.workers)
    else:
        try:  # the address, and for tls:// Dask's TLS settings
            scheduler_security(args.scheduler)
        except ValueError as exc:
            raise ValueError(f"--scheduler: {exc}") from None
    if args.seed < 0:
        raise ValueError(f"--seed must be >= 0, got {args.seed!r}")
    w = tuning.TV_WEIGHT if args.tv_weight is None else args.tv_weight
    if not (math.isfinite(w) and w >= 0):
        raise ValueError(f"--tv-weight must be a finite number >= 0, got {w!r}")
    if args.popsize is not None:
        count("--popsize", args.popsize, 2)
    if not (math.isfinite(args.long_horizon) and args.long_horizon > 0):
        raise ValueError(f"--long-horizon must be positive, got {args.long_horizon!r}")
    given, bases = base_designs(args)
    if args.max_bound is not None:  # every candidate would be infeasible: said now
        from srwnn.verification.certificates.sampled import not_covered

        why = not_covered(given)
        if why:
            raise ValueError(f"--max-bound: {why}")
    family, meas, moved = family_from_args(args, given)
    if moved is not given:  # the design moved to the family's plant
        given, bases = moved, [b.replace(plant=moved.plant) for b in bases]
    train_family, family_scenarios, family_seeds = checked_family(args, family)
    pareto = parse_weights(args.pareto) if args.pareto is not None else None
    if args.out is not None:
        try:  # a design the file cannot state is refused now, not after the search
            design_tables(given)
        except ValueError as exc:
            raise ValueError(f"--out: {exc}") from None
    train, held, train_names = scenarios(args)
    longs = [dataclasses.replace(s, horizon=args.long_horizon) for s in train]
    for sc in [*train, *held]:  # the sample counts, before any work
        check_period(bases[0], sc, "--period/--horizon")
    for sc in longs:  # the compiled long rollout keeps its whole trajectory
        check_period(bases[0], sc, "--long-horizon", seeds=1, backend="c")
    bounds = gains.parse_bounds(args.bounds, bases[0], where="--bounds")
    for base in bases:
        check_search_memory(args, base, gains.searched_gains(base), len(train), len(longs),
                            len(held))
    return {"budget": budget, "batch": batch, "w": w, "given": given, "bases": bases,
            "family": family, "meas": meas, "train_family": train_family,
            "family_scenarios": family_scenarios, "family_seeds": family_seeds,
            "pareto": pareto, "train": train, "held": held, "train_names": train_names,
            "longs": longs, "bounds": bounds}


__all__ = ["base_designs", "check_search_memory", "checked_options", "count",
           "max_bound_constraint", "scenarios", "wavelet_list"]
