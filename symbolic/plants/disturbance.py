"""Disturbances of a design: callables ``(t, x) -> d`` (a yaw acceleration), and the paper's.

:class:`PaperDisturbance` is ``d_r = r sin(5 t)`` of Section IV; :func:`disturbance_stages`
gives a disturbance at the stage times of a fixed-step integrator.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import casadi as ca

from srwnn.symbolic.plants.remus_yaw import PAPER_DISTURBANCE_OMEGA
from srwnn.symbolic.validate import scalar_of_part


class PaperDisturbance:
    """The paper's yaw disturbance ``d_r = r sin(5 t)`` (Section IV), on any plant.

    ``r`` is the yaw rate the plant's ``heading`` reports. :meth:`stages` gives the sines of
    a sample's RK4 stage times by rotation (one ``sin``, one ``cos``), which made the compiled
    paper rollout 20 % faster than calling ``sin`` per stage.
    """

    omega: float = PAPER_DISTURBANCE_OMEGA

    def __call__(self, t: object, x: object, heading: ca.Function | None = None) -> object:
        r = x[1] if heading is None else heading(x)[1]
        return r * ca.sin(self.omega * t)

    def stages(self, t0: ca.SX, step: float, n: int,
               heading: ca.Function | None = None) -> list[Callable[[ca.SX], ca.SX]]:
        """``x -> d`` at ``t0 + j step``, ``j = 0..n``, from rotated sines."""
        w = self.omega
        s, c = ca.sin(w * t0), ca.cos(w * t0)
        ds, dc = math.sin(w * step), math.cos(w * step)
        sines = [s]
        for _ in range(n):
            s, c = s * dc + c * ds, c * dc - s * ds
            sines.append(s)

        def make(sj: ca.SX) -> Callable[[ca.SX], ca.SX]:
            return lambda x: (x[1] if heading is None else heading(x)[1]) * sj

        return [make(sj) for sj in sines]

    def __repr__(self) -> str:
        return "PaperDisturbance(r sin(5 t))"


#: The paper's disturbance, one shared instance (designs compare it by identity).
PAPER_DISTURBANCE = PaperDisturbance()


def disturbance_stages(disturbance: object, heading: ca.Function, t0: ca.SX, step: float,
                       n: int) -> list[Callable[[ca.SX], ca.SX]]:
    """``x -> d`` at the times ``t0 + j step`` (``j = 0..n``) of a fixed-step integrator.

    Uses the disturbance's own ``stages`` where it has one, else calls it at each time.
    """
    if hasattr(disturbance, "stages"):
        return disturbance.stages(t0, step, n, heading)
    return [functools.partial(_call_disturbance, disturbance, t0 + j * step, heading=heading)
            for j in range(n + 1)]


def _call_disturbance(disturbance: object, t: object, x: object,
                      heading: ca.Function | None = None) -> object:
    if isinstance(disturbance, PaperDisturbance):
        return disturbance(t, x, heading)
    # the user's (t, x) -> d: a wrong signature or result names the part, in one line
    return scalar_of_part("disturbance", disturbance, t, x)


def evaluate_disturbance(disturbance: object, t: object, x: object,
                         heading: ca.Function) -> object:
    """``d(t, x)``, 0 for ``None``."""
    if disturbance is None:
        return 0
    return _call_disturbance(disturbance, t, x, heading=heading)


