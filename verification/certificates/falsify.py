"""Falsification of the sampled certificate on the compiled loop: Monte Carlo and CMA-ES.

The certificate (:mod:`sampled`) claims ``|E1| <= E1_max`` for every reference in the class,
every initial draw of the weights and every disturbance within its bound. This module looks
for the worst case on the generated C (``build_controller(...).rollout_batch``, the compiled
sample of :func:`srwnn.numeric.simulate.rollout.sampled_step_function`):

- references in the class: ``psi_d(t) = c0 + c1 sin(w1 t + p1) + c2 sin(w2 t + p2)``, the
  amplitudes scaled so that ``|c0| + |c1| + |c2| <= P0``, ``|c1| w1 + |c2| w2 <= P1`` and
  ``|c1| w1^2 + |c2| w2^2 <= P2`` (a member of the class by construction), for a few shapes
  (frequencies and offsets) compiled once each; the phases come from the start time ``t0``
  (the paper's disturbance ``r sin(5 t)`` is shifted with it);
- initial weights in the draw's box (``a, m, w`` in [-1, 1], ``d`` in [D_MIN, 1], ``theta =
  0``), ``E1 = E2 = 0`` at the start (on the reference);
- Monte Carlo: ``runs`` random (shape, ``t0``, draw); CMA-ES (the ``cma`` package): over the
  draw (a logistic map onto the box) for the worst shapes and start times of the Monte Carlo,
  the objective ``max_t |E1|`` of the compiled rollout.

What it records is ``worst_observed``: a lower bound of the true worst case, never above the
certificate if the certificate is right (tests/verification/certificates/test_falsify.py).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import casadi as ca
import cma
import numpy as np

from srwnn.numeric.codegen.load import build_controller
from srwnn.numeric.simulate.rollout import LOG_FIELDS
from srwnn.numeric.state import state_layout
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.networks.wavelet import D_MIN, ParameterLayout
from srwnn.symbolic.scenarios.catalog import Scenario
from srwnn.verification.certificates.sampled_claim import ReferenceClass
from srwnn.verification.certificates.weight_sets import srwnn_wavelets

#: Reference shapes: (offset share of P0, w1, w2) in rad/s; each is compiled once.
SHAPES = ((0.0, 0.05, 0.23), (0.6, 0.11, 0.41), (-0.6, 0.07, 0.31), (0.9, 0.3, 0.9),
          (-0.9, 0.17, 0.6), (0.3, 0.5, 1.3))


@dataclass(frozen=True)
class ClassReference:
    """A reference of the class (module docstring), a callable on CasADi time."""

    c0: float
    c1: float
    w1: float
    c2: float
    w2: float

    def __call__(self, t: ca.SX) -> ca.SX:
        return self.c0 + self.c1 * ca.sin(self.w1 * t) + self.c2 * ca.sin(self.w2 * t + 1.0)


def class_reference(shape: tuple[float, float, float], P: tuple[float, float, float]
                    ) -> ClassReference:
    """The largest reference of ``shape`` inside ``|psi_d|, |.'|, |.''| <= P0, P1, P2``."""
    share, w1, w2 = shape
    P0, P1, P2 = P
    c0 = share * P0
    rest = P0 - abs(c0)
    # equal amplitudes c, scaled down until every bound holds
    c = min(rest / 2, P1 / (w1 + w2) if w1 + w2 > 0 else math.inf,
            P2 / (w1 ** 2 + w2 ** 2) if w1 + w2 > 0 else math.inf)
    return ClassReference(c0, c, w1, c, w2)


def _reference_values(ref: ClassReference, t0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t = ca.SX.sym("t")
    psi = ref(t)
    f = ca.Function("r", [t], [psi, ca.jacobian(psi, t)])
    out = f.map(t0.size)(t0[None, :])
    return np.asarray(out[0]).ravel(), np.asarray(out[1]).ravel()


def draw_box(design: Design) -> tuple[np.ndarray, np.ndarray]:
    """The box the SRWNN's initial draw lies in (draw_initial_weights)."""
    lay = ParameterLayout(2, srwnn_wavelets(design))
    lo, hi = -np.ones(lay.size), np.ones(lay.size)
    s = lay.slices
    lo[s["d"]], hi[s["d"]] = D_MIN, 1.0
    lo[s["theta"]] = hi[s["theta"]] = 0.0
    return lo, hi


@dataclass
class Falsification:
    """What the search found: the worst ``|E1|`` (rad) and its run."""

    worst: float
    runs: int
    monte_carlo_worst: float
    cma_worst: float
    cma_evaluations: int
    worst_run: dict[str, object]
    seconds: float = 0.0
    envelope: list[float] | None = None

    def to_dict(self) -> dict[str, object]:
        """Strict-JSON summary (degrees)."""
        return {"worst_observed_deg": math.degrees(self.worst), "runs": self.runs,
                "monte_carlo_worst_deg": math.degrees(self.monte_carlo_worst),
                "cma_worst_deg": math.degrees(self.cma_worst),
                "cma_evaluations": self.cma_evaluations,
                "worst_run": {k: v for k, v in self.worst_run.items() if k not in ("t", "E1")},
                "seconds": self.seconds}


class _Loop:
    """The compiled loop of one reference shape."""

    def __init__(self, design: Design, ref: ClassReference, horizon: float, precision: str,
                 disturbance: bool) -> None:
        self.design, self.ref = design, ref
        sc = Scenario(name="certify-falsify", disturbance=disturbance, horizon=horizon,
                      psi0=0.0, r0=0.0, heading=ref)
        self.ctrl = build_controller(design, sc, precision=precision)
        self.n = sc.n_samples(design.params.T)
        self.layout = state_layout(design)
        self.envelope: np.ndarray | None = None

    def worst(self, A: np.ndarray, t0: float, keep: bool = False
              ) -> tuple[np.ndarray, np.ndarray | None]:
        """``max_t |E1|`` per row of ``A`` started on the reference at ``t0``."""
        psi0, r0 = _reference_values(self.ref, np.array([t0]))
        z0 = np.stack([self.layout.pack(np.array([psi0[0], r0[0]]), a) for a in A])
        t = t0 + np.arange(self.n) * self.design.params.T
        b = self.ctrl.rollout_batch(z0, t, full=True, threads=2)
        E1 = b.LOG[:, LOG_FIELDS.index("E1"), :]
        bad = b.n_finite < self.n
        w = np.abs(E1).max(axis=1)
        w[bad] = np.inf
        self.envelope = np.abs(E1[~bad]).max(axis=0) if (~bad).any() else None
        return w, (E1 if keep else None)


def falsify(design: Design | object, reference_class: object, *, runs: int = 10_000,
            horizon: float = 150.0, precision: str = "double", cma_budget: int = 400,
            seed: int = 0, disturbance: bool = True,
            shapes: tuple[tuple[float, float, float], ...] = SHAPES) -> Falsification:
    """Monte Carlo plus CMA-ES for the largest ``|E1|`` of the compiled loop (module docstring).

    Parameters
    ----------
    runs : int
        Monte Carlo runs (spread over :data:`SHAPES` and random start times).
    cma_budget : int
        CMA-ES evaluations (0: Monte Carlo only).
    shapes : tuple
        Reference shapes (:data:`SHAPES`); each is compiled once.
    """
    t_start = time.perf_counter()
    design = require_design(design)
    P = ReferenceClass.parse(reference_class).to_list()
    if isinstance(runs, bool) or not isinstance(runs, int) or not 1 <= runs <= 10 ** 6:
        raise ValueError(f"runs must be an integer in [1, 1e6], got {runs!r}")
    rng = np.random.default_rng(seed)
    lo, hi = draw_box(design)
    loops = [_Loop(design, class_reference(s, P), horizon, precision, disturbance)
             for s in shapes]
    per = max(1, -(-runs // (len(loops) * 4)))  # at least ``runs`` in all
    best = {"worst": -1.0}
    mc_worst, done = 0.0, 0
    envelope = np.zeros(loops[0].n)
    for k, loop in enumerate(loops):
        for _ in range(4):
            t0 = float(rng.uniform(0, 2000))
            A = lo + (hi - lo) * rng.uniform(size=(per, lo.size))
            w, _ = loop.worst(A, t0)
            if loop.envelope is not None:
                envelope = np.maximum(envelope, loop.envelope)
            done += per
            j = int(np.argmax(w))
            if w[j] > best["worst"]:
                best = {"worst": float(w[j]), "shape": k, "t0": t0, "A0": A[j].tolist()}
            mc_worst = max(mc_worst, float(w[j]))
    cma_worst, evals = 0.0, 0
    if cma_budget > 0:
        span = hi - lo
        free = span > 0

        def to_A(xs: np.ndarray) -> np.ndarray:
            A = np.tile(lo, (len(xs), 1))
            A[:, free] = lo[free] + span[free] / (1 + np.exp(-np.asarray(xs)))
            return A

        loop, t0 = loops[best["shape"]], best["t0"]
        a0 = np.asarray(best["A0"])[free]
        x0 = np.log((a0 - lo[free] + 1e-9) / (hi[free] - a0 + 1e-9))
        es = cma.CMAEvolutionStrategy(x0, 1.0, {"seed": seed + 1, "verbose": -9,
                                                "maxfevals": cma_budget, "popsize": 16})
        while not es.stop():
            xs = es.ask()
            w, _ = loop.worst(to_A(np.array(xs)), t0)
            evals += len(xs)
            es.tell(xs, (-np.minimum(w, 1e6)).tolist())
            j = int(np.argmax(w))
            cma_worst = max(cma_worst, float(w[j]))
            if w[j] > best["worst"]:
                best = {"worst": float(w[j]), "shape": best["shape"], "t0": t0,
                        "A0": to_A(np.array(xs))[j].tolist()}
    loop = loops[best["shape"]]
    _, E1 = loop.worst(np.array([best["A0"]]), best["t0"], keep=True)
    best["t"] = (np.arange(loop.n) * design.params.T).tolist()
    best["E1"] = E1[0].tolist()
    best["reference"] = dict(loop.ref.__dict__)
    return Falsification(best["worst"], done + evals, mc_worst, cma_worst, evals, best,
                         time.perf_counter() - t_start, envelope.tolist())
