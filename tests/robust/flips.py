"""Deliberately wrong robust modifications (for tests only): the stated term's sign flipped.

``flipped(name, **settings)`` is the registry's modification ``name`` whose :meth:`rates`
return ``2 y - rates(y)``: the leakage (or projection, or dead-zone scaling) applied with the
wrong sign, everything else (name, ultimate-bound argument, settings) unchanged, as a
plausible bug would leave it.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.laws.modifications import MODIFICATIONS, Modification, RateContext


def flipped(name: str, **settings: float) -> Modification:
    """The modification ``name`` with its rate change's sign flipped."""
    base = MODIFICATIONS[name]

    @dataclass(frozen=True)
    class Flipped(base):
        def rates(self, A_dot: ca.SX, theta_dot: ca.SX, ctx: RateContext
                  ) -> tuple[ca.SX, ca.SX]:
            Am, tm = super().rates(A_dot, theta_dot, ctx)
            return 2 * A_dot - Am, 2 * theta_dot - tm

    return Flipped(**settings)
