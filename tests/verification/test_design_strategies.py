"""The design-level hypothesis strategies draw around any base design, at its sizes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from designs import actuator_design, rbf_approximator
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from srwnn.numeric.simulate.evaluate import controller_step
from srwnn.numeric.simulate.rollout import sampled_step_function
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.networks.approximator import srwnn_approximator
from srwnn.symbolic.scenarios.catalog import paper_scenario
from srwnn.verification.trajectory.strategies import (
    designs,
    memories,
    network_weights,
    plant_states,
    step_inputs,
)

FAST = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow], database=None)

BASES = {
    "paper": lambda: paper_design(),
    "paper-recurrent-nw2": lambda: paper_design(gradient="recurrent", n_wavelets=2),
    "actuator-srwnn": lambda: actuator_design(srwnn_approximator()),
    "actuator-rbf": lambda: actuator_design(rbf_approximator()),
}


@pytest.mark.parametrize("key", list(BASES))
def test_draws_have_the_base_designs_sizes_and_keep_its_parts(key: str) -> None:
    base = BASES[key]()

    @settings(FAST, max_examples=15)
    @given(st.data())
    def check(data) -> None:
        design = data.draw(designs(base, beta=None, delta_max=None))
        assert isinstance(design, Design)
        assert design.plant is base.plant and design.approximator is base.approximator
        assert design.modification == base.modification
        assert design.params.delta_max == base.params.delta_max
        assert 0.01 <= design.params.beta <= 2.0
        net = design.approximator
        assert data.draw(network_weights(design)).shape == (net.n_A,)
        assert data.draw(memories(design)).shape == (net.n_mem,)
        x = data.draw(plant_states(design, psi=1.0, r=0.5, other=0.2))
        assert x.shape == (design.plant.n_states,)
        psi_i, r_i = design.plant.heading_index
        assert abs(x[psi_i]) <= 1.0 and abs(x[r_i]) <= 0.5
        assert all(abs(v) <= 0.2 for i, v in enumerate(x) if i not in (psi_i, r_i))
        f = controller_step_function(design)
        ins = data.draw(step_inputs(design))
        assert [np.asarray(a).size for a in ins] == [f.numel_in(i) for i in range(f.n_in())]

    check()


@pytest.mark.parametrize("key", ["paper", "paper-recurrent-nw2", "actuator-rbf"])
def test_checked_step_agrees_and_saturates_on_drawn_designs(key: str) -> None:
    base = BASES[key]()

    @settings(FAST, max_examples=25)
    @given(st.data())
    def check(data) -> None:
        design = data.draw(designs(base, beta=None, delta_max=None))
        ins = data.draw(step_inputs(design))
        got = controller_step(design, *ins)
        want = controller_step_function(design)(*ins)
        assert got.delta == float(want[0])
        assert abs(got.delta) <= design.params.delta_max
        np.testing.assert_array_equal(got.A_next, np.asarray(want[1]).ravel())

    check()


def test_one_sample_from_drawn_plant_states_stays_finite() -> None:
    design = actuator_design(rbf_approximator())
    step = sampled_step_function(design, paper_scenario())
    lay = state_layout(design)

    @settings(FAST, max_examples=40)
    @given(plant_states(design), network_weights(design), st.floats(0.0, 60.0))
    def check(x, A, t) -> None:
        z = lay.pack(x, A)
        z_next, log = (np.asarray(v, dtype=float).ravel() for v in step(z, t))
        assert np.all(np.isfinite(z_next)) and np.all(np.isfinite(log))
        assert abs(log[2]) <= design.params.delta_max  # the held command, eq. (24) clipped

    check()


def test_designs_refuses_a_wrong_base() -> None:
    with pytest.raises(ValueError, match="base must be a Design"):
        designs("paper")
    with pytest.raises(ValueError, match="base must be a Design"):
        designs(paper_design().params)


@settings(FAST, max_examples=5)
@given(designs(paper_design()))
def test_designs_default_to_the_proofs_unsaturated_ideal_law(design) -> None:
    assert math.isinf(design.params.delta_max) and design.params.beta == 0.0
