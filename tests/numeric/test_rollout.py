import numpy as np
import pytest

from srwnn.numeric.simulate.rollout import LOG_FIELDS, rollout_function
from srwnn.numeric.state import state_layout
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import Scenario

from oracles import python_loop_rollout


@pytest.mark.parametrize("disturbance", [False, True])
def test_rollout_equals_a_sample_by_sample_loop(disturbance):
    design = paper_design()
    sc = Scenario(disturbance=disturbance, horizon=10.0)
    n = sc.n_samples(design.params.T)
    A0 = design.approximator.init(np.random.default_rng(5))
    z0 = state_layout(design).pack([sc.psi0, sc.r0], A0)
    Z, LOG = (np.asarray(v) for v in rollout_function(design, sc, n)(z0, np.arange(n) * 0.1))
    ref = python_loop_rollout(design, sc, A0)
    # the oracle logs psi at t_n, the rollout the state after sample n (at t_{n+1})
    np.testing.assert_allclose(Z[0, :-1], ref["psi"][1:], rtol=1e-9, atol=1e-11)
    np.testing.assert_allclose(LOG[LOG_FIELDS.index("delta")], ref["delta"], rtol=1e-9,
                               atol=1e-11)
    sat = LOG[LOG_FIELDS.index("saturated")]
    unsat = LOG[LOG_FIELDS.index("delta_unsat")]
    np.testing.assert_array_equal(sat.astype(bool), np.abs(unsat) > 0.5)


def test_state_layout_refuses_wrong_sizes():
    sl = state_layout(paper_design())
    with pytest.raises(ValueError, match="A must have 9"):
        sl.pack([0, 0], np.zeros(8))
    assert state_layout(paper_design(gradient="recurrent")).size == sl.size + 2 * 9


def test_state_layout_takes_a_design_only():
    with pytest.raises(ValueError, match="design must be a Design"):
        state_layout(ControllerParams())
