"""Invariant sets of the sampled weight updates, and the network-output bound they give.

The sampled certificate (:mod:`sampled`) needs, at every sample, a bound on the SRWNN's output
``Omega_hat`` and on the robust gains ``theta_u_hat``. The SRWNN output is linear in ``a`` and
``w`` (eq. 8: ``Omega_hat = a^T x + sum_j w_j Phi_j``; checked on the graph by
:func:`check_linear_output`) and ``|Phi_j| <= phi_max^N_i`` whatever ``m, d, theta`` and the
memory are, with ``phi_max = max |phi|`` of the mother wavelet (:func:`wavelet_maxima`). So
only ``a``, ``w`` and ``theta_u_hat`` need bounds. Each update is one Euler step over T
(:func:`srwnn.symbolic.laws.adaptation.sampled_update`); the sets below hold for that step,
given ``|E2| <= E2_max`` and the state bounds of the certificate (a fixed point the
certificate iterates to):

- weights frozen (``lambda1 = 0``): the draw's box, ``|a_i|, |w_j| <= 1``
  (:func:`srwnn.symbolic.networks.wavelet.draw_initial_weights`);
- ``sigma``: ``a_i+ = (1 - c) a_i + T lambda1 x_i E2`` with ``c = T lambda1 sigma1`` in
  (0, 1), so ``[-R, R]`` with ``R = max(1, max|x_i E2| / sigma1)`` is invariant (and the same
  for ``w_j`` with ``Phi_j``); ``e``: the leakage is ``sigma1 |E2| a``, the same ``R``;
- ``projection``: the ball ``||(a, m, theta, w)|| <= rho`` of
  :func:`srwnn.symbolic.laws.modifications.smooth_projection`, ``rho = max(M_A, R_draw)``.
  The operator keeps the ball invariant in continuous time only: an Euler step tangent to the
  sphere grows ``||A||^2`` by ``T^2 ||A_dot||^2``, and float rounding adds ``eps_A`` per
  step. So the set holds over a stated horizon ``H``: ``rho_H = max(rho, M_A + T Y)
  + (H / T) (T^2 Y^2 / (2 M_A) + eps_A)``, ``Y >= ||A_dot||`` (:func:`gradient_norm_bound`);
- ``theta_u_hat`` (paper's law, rate ``lambda2 |E2| Lambda_u >= 0``, start 0): projection:
  ``[0, theta_max + T lambda2 E2_max Lambda_max]`` (inside: at most one step past
  ``theta_max``; past it the projected rate points inward); sigma: ``[0, E2_max Lambda_max /
  sigma2]``; e: ``[0, Lambda_max / sigma2]``; ``lambda2 = 0``: ``{0}``. The paper's law and
  the dead zone have no invariant set (eq. 26 never decreases ``theta_u_hat``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.design import Design
from srwnn.symbolic.laws.modifications.projection import PROJECTION_D_MIN, PROJECTION_EPS
from srwnn.symbolic.networks.wavelet import D_MIN, ParameterLayout, mother_wavelet
from srwnn.verification.certificates import affine as aa

#: Where the certificate's bisection of the mother wavelet stops; beyond it |phi|, |phi'|,
#: |z phi'| and |z^2 phi| are below 520 e^-32 (each is |p(z)| e^-z^2/2 with p of degree <= 3
#: and |p(z)| <= 520 at |z| = 8, decreasing in |z| past |z| = 2).
WAVELET_SPAN = 8.0


def wavelet_maxima(n: int = 4096) -> dict[str, float]:
    """Rigorous upper bounds of ``|phi|``, ``|phi'|``, ``|z phi'|`` and ``|z^2 phi|`` (key
    ``z3_phi``: ``|z|^3 e^(-z^2/2)``) of the mother wavelet.

    ``phi'`` is CasADi's derivative of :func:`mother_wavelet`; the maxima are affine enclosures
    over ``n`` pieces of ``[-8, 8]`` (the tails are smaller, :data:`WAVELET_SPAN`).
    """
    z = ca.SX.sym("z")
    phi = mother_wavelet(z)
    dphi = ca.jacobian(phi, z)
    f = ca.Function("phi", [z], [phi, dphi, z * dphi, z * z * phi])
    edges = np.linspace(-WAVELET_SPAN, WAVELET_SPAN, n + 1)
    zin = aa.from_box(edges[:-1], edges[1:], 1, 0)
    outs = aa.evaluate(f, [[zin]])
    tail = 520 * math.exp(-WAVELET_SPAN ** 2 / 2)
    names = ("phi", "dphi", "z_dphi", "z3_phi")
    return {k: float(max(np.abs(o[0].lo).max(), np.abs(o[0].hi).max(), tail))
            for k, o in zip(names, outs, strict=True)}


def check_linear_output(design: Design) -> bool:
    """Whether the network output is ``a^T x + w^T Phi`` (linear in ``a`` and ``w``, with
    ``d y / d a`` the network input), read off the design's own network graph."""
    net = design.approximator
    f = net.function
    x, mem, A = f.sx_in()
    y = f(x, mem, A)[0]
    lay = ParameterLayout(net.n_inputs, (net.n_A - net.n_inputs) // (3 * net.n_inputs + 1))
    if lay.size != net.n_A:
        return False
    s = lay.slices
    lin = ca.vertcat(A[s["a"]], A[s["w"]])
    jac = ca.jacobian(y, lin)
    return (not ca.depends_on(jac, lin)) and ca.is_equal(
        ca.simplify(ca.jacobian(y, A[s["a"]]).T - x), ca.SX.zeros(net.n_inputs, 1))


# ---- the design's properties the certificate reads (one place to adapt to issue 15's API) --

def modification_of(design: Design) -> tuple[str, dict[str, float]]:
    """The design's robust modification: its name and the settings the sets read (sigma1,
    sigma2, weight_bound, theta_u_max; 0 where the modification has none)."""
    mod = design.modification
    names = ("sigma1", "sigma2", "weight_bound", "theta_u_max")
    return mod.name, {k: float(getattr(mod, k, 0.0)) for k in names}


def srwnn_wavelets(design: Design) -> int | None:
    """N_w of the design's SRWNN, or ``None`` for another approximator."""
    app = design.approximator
    return int(app.options["n_wavelets"]) if app.family == "srwnn" else None


def gradient_mode(design: Design) -> str:
    """``"truncated"`` or ``"recurrent"``."""
    return str(design.approximator.gradient)


def draw_radius(layout: ParameterLayout) -> float:
    """``max ||(a, m, theta, w)||`` over the draw (``a, m, w`` in [-1, 1], ``theta = 0``)."""
    return math.sqrt(layout.n_inputs + layout.n_pairs + layout.n_wavelets)


@dataclass(frozen=True)
class WeightSet:
    """Bounds of the weights valid at every sample of the claim.

    Attributes
    ----------
    kind : {"box", "ball"}
        ``box``: ``|a_i| <= a_max[i]``, ``|w_j| <= w_max``; ``ball``: ``||(a, m, theta, w)||
        <= radius``.
    a_max : tuple of float
    w_max : float
    radius : float
    theta_u_max : tuple of float
        ``0 <= theta_u_hat_i <= theta_u_max[i]``.
    d_min : float
        Lower bound of the dilations (used by the rounding box).
    horizon : float or None
        Seconds over which the set holds (``None``: for ever).
    reason : str
        How it was obtained.
    entries_max : float
        Bound of every weight entry but the dilations (``a, m, theta, w``), for the rounding
        analysis' box.
    rounding_box_proved : bool
        Whether ``entries_max`` and ``d_min`` are proved (the sigma and e boxes bound ``a``
        and ``w`` only: there ``m``, ``theta`` and ``d`` are assumed within the draw's
        range, stated in the claim).
    """

    kind: str
    a_max: tuple[float, ...]
    w_max: float
    radius: float
    theta_u_max: tuple[float, float, float]
    d_min: float
    horizon: float | None
    reason: str
    entries_max: float = 1.0
    rounding_box_proved: bool = True

    def omega_bound(self, x_abs: list[np.ndarray], phi_max: float, n_inputs: int,
                    n_wavelets: int) -> np.ndarray:
        """``max |Omega_hat|`` given ``|x_i| <= x_abs[i]`` (one array per input)."""
        phi = phi_max ** n_inputs
        if self.kind == "ball":
            s = sum(v * v for v in x_abs) + n_wavelets * phi * phi
            return self.radius * np.sqrt(s) * aa.UP
        return (sum(a * v for a, v in zip(self.a_max, x_abs, strict=True))
                + n_wavelets * self.w_max * phi) * aa.UP

    @property
    def weights_max(self) -> float:
        """The largest weight magnitude the set allows (the ``weights_max`` figure)."""
        return self.radius if self.kind == "ball" else max(*self.a_max, self.w_max)

    def to_dict(self) -> dict[str, object]:
        """Strict-JSON form."""
        return {"kind": self.kind, "a_max": list(self.a_max), "w_max": self.w_max,
                "radius": self.radius, "theta_u_max": list(self.theta_u_max),
                "d_min": self.d_min, "horizon_s": self.horizon, "reason": self.reason,
                "entries_max": self.entries_max,
                "rounding_box_proved": self.rounding_box_proved}


def gradient_norm_bound(x_abs: float, phi: dict[str, float], layout: ParameterLayout,
                        w_norm: float, mem_max: float, d_min: float) -> float:
    """``||d Omega_hat / d A||`` bound of the SRWNN for ``||w|| <= w_norm``, ``d >= d_min``.

    By the chain rule of eqs. (6)-(8): ``d/dm_jk = -w_j Phi_j' / d_jk`` etc., each within
    ``|w_j| phi_max^(N_i - 1) max(|phi'|, |z phi'|, |mem phi'|) / d_min``; a test compares it
    with CasADi's gradient at random points.
    """
    ni, nw = layout.n_inputs, layout.n_wavelets
    rest = phi["phi"] ** (ni - 1)
    per = (phi["dphi"] ** 2 + phi["z_dphi"] ** 2 + (mem_max * phi["dphi"]) ** 2) * ni
    return math.sqrt(x_abs ** 2 + nw * phi["phi"] ** (2 * ni)
                     + (w_norm * rest / d_min) ** 2 * per) * (1 + 1e-12)


def drift_set(design: object, e2_max: float, x_abs: tuple[float, float], lam_max: np.ndarray,
              phi: dict[str, float], horizon: float, unit_roundoff: float) -> WeightSet | None:
    """The weights' reach over ``horizon`` from their rate bound, for any modification.

    ``|a_i(t) - a_i(0)| <= t (lambda1 |x_i| E2_max + c)``, ``|w_j(t) - w_j(0)| <= t
    (lambda1 phi_max^2 E2_max + c)`` with ``c`` the modification's change of the rate: 0 for
    ``none`` and the dead zone (``kappa <= 1``), the leakage ``lambda1 sigma1 R`` (sigma; times
    ``E2_max`` for e), the projection's ``f (y^T u) u / ||u||^2`` (at most ``||y||``,
    :func:`gradient_norm_bound`); plus ``4 u R`` per step for the float update
    ``fl(A + fl(T A_dot))``. ``theta_u_hat`` grows at most at ``lambda2 E2_max Lambda_max``.
    ``None`` if the leakage term would not close (``horizon lambda1 sigma1 >= 1``).
    """
    p = design.params
    mod, ms = modification_of(design)
    lay = ParameterLayout(2, srwnn_wavelets(design))
    l1, T = p.lambda1, p.T
    steps = horizon / T
    phi2 = phi["phi"] ** 2
    rate_a = [l1 * xi * e2_max for xi in x_abs]
    rate_w = l1 * phi2 * e2_max
    leak = {"sigma": l1 * ms["sigma1"], "e": l1 * ms["sigma1"] * e2_max}.get(mod, 0.0)
    extra = 0.0
    if mod == "projection":
        # the projection's correction -c u (c >= 0, u = A without d) pulls each a_i and w_j
        # towards 0, so it cannot raise |a_i|, |w_j| as long as T c <= 1; c <= f ||y|| / ||u||
        # with ||u|| >= the inner radius where f > 0, f at most its value on the ball
        ball = invariant_set(design, e2_max, x_abs, lam_max, phi, horizon)
        if ball is None or ball.kind != "ball":
            return None
        h = ms["weight_bound"]
        f_max = max(((1 + PROJECTION_EPS) * ball.radius ** 2 - h * h)
                    / (PROJECTION_EPS * h * h), 0.0)
        y = l1 * e2_max * gradient_norm_bound(math.hypot(*x_abs), phi, lay, ball.radius,
                                               phi["phi"], PROJECTION_D_MIN / 2)
        if T * f_max * y / (h / math.sqrt(1 + PROJECTION_EPS)) > 1:
            return None
        entries, d_lo, proved = ball.radius, ball.d_min, True
    else:
        # m, theta, d drift at most H lambda1 E2_max ||g|| in all (d kept above D_MIN / 2)
        whole = horizon * l1 * e2_max * gradient_norm_bound(
            math.hypot(*x_abs), phi, lay, math.sqrt(srwnn_wavelets(design)) * 1.5, phi["phi"],
            D_MIN / 2)
        proved = whole < D_MIN / 2
        entries, d_lo = 1.0 + whole, (D_MIN - whole if proved else PROJECTION_D_MIN)
    # R = 1 + H (rate + leak R + extra) + steps 4 u (R + T rate)  =>  solve for R
    denom = 1 - horizon * leak - steps * 4 * unit_roundoff
    if denom <= 0:
        return None

    def reach(rate: float) -> float:
        return (1 + horizon * (rate + extra) + steps * 4 * unit_roundoff * T * rate) / denom

    a = tuple(reach(r) for r in rate_a)
    w = reach(rate_w)
    theta = tuple(float(v) for v in horizon * p.lambda2 * e2_max * np.asarray(lam_max))
    if mod == "projection" and p.lambda2 > 0:
        theta = tuple(min(t, ms["theta_u_max"] + T * p.lambda2 * e2_max * lm)
                      for t, lm in zip(theta, lam_max, strict=True))
    return WeightSet("box", a, w, math.hypot(*a, w), theta, d_lo, horizon,
                     f"rate-limited drift of the weights from their draw over {horizon:g} s",
                     max(entries, *a, w), proved)


def weight_set(design: object, e2_max: float, x_abs: tuple[float, float], lam_max: np.ndarray,
               phi: dict[str, float], horizon: float, eps_A: float = 0.0,
               unit_roundoff: float = 2.0 ** -53) -> WeightSet | None:
    """The tighter of the invariant set (:func:`invariant_set`) and the drift set
    (:func:`drift_set`, which holds over ``horizon`` only); ``None`` if neither exists."""
    inv = invariant_set(design, e2_max, x_abs, lam_max, phi, horizon, eps_A)
    if design.params.lambda1 == 0:
        return inv
    drift = drift_set(design, e2_max, x_abs, lam_max, phi, horizon, unit_roundoff)
    if inv is None or (drift is not None and _size(drift, x_abs, phi) < _size(inv, x_abs,
                                                                               phi)):
        return drift
    return inv


def _size(ws: WeightSet, x_abs: tuple[float, float], phi: dict[str, float]) -> float:
    """The network-output bound a set gives at the state bound (to compare two sets)."""
    return float(ws.omega_bound([np.array([x]) for x in x_abs], phi["phi"], 2, 1)[0]
                 + sum(ws.theta_u_max))


def invariant_set(design: object, e2_max: float, x_abs: tuple[float, float],
                  lam_max: np.ndarray, phi: dict[str, float], horizon: float,
                  eps_A: float = 0.0) -> WeightSet | None:
    """The invariant set of the design's weight updates (module docstring), or ``None``.

    Parameters
    ----------
    e2_max : float
        ``|E2|`` bound at the samples.
    x_abs : (float, float)
        ``|psi|``, ``|r|`` bounds at the samples.
    lam_max : array of 3
        Bounds of ``Lambda_u = [1, |psi|, |r|]``.
    horizon : float
        The claim's horizon for the projection's ball (seconds).
    eps_A : float
        Rounding of one weight update (norm), folded into the ball's growth.
    """
    p = design.params
    mod, ms = modification_of(design)
    lay = ParameterLayout(2, srwnn_wavelets(design))
    lam_max = np.asarray(lam_max, dtype=float)
    l1, l2, T = p.lambda1, p.lambda2, p.T
    if l2 == 0:
        theta = (0.0, 0.0, 0.0)
    elif mod == "projection":
        theta = tuple(float(v) for v in ms["theta_u_max"] + T * l2 * e2_max * lam_max)
    elif mod == "sigma" and ms["sigma2"] > 0 and T * l2 * ms["sigma2"] < 1:
        theta = tuple(float(v) for v in e2_max * lam_max / ms["sigma2"])
    elif mod == "e" and ms["sigma2"] > 0 and T * l2 * ms["sigma2"] * e2_max < 1:
        theta = tuple(float(v) for v in lam_max / ms["sigma2"])
    else:
        return None
    theta = tuple(v * (1 + 1e-9) for v in theta)
    phi_n = phi["phi"] ** 2
    if l1 == 0:
        return WeightSet("box", (1.0, 1.0), 1.0, draw_radius(lay), theta, D_MIN, None,
                         "lambda1 = 0: the weights keep their draw", 1.0, True)
    if mod in ("sigma", "e") and ms["sigma1"] > 0:
        c = T * l1 * ms["sigma1"] * (1 if mod == "sigma" else e2_max)
        if not 0 < c < 1:
            return None
        scale = e2_max if mod == "sigma" else 1.0
        a = tuple(max(1.0, xi * scale / ms["sigma1"]) * (1 + 1e-9) for xi in x_abs)
        w = max(1.0, phi_n * scale / ms["sigma1"]) * (1 + 1e-9)
        return WeightSet("box", a, w, math.hypot(*a, w), theta, PROJECTION_D_MIN, None,
                         f"{mod}-modification: leakage c = {c:.3g} per step",
                         max(*a, w), False)
    if mod != "projection":
        return None
    h = ms["weight_bound"]
    rho0 = max(h, draw_radius(lay))
    d_lo = PROJECTION_D_MIN / 2
    Y = l1 * e2_max * gradient_norm_bound(math.hypot(*x_abs), phi, lay, rho0 * 1.5,
                                           phi["phi"], d_lo)
    if T * Y > PROJECTION_D_MIN / 2:  # the dilations' interval would not keep d >= d_lo
        return None
    n = horizon / T
    rho = max(rho0, h + T * Y) + n * (T * T * Y * Y / (2 * h) + eps_A)
    if rho > 1.5 * rho0:
        return None
    return WeightSet("ball", (rho, rho), rho, rho, theta, d_lo, horizon,
                     f"projection ball M_A = {h:g}, draw radius {draw_radius(lay):.3g}, "
                     f"grown by the Euler step and rounding over {horizon:g} s to {rho:.4g}",
                     rho, True)
