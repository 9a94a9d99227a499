"""Weight drift over long missions and the ultimate bound along trajectories (issue 9, item 4).

Long runs use the compiled batch rollout
(:func:`srwnn.numeric.codegen.load.compiled_rollout_batch`)
in chunks: each chunk starts from the previous chunk's final state with the time running on,
so a one-hour run never holds more than one chunk of states in memory. Per run it records,
at each chunk end, ``theta_u_hat`` and ``||A_hat||``, and per chunk their maxima.

:func:`drift_study` is the study (Table 1, paper scenario with d_r, 1 h, 100 seeds);
:func:`check_bounded` is the pass/fail rule: every weight's maximum over the second half of
the horizon is not above the first half's by more than 5 %. :func:`check_lyapunov_envelope`
checks ``V3(t) <= V3(0) exp(-c t) + b / c`` in the design's matched case. Tests run both on
short horizons and few seeds; a flipped modification sign must fail them.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from srwnn.numeric.codegen.load import compiled_rollout_batch
from srwnn.numeric.simulate.run import initial_state
from srwnn.numeric.state import state_layout
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.errors import DivergenceError
from srwnn.symbolic.laws.modifications import MODIFICATIONS
from srwnn.symbolic.scenarios.catalog import Scenario, paper_scenario
from srwnn.verification.proofs.bound_forms import BoundAssumptions
from srwnn.verification.proofs.ultimate_bound import ultimate_bound
from srwnn.verification.result import CheckResult, source_of
from srwnn.verification.trajectory.lyapunov import continuous_matched_run

#: Tolerance of the boundedness rule: second-half maximum <= (1 + this) first-half maximum.
DRIFT_TOLERANCE = 0.05


@dataclass(frozen=True)
class DriftRun:
    """Chunked long-horizon rollouts of one design over many seeds.

    Attributes
    ----------
    modification : str
    t : numpy.ndarray
        Chunk end times, s.
    theta_u : numpy.ndarray
        ``n_seeds x n_chunks x 3``: theta_u_hat at each chunk end.
    A_norm : numpy.ndarray
        ``n_seeds x n_chunks``: ``||A_hat||`` at each chunk end.
    theta_max, A_max : numpy.ndarray
        ``n_seeds x n_chunks x 3`` / ``n_seeds x n_chunks``: max of ``|theta_u_hat_i|`` and
        ``||A_hat||`` over the samples of each chunk.
    mse : numpy.ndarray
        Per-seed MSE(E1) over the whole horizon.
    finite : bool
        Whether every run stayed finite.
    """

    modification: str
    t: np.ndarray
    theta_u: np.ndarray
    A_norm: np.ndarray
    theta_max: np.ndarray
    A_max: np.ndarray
    mse: np.ndarray
    finite: bool

    def halves(self) -> dict[str, np.ndarray]:
        """Max over the first and the second half of the horizon, per seed and weight.

        Returns ``{"first", "second"}``, each ``n_seeds x 4`` (theta_u_hat 1-3, ||A_hat||).
        """
        k = self.t.size // 2
        w = np.concatenate([self.theta_max, self.A_max[:, :, None]], axis=2)
        return {"first": w[:, :k].max(axis=1), "second": w[:, k:].max(axis=1)}

    def growth_per_weight(self) -> np.ndarray:
        """``second / first - 1`` of each weight's maximum over all seeds and each half.

        The maximum is taken over the seeds too: a single seed's maximum of a stationary,
        fluctuating estimate (theta_u_hat near 0.1 under sigma-modification) moves by
        several percent between halves without any drift.
        """
        h = self.halves()
        first, second = h["first"].max(axis=0), h["second"].max(axis=0)
        with np.errstate(invalid="ignore", over="ignore"):
            g = (second - first) / np.maximum(first, 1e-12)
        return np.where(np.isfinite(g), g, np.inf)  # a run that blew up grew without bound

    def growth(self) -> float:
        """Largest of :meth:`growth_per_weight` (theta_u_hat 1-3, ||A_hat||)."""
        return float(np.max(self.growth_per_weight()))

    def growth_per_seed(self) -> float:
        """The same rule per seed, worst seed and weight (reported, not the verdict)."""
        h = self.halves()
        with np.errstate(invalid="ignore", over="ignore"):
            g = (h["second"] - h["first"]) / np.maximum(h["first"], 1e-12)
        return float(np.max(np.where(np.isfinite(g), g, np.inf)))

    def theta_slope(self) -> np.ndarray:
        """Least-squares slope of theta_u_hat over the second half (per entry, seed mean)."""
        k = self.t.size // 2
        tt = self.t[k:]
        y = self.theta_u[:, k:, :].mean(axis=0)
        return np.polyfit(tt, y, 1)[0]


def drift_run(design: Design, scenario: Scenario, seeds: int,
              chunk_s: float = 60.0) -> DriftRun:
    """Run ``seeds`` seeds over ``scenario.horizon`` in chunks of ``chunk_s`` seconds."""
    design = require_design(design)
    T = design.params.T
    n_total = scenario.n_samples(T)
    n_chunk = max(1, min(n_total, int(round(chunk_s / T))))
    n_chunks = max(1, n_total // n_chunk)
    lay = state_layout(design)
    sl_A, sl_t = lay.slices["A"], lay.slices["theta_u"]
    z = np.stack([initial_state(design, scenario, s)[0] for s in range(seeds)])
    run = compiled_rollout_batch(design, scenario, n_chunk)
    th, an, thm, am, ms = [], [], [], [], np.zeros(seeds)
    finite = True
    for c in range(n_chunks):
        t = (c * n_chunk + np.arange(n_chunk)) * T
        if not finite:  # a run diverged: the C refuses its non-finite state; the rest is NaN
            nan = np.full(seeds, np.nan)
            thm.append(np.full((seeds, sl_t.stop - sl_t.start), np.nan))
            am.append(nan)
            th.append(np.full((seeds, sl_t.stop - sl_t.start), np.nan))
            an.append(nan)
            continue
        res = run(z, t, full=True)
        Z = res.Z  # n_seeds x n_z x n_chunk
        finite &= bool(np.all(res.n_finite == n_chunk))
        A = Z[:, sl_A, :]
        with np.errstate(invalid="ignore"):  # a diverged run's columns are NaN after it
            thm.append(np.nanmax(np.abs(Z[:, sl_t, :]), axis=2))
            am.append(np.nanmax(np.linalg.norm(A, axis=1), axis=1))
        z = res.z_final
        th.append(z[:, sl_t])
        an.append(np.linalg.norm(z[:, sl_A], axis=1))
        ms += res.mse / n_chunks
    return DriftRun(
        modification=design.modification.name, t=(np.arange(n_chunks) + 1) * n_chunk * T,
        theta_u=np.stack(th, 1), A_norm=np.stack(an, 1), theta_max=np.stack(thm, 1),
        A_max=np.stack(am, 1), mse=ms, finite=finite)


def check_bounded(run: DriftRun, tolerance: float = DRIFT_TOLERANCE) -> tuple[bool, float]:
    """Whether every weight's second-half max is within ``tolerance`` of its first-half max."""
    g = run.growth()
    return bool(run.finite and g <= tolerance), g


def drift_study(design: Design, *, horizon: float = 3600.0, seeds: int = 100,
                modifications: tuple[str, ...] = tuple(MODIFICATIONS),
                progress: bool = False) -> dict[str, dict[str, object]]:
    """The long study: the design with each modification (its defaults), paper scenario with
    d_r, ``horizon`` s, ``seeds``.

    Returns
    -------
    dict
        Per modification: ``growth`` (second/first half max - 1), ``bounded`` (growth <=
        5 %), ``theta_slope`` (per entry, 1/s, second half, seed mean), ``theta_final``
        (seed mean), ``A_norm_final``, ``mse`` (mean over seeds), ``run`` (the DriftRun).
    """
    design = require_design(design)
    scenario = dataclasses.replace(paper_scenario(), horizon=horizon)
    out = {}
    for mod in tqdm(modifications, disable=not progress, desc="drift", unit="design"):
        run = drift_run(design.replace(modification=mod), scenario, seeds)
        ok, g = check_bounded(run)
        out[mod] = {"growth": g, "bounded": ok,
                    "growth_per_weight": run.growth_per_weight().tolist(),
                    "growth_per_seed": run.growth_per_seed(),
                    "theta_slope": run.theta_slope().tolist(),
                    "theta_final": run.theta_u[:, -1].mean(axis=0).tolist(),
                    "A_norm_final": float(run.A_norm[:, -1].mean()),
                    "mse": float(run.mse.mean()), "finite": run.finite, "run": run}
    return out


def check_lyapunov_envelope(design: Design, *, horizon: float = 60.0,
                            tolerance: float = 1e-6, bound: dict | None = None
                            ) -> CheckResult:
    """``V3(t) <= V3(0) exp(-c t) + b / c`` along the design's matched run.

    The matched plant (:mod:`srwnn.verification.trajectory.matched`) makes Assumption 4 hold
    by construction; the continuous run and V3 along it come from
    :mod:`srwnn.verification.trajectory.lyapunov`. c and b are the proved ones
    (:func:`srwnn.verification.proofs.ultimate_bound.ultimate_bound`, at this run's own
    ``||A*||`` and ``||theta*||``) unless ``bound`` gives them.

    Returns
    -------
    CheckResult
        ``figure`` the largest ``V3 - envelope`` relative to V3(0); ``data`` ``c``, ``b``,
        ``V3_max``, ``b_over_c``. Fails when no bound is proved or the run diverges.
    """
    design = require_design(design)
    name, src = "V3 under the proved envelope V3(0) exp(-c t) + b/c", source_of(
        check_lyapunov_envelope)
    try:
        tr = continuous_matched_run(design, horizon=horizon)
    except DivergenceError as exc:  # V3 left every envelope
        return CheckResult(name, False, math.inf, f"the run diverged: {exc}", src)
    if bound is None:  # the proved c, b at this run's own A*, theta* (Assumption 4 holds)
        bound = ultimate_bound(design, BoundAssumptions(
            A_star_max=float(np.linalg.norm(tr.A_star)),
            theta_star_max=float(np.linalg.norm(tr.theta_u_star))))
    c, b = bound["c"], bound["b"]
    if c is None or b is None:
        return CheckResult(name, False, None, "no proved bound for this modification ("
                           f"{design.modification.name})", src, {"c": c, "b": b})
    t, V = np.asarray(tr.t), np.asarray(tr.V3)
    env = V[0] * np.exp(-c * t) + b / c
    worst = float(np.max(V - env) / max(V[0], 1e-12))
    return CheckResult(
        name, worst <= tolerance, worst,
        f"largest V3 - (V3(0) exp(-c t) + b/c) over {horizon:g} s = {worst:.3g} x V3(0) "
        f"(tolerance {tolerance:g}), c = {c:.4g}, b = {b:.4g}", src,
        {"c": c, "b": b, "V3_max": float(V.max()), "b_over_c": b / c,
         "tolerance": tolerance})
