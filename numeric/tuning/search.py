"""Design by search: CMA-ES over a design's continuous gains, evaluated in batches.

The objective (stated in every output): for one candidate, each training run ``i`` (a seed
of the initial weights on a training manoeuvre) scores

    J_i = RMS(E1)_i [rad] + w * TV(delta)_i / horizon [rad/s],

the RMS heading error over the horizon plus ``w`` (s) times the rudder's total variation per
second; the candidate's cost is the median of ``J_i`` over the runs, or, with a decile
weight ``rho`` > 0, ``(1 - rho) median(J) + rho worst decile(J)`` (the 90th percentile of the
runs' ``J``: the robustness over a training family, not only its typical plant). A run
that diverges (non-finite, or a signal above
:data:`srwnn.numeric.simulate.divergence.DIVERGENCE_BOUND`) makes the candidate infeasible:
its cost is ``inf`` and it is recorded as diverged, never dropped; CMA-ES is shown a finite
penalty, graded by the share of diverged runs, so it moves back into the stable region.

What is searched, within which bounds, and the outer loop over N_w are
:mod:`srwnn.numeric.tuning.gains`.

The search runs in normalised coordinates ``u`` in [0, 1]^d (log scale for every gain:
they span decades), started at the base design, with a NumPy Generator of ``seed`` as
CMA-ES's only source of randomness; candidates are evaluated by an ``evaluate`` callable
(:mod:`srwnn.numeric.tuning.distributed` on Dask, or :func:`local_evaluator` in process), whose
results come back in submission order, so the same seed gives the same design whatever the
worker count.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import cma
import numpy as np

from srwnn.numeric.simulate.family import design_starts, on_family, quantile
from srwnn.numeric.simulate.measurement import Measurement, as_measurement
from srwnn.numeric.simulate.run import initial_state
from srwnn.numeric.tuning.gains import BOUNDS, from_unit, gain_value, to_unit
from srwnn.numeric.tuning.kernel import KernelSpec, kernel_spec, load_kernel
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.law import require_heading_law
from srwnn.symbolic.plants.families import PlantFamily
from srwnn.symbolic.scenarios.catalog import Scenario

#: What CMA-ES sees for an infeasible candidate: above any feasible cost, plus the share of
#: diverged runs so the penalty still points back to the stable region.
PENALTY = 1e3

#: Default weight w (s) of the rudder total variation per second in the objective.
TV_WEIGHT = 0.1

#: The quantile of the runs' J the robust objective weighs (the worst decile).
WORST_DECILE = 90.0

#: Training seeds start at 0; held-out seeds start here (disjoint by construction).
HOLDOUT_SEED0 = 10_000


def objective_text(tv_weight: float, decile_weight: float = 0.0) -> str:
    """The objective in words (written into every output)."""
    runs = "training runs (seeds x manoeuvres)"
    j = (f"J = RMS(E1) [rad] + {tv_weight:g} s x rudder total variation / horizon [rad/s]")
    if decile_weight:
        return (f"{1 - decile_weight:g} x median + {decile_weight:g} x worst decile (90th "
                f"percentile) over {runs} of {j}; any diverged run makes the cost inf")
    return f"median over {runs} of {j}; any diverged run makes the cost inf"


@dataclass(frozen=True)
class RunSet:
    """The runs a candidate is scored on: per manoeuvre, the kernel, times and start states.

    Attributes
    ----------
    labels : tuple of str
        One per manoeuvre.
    specs : tuple of KernelSpec
    n_steps : tuple of int
    T : float
    z0 : tuple of numpy.ndarray
        ``n_members n_seeds x n_z`` start states per manoeuvre (member-major).
    seeds : tuple of int
    n_members : int
        Plants per manoeuvre (a family's size; 1 for the design's own plant).
    """

    labels: tuple[str, ...]
    specs: tuple[KernelSpec, ...]
    n_steps: tuple[int, ...]
    T: float
    z0: tuple[np.ndarray, ...]
    seeds: tuple[int, ...]
    n_members: int = 1

    @property
    def per_manoeuvre(self) -> int:
        """Runs per manoeuvre (members x seeds)."""
        return len(self.seeds) * self.n_members

    @property
    def n_runs(self) -> int:
        """Runs per candidate."""
        return len(self.labels) * self.per_manoeuvre

    def samples(self) -> np.ndarray:
        """The sample count of each run, in the kernel's output order."""
        return np.repeat(np.asarray(self.n_steps, dtype=float), self.per_manoeuvre)


def run_set(design: Design, scenarios: Sequence[Scenario], seeds: Sequence[int],
            names: tuple[str, ...], labels: Sequence[str] | None = None, *,
            family: PlantFamily | None = None,
            measurement: Measurement | None = None) -> RunSet:
    """Kernels and start states of ``scenarios`` x (members of ``family``) x ``seeds`` for
    ``design`` (its own plant without a family), read through ``measurement``."""
    design = require_design(design)
    require_heading_law(design, "tune")
    meas = as_measurement(measurement)
    T = design.params.T
    on = design if family is None else on_family(design, family)
    specs, steps, z0s = [], [], []
    for sc in scenarios:
        specs.append(kernel_spec(on, sc, names, meas))
        steps.append(sc.n_samples(T))
        if family is None:
            z0s.append(np.vstack([initial_state(design, sc, int(s), measurement=meas)[0]
                                  for s in seeds]))
        else:
            z0s.append(design_starts(design, family, sc, seeds, meas))
    labels = tuple(labels) if labels is not None else tuple(sc.name for sc in scenarios)
    return RunSet(labels=labels, specs=tuple(specs), n_steps=tuple(steps), T=T,
                  z0=tuple(z0s), seeds=tuple(int(s) for s in seeds),
                  n_members=1 if family is None else family.size)


#: ``evaluate(runs, P) -> out``: ``P`` is ``n_candidates x n_p``; ``out`` is
#: ``n_candidates x n_runs x len(OUT_FIELDS)`` (:mod:`srwnn.numeric.tuning.kernel`), runs
#: in manoeuvre-major, seed-minor order.
Evaluate = Callable[[RunSet, np.ndarray], np.ndarray]


def local_evaluator(runs: RunSet, P: np.ndarray) -> np.ndarray:
    """Evaluate in this process (the reference the distributed evaluator must equal)."""
    P = np.atleast_2d(P)
    blocks = []
    for spec, n, z0 in zip(runs.specs, runs.n_steps, runs.z0, strict=True):
        kern = load_kernel(spec)
        Z = np.tile(z0, (P.shape[0], 1))
        PP = np.repeat(P, z0.shape[0], axis=0)
        out = kern.run(Z, PP, np.arange(n) * runs.T)
        blocks.append(out.reshape(P.shape[0], z0.shape[0], -1))
    return np.concatenate(blocks, axis=1)


@dataclass(frozen=True)
class Score:
    """A candidate's figures over one run set."""

    cost: float
    diverged: int
    n_runs: int
    rms_median: float
    tv_rate_median: float
    mse_median: float
    rms_worst_decile: float = math.nan
    cost_worst_decile: float = math.nan
    per_run_mse: tuple[float, ...] = field(repr=False, default=())

    def to_dict(self) -> dict[str, object]:
        """JSON-friendly (``inf`` becomes null in strict JSON)."""
        d = dataclasses.asdict(self)
        d.pop("per_run_mse")
        return d


def score(runs: RunSet, out: np.ndarray, tv_weight: float, decile_weight: float = 0.0
          ) -> Score:
    """Score one candidate's ``n_runs x len(OUT_FIELDS)`` kernel output (module docstring)."""
    n = runs.samples()
    good = out[:, 2] >= n
    horizon = n * runs.T
    mse = out[:, 0] / n
    rms = np.sqrt(mse)
    tv_rate = out[:, 1] / horizon
    J = rms + tv_weight * tv_rate
    n_div = int(np.count_nonzero(~good))
    worst = quantile(J, WORST_DECILE)
    cost = ((1.0 - decile_weight) * float(np.median(J)) + decile_weight * worst
            if n_div == 0 else math.inf)
    with np.errstate(invalid="ignore"):
        return Score(cost=cost, diverged=n_div, n_runs=int(out.shape[0]),
                     rms_median=float(np.median(np.where(good, rms, np.inf))),
                     tv_rate_median=float(np.median(np.where(good, tv_rate, np.inf))),
                     mse_median=float(np.median(np.where(good, mse, np.inf))),
                     rms_worst_decile=quantile(np.where(good, rms, np.inf), WORST_DECILE),
                     cost_worst_decile=worst if n_div == 0 else math.inf,
                     per_run_mse=tuple(float(v) for v in np.where(good, mse, np.inf)))


def bounded(runs: RunSet, out: np.ndarray, tolerance: float = 0.05,
            bound_theta_u: bool = False) -> np.ndarray:
    """Per run of ``out`` (``n_runs x len(OUT_FIELDS)``): finite and weights not growing.

    ``max |A_hat|`` over the second half of a run may exceed the first half's by at most
    ``tolerance``; ``theta_u_hat`` too with ``bound_theta_u`` (see
    :func:`srwnn.numeric.tuning.long_horizon.long_horizon_check`).
    """
    n = runs.samples()
    ok = (out[:, 2] >= n) & (out[:, 5] <= out[:, 4] * (1.0 + tolerance))
    if bound_theta_u:
        ok &= out[:, 7] <= out[:, 6] * (1.0 + tolerance)
    return ok


@dataclass
class SearchResult:
    """What :func:`search` found (``best`` is ``None`` when no candidate was feasible)."""

    names: tuple[str, ...]
    best_gains: dict[str, float]
    best: Score
    start: Score
    start_feasible: bool
    evaluations: int
    generations: int
    interrupted: bool
    history: list[float]
    seconds: float
    feasible_found: bool
    rejected_unbounded: int
    points: list[tuple[dict[str, float], Score]] = field(default_factory=list, repr=False)


def search(base: Design, runs: RunSet, evaluate: Evaluate, *, budget: int, seed: int,
           tv_weight: float = TV_WEIGHT, decile_weight: float = 0.0,
           popsize: int | None = None, sigma0: float = 0.25,
           guard: RunSet | None = None, bound_theta_u: bool = False,
           constraint: Callable[[Design], bool] | None = None,
           bounds: dict[str, tuple[float, float]] | None = None,
           progress: Callable[[int, float], None] | None = None) -> SearchResult:
    """CMA-ES over the gains ``runs.specs[0].names`` of ``base``, ``budget`` evaluations.

    Parameters
    ----------
    base : Design
        Start point and every fixed setting (N_w, input map, T, rudder limit, plant).
    runs : RunSet
        Training runs.
    evaluate : callable
        See :data:`Evaluate`.
    budget : int
        Candidate evaluations (the start point's is extra); whole generations only.
    seed : int
        Seeds CMA-ES's sampling (a NumPy Generator; nothing else is random).
    guard : RunSet, optional
        Long-horizon runs every candidate must pass :func:`bounded` on (feasibility).
    bound_theta_u : bool
        Whether :func:`bounded` also judges theta_u_hat.
    constraint : callable, optional
        ``design -> bool``, checked for each feasible candidate that would become the best
        (e.g. a proved ultimate bound: too costly for every candidate); a rejected one counts
        as infeasible.
    bounds : dict, optional
        ``name -> (low, high)``; :data:`BOUNDS` by default (:func:`parse_bounds`).
    progress : callable, optional
        ``(evaluations_done, best_cost)`` after each generation.
    decile_weight : float
        ``rho`` of the objective (module docstring), in [0, 1].

    Every feasible candidate evaluated is kept in ``SearchResult.points`` (its gains and
    score), for a trade-off front (:mod:`srwnn.numeric.tuning.pareto`).
    """
    names = runs.specs[0].names
    rng = np.random.default_rng(seed)
    b = BOUNDS if bounds is None else bounds
    # the start point: the base design's gains, clipped into the bounds
    g0 = np.array([min(max(gain_value(base, n), b[n][0]), b[n][1]) for n in names])
    x0 = to_unit(names, g0, bounds)
    opts = {"bounds": [0.0, 1.0], "seed": np.nan, "verbose": -9, "verb_log": 0,
            "verb_disp": 0, "randn": lambda lam, n: rng.standard_normal((lam, n)),
            "tolfun": 0.0, "tolx": 0.0, "tolflatfitness": 10**9, "tolstagnation": 10**9}
    if popsize is not None:
        opts["popsize"] = popsize
    es = cma.CMAEvolutionStrategy(list(x0), sigma0, opts)
    n_gen = max(1, budget // es.popsize)
    t0 = time.perf_counter()
    state = {"best_u": None, "best": None, "rejected": 0}
    points: list[tuple[dict[str, float], Score]] = []

    def judge(U: np.ndarray, G: np.ndarray) -> tuple[list[Score], list[float]]:
        outs = evaluate(runs, G)
        safe = (np.ones(len(G), bool) if guard is None else np.array(
            [bool(bounded(guard, o, bound_theta_u=bound_theta_u).all())
             for o in evaluate(guard, G)]))
        scores, fit = [], []
        for u, g, o, ok_b in zip(U, G, outs, safe, strict=True):
            s = score(runs, o, tv_weight, decile_weight)
            best = state["best"]
            ok = math.isfinite(s.cost) and bool(ok_b)
            state["rejected"] += int(math.isfinite(s.cost) and not ok_b)
            if ok and constraint is not None and (best is None or s.cost < best.cost):
                gains = dict(zip(names, map(float, g), strict=True))
                ok = bool(constraint(base.replace(**gains)))
            if ok and (best is None or s.cost < best.cost):
                state["best_u"], state["best"] = u, s
            if ok:
                points.append((dict(zip(names, map(float, g), strict=True)), s))
            scores.append(s)
            fit.append(s.cost if ok else PENALTY * (1.0 + s.diverged / s.n_runs + (not ok_b)))
        return scores, fit

    (start,), _ = judge(x0[None, :], g0[None, :])
    start_feasible = state["best"] is start
    history: list[float] = []
    evals, gens, interrupted = 0, 0, False
    try:
        for _ in range(n_gen):
            U = np.asarray(es.ask(), dtype=float)
            _, fit = judge(U, from_unit(names, U, bounds))
            es.tell(list(U), fit)
            evals += len(U)
            gens += 1
            history.append(math.inf if state["best"] is None else state["best"].cost)
            if progress is not None:
                progress(evals, history[-1])
    except KeyboardInterrupt:
        interrupted = True
    best = state["best"]
    if best is None or best is start:  # keep the start point's exact values
        gains = {n: float(v) for n, v in zip(names, g0, strict=True)}
    else:
        gains = dict(zip(names, (float(v) for v in from_unit(names, state["best_u"], bounds)),
                         strict=True))
    return SearchResult(names=names, best_gains=gains, best=start if best is None else best,
                        start=start, start_feasible=start_feasible, evaluations=evals,
                        generations=gens, interrupted=interrupted, history=history,
                        seconds=time.perf_counter() - t0, feasible_found=best is not None,
                        rejected_unbounded=state["rejected"], points=points)


def evaluate_design(design: Design, runs: RunSet, evaluate: Evaluate,
                    tv_weight: float = TV_WEIGHT, decile_weight: float = 0.0) -> Score:
    """Score ``design``'s gains on ``runs`` (held out, or the paper's on the same runs)."""
    names = runs.specs[0].names
    g = np.array([[gain_value(design, n) for n in names]])
    return score(runs, evaluate(runs, g)[0], tv_weight, decile_weight)
