"""The yaw-flow enclosure holds the exact ODE's solutions under any bounded disturbance."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from srwnn.symbolic.design import paper_design
from srwnn.symbolic.plants.library import get_plant
from srwnn.verification.certificates import affine as aa
from srwnn.verification.certificates.flow_enclosure import enclose, yaw_flow


def test_enclosure_contains_solutions():
    design = paper_design()
    flow = yaw_flow(design.plant)
    rng = np.random.default_rng(3)
    m = 6
    lo = np.array([-0.6, -0.05, 0.2, 0.0])
    hi = np.array([-0.4, 0.05, 0.4, 0.01])
    dl = np.array([0.5, -0.2, -0.5, 0.05])
    r0 = aa.from_box(lo, hi, 2 + m, 0)
    de = aa.from_box(dl, dl, 2 + m, 1)
    rT, integral, r_abs = enclose(flow, r0, de, 0.1, m, (0.0, 1.0), symbols=2)
    F = flow.rate
    for c in range(lo.size):
        for _ in range(12):
            r_start = rng.uniform(lo[c], hi[c])
            switch = np.sort(rng.uniform(0, 0.1, 3))
            signs = rng.choice([-1.0, 1.0], 4)

            def rhs(t, y, c=c, switch=switch, signs=signs):
                s = signs[np.searchsorted(switch, t)]
                return [float(F(y[0], dl[c])) + s * y[0], y[0]]

            sol = solve_ivp(rhs, [0, 0.1], [r_start, 0.0], rtol=1e-10, atol=1e-12,
                            max_step=1e-3)
            assert rT.lo[c] <= sol.y[0, -1] <= rT.hi[c]
            assert integral.lo[c] <= sol.y[1, -1] <= integral.hi[c]
            assert np.abs(sol.y[0]).max() <= r_abs[c]


def test_a_plant_of_another_shape_is_refused():
    with pytest.raises(ValueError, match="yaw state"):
        yaw_flow(get_plant("sway-yaw"))
