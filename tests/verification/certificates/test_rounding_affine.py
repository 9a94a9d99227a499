"""The correlation-keeping rounding bound holds against the compiled C, and catches a C that
is not the analysed step (issue 16, item 4)."""

import pytest

from srwnn.numeric.codegen.load import build_controller
from srwnn.symbolic.design import paper_design
from srwnn.verification.certificates.rounding import measured_error, rounding_bound
from srwnn.verification.certificates.rounding_affine import affine_rounding_bound


@pytest.mark.parametrize("mod,nw", [("none", 1), ("projection", 1), ("sigma", 2)])
def test_bound_holds_and_beats_the_interval_one(mod, nw):
    design = paper_design(modification=mod, n_wavelets=nw)
    bound = affine_rounding_bound(design, "single")
    meas = measured_error(design, "single", n=1500, seed=3)
    vm = affine_rounding_bound(design, "double")  # the VM side of |C - VM| is double
    for name, errs in meas.items():
        for b, v, m in zip(bound[name], vm[name], errs, strict=True):
            assert m <= b + v, (name, m, b)  # (inf where no bound is claimed)
    if mod == "none":
        interval = rounding_bound(design, "single", method="interval").outputs["delta"][0]
        assert bound["delta"][0] < interval / 100


def test_single_precision_projection_update_is_finite_at_zero_weights():
    """The projection's guard was 1e-300, 0 in float: at A_hat = 0 the update was 0 / 0 and
    the C refused the step. The guard is a normal float now."""
    import numpy as np

    design = paper_design(modification="projection")
    # (the affine rounding bound of A_next stays inf: over the box the quotient's
    # denominator ||u||^2 reaches the guard, a limit of the analysis, not of the C)
    ctrl = build_controller(design, precision="single")
    A = np.zeros(9)
    A[4:6] = 0.5  # dilations
    out = ctrl.step([0.1, 0.0], [0.0, 0.0, 0.0], A, np.zeros(2), np.zeros(3))
    assert all(np.all(np.isfinite(np.asarray(v, dtype=float))) for v in out)


def test_a_different_c_exceeds_the_bound():
    design = paper_design()
    other = build_controller(design.replace(k2=0.301), precision="single")
    meas = measured_error(design, "single", n=300, ctrl=other)
    assert meas["delta"][0] > affine_rounding_bound(design, "single")["delta"][0]
