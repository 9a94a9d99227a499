"""Command-filtered backstepping (Farrell, Polycarpou, Sharma and Dong, 2009).

J. A. Farrell, M. Polycarpou, M. Sharma and W. Dong, "Command filtered backstepping", IEEE
Transactions on Automatic Control 54(6), 1391-1395, 2009. For the yaw loop
``psi_dot = r``, ``r_dot = F_bar + B_bar delta + Omega`` (eq. 11):

- the virtual control ``alpha1 = -K1 z1 + psi_d_dot`` (eq. 14's ``s``, ``z1 = E1``) passes
  through Farrell's second-order command filter with a magnitude limit ``S_M`` (the yaw
  rate ``yaw_rate_max``) and a rate limit ``S_R`` (the yaw acceleration ``yaw_accel_max``):
  ``q1_dot = q2``, ``q2_dot = 2 zeta w (S_R(w / (2 zeta) (S_M(alpha1) - q1)) - q2)``;
  ``x2c = q1`` and its derivative ``x2c_dot = q2`` come out of the filter (no analytic
  derivative of the virtual control is needed);
- ``z2 = r - x2c``; the designed rudder command
  ``delta0 = (-F_bar - Omega_hat - robust(v2) - K2 z2 + x2c_dot - v1) / B_bar``;
  the applied command ``delta`` is ``delta0`` clipped to the rudder limit and, at each
  sample, moved from the previous one by at most ``rudder_rate T``;
- the compensating signals remove the filters' effect from the errors:
  ``xi1_dot = -K1 xi1 + (x2c - alpha1) + xi2``, ``xi2_dot = -K2 xi2 + B_bar (delta - delta0)``,
  and the compensated tracking errors ``v1 = z1 - xi1``, ``v2 = z2 - xi2`` are what V3 is
  written in and what drives the adaptation (eqs. 25-26 with ``E2 -> v2``).

Then ``v1_dot = -K1 v1 + v2`` and ``v2_dot = -K2 v2 - v1 + Omega - Omega_hat - robust``
whatever the applied command: the rudder saturation and rate limit never enter V3_dot, so
they no longer drive the weights (:mod:`srwnn.verification.proofs.law_structures` proves
it). What the compensation cannot give: ``z1 = v1 + xi1`` tracks only as well as ``xi1``
decays, i.e. while the limits are not active for long.

The sampled controller steps the filter by explicit Euler (stable for ``w T < 2``; refused
otherwise) and the compensating signals by the exact exponential of their own decay with
the input held (stable for any K1, K2, which a search may drive high).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.laws.control_law import (
    ControlLaw,
    boundary_layer,
    regressor,
    saturate,
    tracking_errors,
)
from srwnn.symbolic.laws.structures.base import Law, LawContext, LawSignals, rate_limited


def magnitude(value: ca.SX, limit: object) -> ca.SX:
    """``value`` clipped to ``[-limit, limit]`` (no clip for ``inf``)."""
    if isinstance(limit, (int, float)) and limit == math.inf:
        return value
    return ca.fmin(ca.fmax(value, -limit), limit)


def held_decay(value: ca.SX, gain: object, drive: ca.SX, T: float) -> ca.SX:
    """``v`` after ``T`` of ``v_dot = -gain v + drive`` with ``drive`` held (exact)."""
    decay = ca.exp(-gain * T)
    return decay * value + (1 - decay) / gain * drive


@dataclass(frozen=True)
class CommandFiltered(Law):
    """Command-filtered backstepping (module docstring).

    Parameters
    ----------
    filter_omega : float
        Natural frequency ``w`` of the command filter, rad/s (``w T < 2``).
    filter_zeta : float
        Its damping ratio.
    yaw_rate_max : float
        Magnitude limit of the filtered virtual control (yaw rate), rad/s; ``inf``: none.
    yaw_accel_max : float
        Rate limit of the filtered virtual control (yaw acceleration), rad/s^2; ``inf``:
        none.
    rudder_rate : float
        Rate limit of the applied rudder command, rad/s; ``inf``: none.
    """

    filter_omega: float = 5.0
    filter_zeta: float = 1.0
    yaw_rate_max: float = 0.35
    yaw_accel_max: float = 0.5
    rudder_rate: float = math.inf

    name = "command-filtered"
    title = "command-filtered backstepping"
    citation = ("Farrell, Polycarpou, Sharma, Dong, Command filtered backstepping, "
                 "IEEE TAC 54(6), 2009")
    help = {
        "filter_omega": "command-filtered law: natural frequency of the command filter, "
                        "rad/s (default 5; filter_omega T < 2)",
        "filter_zeta": "command-filtered law: damping of the command filter (default 1)",
        "yaw_rate_max": "command-filtered law: magnitude limit of the filtered virtual "
                        "control, rad/s (default 0.35; inf for none)",
        "yaw_accel_max": "command-filtered law: rate limit of the filtered virtual control, "
                         "rad/s^2 (default 0.5; inf for none)",
        "rudder_rate": "command-filtered law: rudder command rate limit, rad/s (default inf)",
    }
    states = ("x2c", "x2c_dot", "xi1", "xi2", "delta")
    unbounded_settings = ("yaw_rate_max", "yaw_accel_max", "rudder_rate")
    free_command = True

    def check(self, design: object) -> None:
        """The heading law's parts, and the filter's Euler step at the design's T (so the
        design is refused when it is made, not when its graph is built)."""
        super().check(design)
        if not self.filter_omega * design.params.T < 2.0:
            raise ValueError(f"filter_omega must satisfy filter_omega T < 2 (the filter's "
                             f"Euler step), got {self.filter_omega!r} at T = "
                             f"{design.params.T!r}")

    def build(self, ctx: LawContext) -> LawSignals:
        w = self.setting("filter_omega", ctx)
        if isinstance(w, float) and not w * ctx.T < 2.0:
            raise ValueError(f"filter_omega must satisfy filter_omega T < 2 (the filter's "
                             f"Euler step), got {w!r} at T = {ctx.T!r}")
        zeta = self.setting("filter_zeta", ctx)
        x, ref, k1, k2 = ctx.x, ctx.ref, ctx.k1, ctx.k2
        q1, q2, xi1, xi2, d_prev = (ctx.aux[i] for i in range(5))
        z1, _ = tracking_errors(x, ref, k1, ctx.wrap)  # eq. (12), wrapped if the plant wraps
        alpha1 = -k1 * z1 + ref[1]  # eq. (14)'s s: the virtual control
        z2 = x[1] - q1
        v1, v2 = z1 - xi1, z2 - xi2
        Lambda_u = regressor(x)
        delta_u_hat = ca.dot(ctx.theta_u, Lambda_u)
        robust = delta_u_hat * boundary_layer(v2, ctx.beta)
        delta0 = (-ctx.F_bar - ctx.omega_hat - robust - k2 * z2 + q2 - v1) / ctx.B_bar
        clipped = saturate(delta0, ctx.delta_max)
        delta = rate_limited(clipped, d_prev, self.setting("rudder_rate", ctx), ctx.T)
        r_max = self.setting("yaw_rate_max", ctx)
        a_max = self.setting("yaw_accel_max", ctx)
        B = ctx.B_bar

        def rates(applied: ca.SX) -> ca.SX:
            q2_dot = 2 * zeta * w * (magnitude(w / (2 * zeta) * (magnitude(alpha1, r_max) - q1),
                                               a_max) - q2)
            return ca.vertcat(q2, q2_dot, -k1 * xi1 + (q1 - alpha1) + xi2,
                              -k2 * xi2 + B * (applied - delta0), 0)

        law = ControlLaw(E1=z1, E1_dot=x[1] - ref[1], s=alpha1, E2=z2, Lambda_u=Lambda_u,
                         delta_u_hat=delta_u_hat, robust=robust, delta_unsat=delta0,
                         delta=delta, e1=v1, e2=v2)
        return LawSignals(law=law, rates=rates)

    def sampled_next(self, ctx: LawContext, signals: LawSignals) -> ca.SX:
        # filter: explicit Euler; compensating signals: exact decay with the drive held;
        # the rudder filter's state is the command applied at this sample
        law, T = signals.law, ctx.T
        q1, q2, xi1, xi2 = (ctx.aux[i] for i in range(4))
        rate = signals.rates(law.delta)
        drive1 = rate[2] + ctx.k1 * xi1  # (x2c - alpha1) + xi2
        drive2 = rate[3] + ctx.k2 * xi2  # B_bar (delta - delta0)
        return ca.vertcat(q1 + T * rate[0], q2 + T * rate[1],
                          held_decay(xi1, ctx.k1, drive1, T),
                          held_decay(xi2, ctx.k2, drive2, T), law.delta)

    def start(self, y0: np.ndarray) -> np.ndarray:
        # the filter starts at the measured yaw rate (the virtual control of a run started
        # on the reference), everything else at rest
        out = np.zeros(len(self.states))
        out[0] = float(np.asarray(y0, dtype=float).reshape(-1)[1])
        return out
