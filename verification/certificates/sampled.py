"""The certificate of the sampled, saturated closed loop as generated (issue 16).

**Claim.** For every run that starts on the reference (``psi(0) = psi_d(0)``, ``r(0) =
psi_d_dot(0)``, so ``E1 = E2 = 0``), with initial weights in the set the design's draw comes
from, every reference with ``|psi_d| <= P0``, ``|psi_d_dot| <= P1``, ``|psi_d_ddot| <= P2`` and
every disturbance within the design's bound, ``|E1| <= E1_max`` and ``|E2| <= E2_max`` at
every sample from ``T_s = 0`` on (over the weight set's horizon where it has one).

**Method: set-oriented reachability (cell mapping) with affine arithmetic.** The loop is
reduced to ``(E1, E2)`` at the samples; everything else is a bounded parameter at each
sample: ``psi_d``, ``psi_d_dot`` and ``psi_d_ddot`` (any values in the class, and any
``psi_d_ddot`` course within a period), the network output (bounded over the weights'
invariant set, :mod:`weight_sets`), ``theta_u_hat``, and the disturbance. One sample maps a
cell of a grid over ``(E1, E2)`` to an enclosure of all its successors:

1. the command: the design's law graph (:func:`law_function`, the builder of the C's step;
   :func:`check_law_is_step` checks it equals the generated step's ``delta``), saturation
   included, in affine arithmetic over the cell and the parameters; plus the rounding bound
   of the C step's ``delta`` in the chosen precision (:mod:`rounding_affine`);
2. the plant over the period with that command held: :mod:`flow_enclosure` (exact ODE);
3. the next ``E1, E2``: the law graph's own error outputs at the next sample.

Cells reached from the start cell form an invariant set once no new cell is hit (a fixed
point); a successor outside the grid means "not proved" there, and the grid grows. Why this
method: the reduced state is 2-D, so a grid resolves the saturation and the drag without a
Lyapunov function to guess, and the affine forms keep the cancellations (``psi_d_dot`` enters
``r`` and ``E1_dot`` with opposite signs) that intervals would lose.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.numeric.codegen.precision import UNIT_ROUNDOFF, check_precision
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.control_law import backstepping_law
from srwnn.symbolic.laws.law import require_heading_law
from srwnn.symbolic.laws.structures import DEFAULT_LAW
from srwnn.symbolic.networks.wavelet import ParameterLayout
from srwnn.symbolic.plants.disturbance import PaperDisturbance
from srwnn.verification.certificates import affine as aa
from srwnn.verification.certificates.flow_enclosure import enclose, yaw_flow
from srwnn.verification.certificates.rounding_affine import delta_rounding
from srwnn.verification.certificates.sampled_claim import (
    DEFAULT_HORIZON,
    ReferenceClass,
    SampledCertificate,
)
from srwnn.verification.certificates.weight_sets import (
    WeightSet,
    check_linear_output,
    gradient_mode,
    modification_of,
    srwnn_wavelets,
    wavelet_maxima,
    weight_set,
)

#: Noise symbols of the one-sample map (then one per flow substep).
_E1, _E2, _V, _PD, _ACC = range(5)
_N_FIXED = 5

def law_function(design: Design) -> ca.Function:
    """The design's eq. (24) with the network output and ``theta_u_hat`` as inputs.

    Built with :func:`srwnn.symbolic.laws.control_law.backstepping_law`, the builder of the
    generated step; ``(x, ref, omega_hat, theta_u) -> (delta, E1, E2)``.
    """
    p = design.params
    x, ref, om, th = (ca.SX.sym("x", 2), ca.SX.sym("ref", 3), ca.SX.sym("omega_hat"),
                      ca.SX.sym("theta_u", 3))
    law = backstepping_law(x, ref, om, th, k1=p.k1, k2=p.k2, beta=p.beta,
                           F_bar=design.plant.nominal_F(x), B_bar=design.plant.nominal_B(x),
                           delta_max=p.delta_max, wrap=design.plant.wrap_heading)
    return ca.Function("law", [x, ref, om, th], [law.delta, law.E1, law.E2],
                       ["x", "ref", "omega_hat", "theta_u"], ["delta", "E1", "E2"])


def not_covered(design: Design) -> str:
    """``""`` if the one-sample map is the design's loop, else why it is not.

    The map is eq. (24) on ``(E1, E2)`` with the network a function of ``[psi, r]`` and the
    reference: a law structure of its own (its command filter or integral is a state the
    map does not carry) or a controller state or measured extra the network reads (the
    kept rudder command, the sway velocity) is outside it.
    """
    if design.law.name != DEFAULT_LAW:
        return (f"the sampled certificate is of eq. (24)'s loop on (E1, E2); this design "
                f"runs the {design.law.title}, whose states {', '.join(design.law.states)} "
                "the one-sample map does not carry")
    extra = design.approximator.measures
    if extra:
        return (f"the sampled certificate's network is a function of [psi, r] and the "
                f"reference; this design's input map also reads {', '.join(extra)}")
    return ""


def check_law_is_step(design: Design, n: int = 200, seed: int = 0) -> float:
    """Largest ``|law(x, ref, network(x, mem, A), theta) - step(x, ref, A, mem, theta)|``.

    At ``n`` random points; the certificate is refused unless it is below ``1e-12``: the law
    it analyses is the generated step's command.
    """
    step = controller_step_function(design)
    law = law_function(design)
    net = design.approximator
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(n):
        x, ref = rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 3)
        A = rng.uniform(-1, 1, net.n_A)
        nw = srwnn_wavelets(design)
        A[ParameterLayout(2, nw).slices["d"]] = rng.uniform(0.1, 1, 2 * nw)
        mem, th = rng.uniform(-0.6, 0.6, net.n_mem), rng.uniform(0, 1, 3)
        om = float(net.function(net.inputs(ca.DM(x), ca.DM(ref)), mem, A)[0])
        worst = max(worst, abs(float(law(x, ref, om, th)[0]) - float(
            step(x, ref, A, mem, th)[0])))
    return worst


def disturbance_bound(design: Design, given: tuple[float, float] | None = None
                      ) -> tuple[float, float]:
    """``(D0, D1)`` with ``|d| <= D0 + D1 |r|`` for the design's disturbance.

    The paper's ``r sin(omega t)``: ``(0, 1)``; none: ``(0, 0)``; any other must be ``given``.
    """
    if given is not None:
        vals = tuple(float(v) for v in given)
        if len(vals) != 2 or not all(math.isfinite(v) and v >= 0 for v in vals):
            raise ValueError(f"disturbance_bound must be two numbers >= 0, got {given!r}")
        return vals
    if design.disturbance is None:
        return (0.0, 0.0)
    if isinstance(design.disturbance, PaperDisturbance):
        return (0.0, 1.0)
    raise ValueError(f"disturbance_bound must be given for disturbance {design.disturbance!r}"
                     " (|d| <= D0 + D1 |r|)")


@dataclass
class _Map:
    """The vectorised one-sample map of a design, reference class and parameter bounds."""

    design: Design
    ref: ReferenceClass
    law: ca.Function
    flow: object
    dist: tuple[float, float]
    substeps: int

    def image(self, e1: tuple[np.ndarray, np.ndarray], e2: tuple[np.ndarray, np.ndarray],
              ws: WeightSet, phi_max: float, delta_err: float) -> dict[str, np.ndarray]:
        """Enclosures of ``E1, E2`` one sample after each cell, and the cells' signal bounds."""
        p, R = self.design.params, self.ref
        n = e1[0].size
        _K = _N_FIXED + self.substeps
        full = np.ones(n)
        E1 = aa.from_box(*e1, _K, _E1)
        E2 = aa.from_box(*e2, _K, _E2)
        v0 = aa.from_box(-R.P1 * full, R.P1 * full, _K, _V)
        pd = aa.from_box(-R.P0 * full, R.P0 * full, _K, _PD)
        acc = aa.from_box(-R.P2 * full, R.P2 * full, _K, _ACC)
        r0 = aa.add(aa.sub(E2, aa.scale(E1, p.k1)), v0)  # E2 = r - s, s = -K1 E1 + psi_d_dot
        psi = aa.add(pd, E1)
        x_abs = [np.maximum(np.abs(psi.lo), np.abs(psi.hi)),
                 np.maximum(np.abs(r0.lo), np.abs(r0.hi))]
        om_b = ws.omega_bound(x_abs, phi_max, 2, srwnn_wavelets(self.design))
        om = aa.from_box(-om_b, om_b, _K, None)
        th = [aa.from_box(0 * full, t * full, _K, None) for t in ws.theta_u_max]
        (delta,), _, _ = aa.evaluate(self.law, [[psi, r0], [pd, v0, acc], [om], th])
        delta = aa.widen(delta, delta_err)
        rT, integral, r_abs = enclose(self.flow, r0, delta, p.T, self.substeps, self.dist,
                                      symbols=_N_FIXED)
        psiT = aa.add(psi, integral)
        pdT = aa.widen(aa.add(pd, aa.scale(v0, p.T)), R.P2 * p.T ** 2 / 2)
        vT = aa.widen(v0, R.P2 * p.T)
        _, (E1n,), (E2n,) = aa.evaluate(self.law, [[psiT, rT], [pdT, vT, acc], [om], th])
        return {"E1": (E1n.lo, E1n.hi), "E2": (E2n.lo, E2n.hi), "psi": x_abs[0],
                "r": np.maximum(x_abs[1], r_abs), "delta": (delta.lo, delta.hi)}


def _reach(mp: _Map, edges1: np.ndarray, edges2: np.ndarray, ws: WeightSet, phi_max: float,
           derr: float) -> tuple[np.ndarray, bool, dict[str, float]]:
    """Cells reached from the cells holding ``E = 0`` under the one-sample map.

    Images are computed only for the cells reached (one vectorised batch per generation of
    the search). Returns the reached mask, whether every reached cell's image stays inside
    the grid, and the largest ``|r|`` and ``|delta|`` seen in the reached cells.
    """
    n1, n2 = edges1.size - 1, edges2.size - 1
    reached = np.zeros(n1 * n2, bool)
    z1, z2 = n1 // 2, n2 // 2
    frontier = np.array([(z1 - 1) * n2 + z2 - 1, (z1 - 1) * n2 + z2, z1 * n2 + z2 - 1,
                         z1 * n2 + z2])
    reached[frontier] = True
    seen = {"r_max": 0.0, "delta_max": 0.0}
    while frontier.size:
        i1, i2 = np.divmod(frontier, n2)
        with np.errstate(all="ignore"):
            img = mp.image((edges1[i1], edges1[i1 + 1]), (edges2[i2], edges2[i2 + 1]), ws,
                           phi_max, derr)
        (a_lo, a_hi), (b_lo, b_hi) = img["E1"], img["E2"]
        inside = (a_lo >= edges1[0]) & (a_hi <= edges1[-1]) & (b_lo >= edges2[0]) & (
            b_hi <= edges2[-1])
        seen["r_max"] = max(seen["r_max"], float(np.max(img["r"])))
        seen["delta_max"] = max(seen["delta_max"], float(np.max(np.maximum(
            np.abs(img["delta"][0]), np.abs(img["delta"][1])))))
        if not inside.all():
            return reached, False, seen
        lo1 = np.searchsorted(edges1, a_lo, side="right") - 1
        hi1 = np.searchsorted(edges1, a_hi, side="left") - 1
        lo2 = np.searchsorted(edges2, b_lo, side="right") - 1
        hi2 = np.searchsorted(edges2, b_hi, side="left") - 1
        new = []
        for a, b, u, v in zip(np.maximum(lo1, 0), np.minimum(hi1, n1 - 1),
                              np.maximum(lo2, 0), np.minimum(hi2, n2 - 1), strict=True):
            block = (np.arange(a, b + 1)[:, None] * n2 + np.arange(u, v + 1)[None, :]).ravel()
            fresh = block[~reached[block]]
            reached[fresh] = True
            new.append(fresh)
        frontier = np.concatenate(new) if new else np.array([], int)
    return reached, True, seen


def _grid(L1: float, L2: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    return np.linspace(-L1, L1, n + 1), np.linspace(-L2, L2, n + 1)


def _cells(edges1: np.ndarray, edges2: np.ndarray) -> tuple[tuple, tuple]:
    n2 = edges2.size - 1
    i1, i2 = np.divmod(np.arange((edges1.size - 1) * n2), n2)
    return (edges1[i1], edges1[i1 + 1]), (edges2[i2], edges2[i2 + 1])


def certify(design: Design | object = None, reference_class: object = "0.2,0.05,0.02", *,
            precision: str = "double", quick: bool = False, horizon: float = DEFAULT_HORIZON,
            disturbance_limits: tuple[float, float] | None = None, cells: int | None = None,
            substeps: int | None = None) -> SampledCertificate:
    """Prove an invariant set of ``(E1, E2)`` of the sampled loop (module docstring).

    Parameters
    ----------
    design : Design
    reference_class : ReferenceClass or "P0,P1,P2"
    precision : {"double", "single"}
        The C's arithmetic whose rounding of ``delta`` is folded in.
    quick : bool
        A coarse grid (48 x 48, 4 substeps) for tests; 128 x 128 and 8 substeps otherwise.
    horizon : float
        Horizon (s) of a weight set that needs one (projection).
    disturbance_limits : (D0, D1), optional
        ``|d| <= D0 + D1 |r|`` for a disturbance other than the paper's.

    Returns
    -------
    SampledCertificate
        ``proved`` False with the reason when a step of the proof does not close.
    """
    t0 = time.perf_counter()
    design = require_design(design)
    require_heading_law(design, "certify")
    precision = check_precision(precision)
    ref = ReferenceClass.parse(reference_class)
    if not (isinstance(horizon, (int, float)) and math.isfinite(horizon) and horizon > 0):
        raise ValueError(f"horizon must be a positive number of seconds, got {horizon!r}")
    dist = disturbance_bound(design, disturbance_limits)
    p = design.params
    desc = {"fingerprint": _fingerprint(design), "name": design.name,
            "modification": modification_of(design)[0], "delta_max": p.delta_max}

    def result(proved: bool, reason: str, **kw: object) -> SampledCertificate:
        base = dict(E1_max=None, E2_max=None, weights=None, delta_rounding=float("nan"),
                    law_check=float("nan"))
        base.update(kw)
        return SampledCertificate(desc, ref, precision, proved, seconds=time.perf_counter()
                                  - t0, reason=reason, disturbance=dist, **base)

    uncovered = not_covered(design)
    if uncovered:
        return result(False, uncovered)
    flow = yaw_flow(design.plant)
    n = cells or (64 if quick else 192)
    mp = _Map(design, ref, law_function(design), flow, dist, substeps or (6 if quick else 8))
    if (srwnn_wavelets(design) is None or gradient_mode(design) != "truncated"
            or not check_linear_output(design)):
        return result(False, "the sampled certificate covers the SRWNN with the truncated "
                      "gradient (its output bound uses eq. 8's structure)")
    law_err = check_law_is_step(design, n=40 if quick else 200)
    if not law_err < 1e-12:
        return result(False, f"the law graph differs from the generated step by {law_err:.3g}",
                      law_check=law_err)
    phi = wavelet_maxima(1024 if quick else 4096)
    e1m, e2m = 0.05, 0.2
    L1, L2 = 0.25, 1.0
    ws_used: WeightSet | None = None
    derr = float("nan")
    for _outer in range(10):
        xa = (ref.P0 + e1m, ref.P1 + e2m + p.k1 * e1m)
        ws = weight_set(design, e2m, xa, np.array([1.0, xa[0], xa[1]]), phi, horizon,
                        unit_roundoff=UNIT_ROUNDOFF[precision])
        if ws is None:
            return result(False, f"no invariant set of the weights for modification "
                          f"{modification_of(design)[0]!r} at these gains (|E2| <= {e2m:.3g} "
                          "assumed)",
                          law_check=law_err)
        ws_used = _cover(ws_used, ws)
        with np.errstate(all="ignore"):
            derr = delta_rounding(design, precision, ref, xa, ws_used, phi["phi"])
        if not math.isfinite(derr):
            return result(False, "no finite rounding bound of delta over the certified box",
                          weights=ws_used, law_check=law_err)
        out = _closed_set(mp, n, L1, L2, ws_used, phi["phi"], derr)
        if out is None:
            return result(False, "the reachable set leaves a grid of |E1| <= "
                          "4 rad: no invariant set found (the loop may diverge)",
                          weights=ws_used, delta_rounding=derr, law_check=law_err)
        E1_max, E2_max, L1, L2, cells_out, info = out
        if E1_max <= e1m and E2_max <= e2m:
            return result(True, "the reachable cells close under the one-sample map",
                          E1_max=E1_max, E2_max=E2_max, weights=ws_used, delta_rounding=derr,
                          law_check=law_err, cells=cells_out, grid=info)
        e1m, e2m = max(E1_max, e1m) * 1.05, max(E2_max, e2m) * 1.05
    return result(False, "the weight set and the error bounds did not reach a fixed point",
                  weights=ws_used, delta_rounding=derr, law_check=law_err)


def _closed_set(mp: _Map, n: int, L1: float, L2: float, ws: WeightSet, phi_max: float,
                derr: float) -> tuple | None:
    """The reached cells on an ``n x n`` grid over ``|E1| <= L1``, ``|E2| <= L2``.

    While an image leaves the grid it grows (four times, up to |E1| <= 4 rad); once it closes, the
    grid is laid again on 1.2 times the set found (finer cells, a tighter set) while that
    gains more than 2 %. ``None`` if it never closes.
    """
    best = None
    for _ in range(14):
        edges1, edges2 = _grid(L1, L2, n)
        reached, closed, seen = _reach(mp, edges1, edges2, ws, phi_max, derr)
        if not closed:
            if best is not None:
                return best
            L1, L2 = 4 * L1, 4 * L2
            if L1 > 8:
                return None
            continue
        c1, c2 = _cells(edges1, edges2)
        E1_max = float(max(np.abs(c1[0][reached]).max(), np.abs(c1[1][reached]).max()))
        E2_max = float(max(np.abs(c2[0][reached]).max(), np.abs(c2[1][reached]).max()))
        cells = np.stack([c1[0][reached], c1[1][reached], c2[0][reached], c2[1][reached]],
                         axis=1)
        info = {"cells_per_side": n, "reached": int(reached.sum()), "E1_span": L1,
                "E2_span": L2, "substeps": mp.substeps, **seen}
        if best is not None and E1_max > 0.98 * best[0] and E2_max > 0.98 * best[1]:
            return best if best[0] <= E1_max else (E1_max, E2_max, L1, L2, cells, info)
        if best is None or E1_max <= best[0]:
            best = (E1_max, E2_max, L1, L2, cells, info)
        L1, L2 = 1.2 * E1_max, 1.2 * E2_max
    return best


def _cover(old: WeightSet | None, new: WeightSet) -> WeightSet:
    """``new``, enlarged to contain ``old`` (the fixed-point iteration only grows sets)."""
    if old is None or old.kind != new.kind:
        return new
    return WeightSet(new.kind, tuple(max(a, b) for a, b in zip(old.a_max, new.a_max,
                                                               strict=True)),
                     max(old.w_max, new.w_max), max(old.radius, new.radius),
                     tuple(max(a, b) for a, b in zip(old.theta_u_max, new.theta_u_max,
                                                     strict=True)),
                     min(old.d_min, new.d_min), new.horizon, new.reason,
                     max(old.entries_max, new.entries_max),
                     old.rounding_box_proved and new.rounding_box_proved)


def _fingerprint(design: Design) -> str:
    fp = getattr(design, "fingerprint", None)
    if callable(fp):
        return str(fp())
    import hashlib
    import json

    return hashlib.sha256(json.dumps(design.describe(), sort_keys=True, default=str)
                          .encode()).hexdigest()
