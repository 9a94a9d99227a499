"""The model of the generated C step that both rounding analyses share (issue 16 split it out).

The step Function the C is generated from, the box of its inputs the bounds hold over, and
the arithmetic's constants: the libm allowance and the underflow floor. :mod:`rounding` (the
interval analysis, and the public ``rounding_bound``) and :mod:`rounding_affine` (the
correlation-keeping one) both read them from here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.numeric.codegen.sources import cse_function
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.errors import SrwnnError
from srwnn.symbolic.networks.approximator import srwnn_parameter_layout

#: Allowance, in ulp, for the libm functions exp, sin, cos (module docstring).
ULP_LIBM = 1.0
#: Smallest subnormal of each precision: an upper bound of the absolute underflow error.
ETA = {"single": 2.0 ** -149, "double": 2.0 ** -1074}
#: Names of the step's inputs, in the Function's order.
STEP_INPUTS = ("x", "ref", "A", "mem", "theta_u", "dmem_dA", "aux")


class RoundingBoundError(SrwnnError):
    """The graph holds an op the analysis cannot bound, or a division by a ball with 0."""


@dataclass(frozen=True)
class OperatingBox:
    """The input box over which the bound holds (that of srwnn's hypothesis strategies).

    ``|psi| <= psi``, ``|r| <= r`` (rad, rad/s); every reference entry within ``ref``; the
    SRWNN weights with ``a, m, w`` in ``[-weight, weight]``, dilations ``d`` in
    ``[d_min, weight]``, self-feedback ``theta`` in ``[-theta, theta]``; ``|mem| <= mem``;
    ``theta_u`` in ``[0, theta_u]``; ``|dmem_dA| <= sens``. A user network's weights (not an
    SRWNN) all lie in ``[-weight, weight]``. A measured extra (``v`` of the ``(v, r)`` map)
    within ``extra``, the controller's own states (``aux``) within ``aux``.
    """

    psi: float = math.pi
    r: float = 1.5
    ref: float = 3.0
    weight: float = 1.0
    d_min: float = 0.2
    theta: float = 0.5
    mem: float = 1.0
    theta_u: float = 2.0
    sens: float = 1.0
    extra: float = 0.5
    aux: float = 0.5

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
        if self.d_min > self.weight:
            raise ValueError(f"d_min must be <= weight, got {self.d_min!r}")

    def bounds(self, design: Design) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """``{input: (lower, upper)}`` for every input of the design's step."""
        sl = state_layout(design)
        lo_A, hi_A = np.full(sl.n_A, -self.weight), np.full(sl.n_A, self.weight)
        # the entries a network keeps positive (the SRWNN's dilations, also inside a
        # strict-feedback stack) start at d_min
        lo_A[list(design.approximator.positive)] = self.d_min
        if design.approximator.family == "srwnn":
            sls = srwnn_parameter_layout(design.approximator).slices
            lo_A[sls["d"]] = self.d_min
            lo_A[sls["theta"]], hi_A[sls["theta"]] = -self.theta, self.theta
        law = design.law
        # what the law measures: [psi, r(, extras within extra)] for a heading law; a
        # strict-feedback chain's output within psi and its other states within r
        n_x, n_ref, n_th = law.n_measured(design), law.n_ref(design), sl.n_theta
        x_hi = (np.r_[self.psi, self.r, np.full(n_x - 2, self.extra)] if law.kind == "heading"
                else np.r_[self.psi, np.full(n_x - 1, self.r)])
        out = {
            "x": (-x_hi, x_hi),
            "ref": (np.full(n_ref, -self.ref), np.full(n_ref, self.ref)),
            "A": (lo_A, hi_A),
            "mem": (np.full(sl.n_mem, -self.mem), np.full(sl.n_mem, self.mem)),
            "theta_u": (np.zeros(n_th), np.full(n_th, self.theta_u)),
        }
        if sl.recurrent:
            n = sl.n_mem * sl.n_A
            out["dmem_dA"] = (np.full(n, -self.sens), np.full(n, self.sens))
        if sl.n_aux:
            out["aux"] = (np.full(sl.n_aux, -self.aux), np.full(sl.n_aux, self.aux))
        return out

    def sample(self, design: Design, n: int, rng: np.random.Generator
               ) -> dict[str, np.ndarray]:
        """``n`` points per input (rows), uniform in the box, a tenth on its faces."""
        out = {}
        for name, (lo, hi) in self.bounds(design).items():
            u = rng.uniform(size=(n, lo.size))
            face = rng.uniform(size=u.shape) < 0.1
            u[face] = np.round(u[face])
            out[name] = lo + (hi - lo) * u
        return out


def step_function(design: Design) -> ca.Function:
    """The step Function the C is generated from (CSE on), as :func:`generate_sources`."""
    return cse_function(controller_step_function(require_design(design)), "srwnn_casadi_step")
