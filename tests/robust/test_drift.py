"""Weight drift along compiled rollouts and the V3 envelope (issue 9, item 4), short horizons."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from srwnn.symbolic.design import paper_design
from srwnn.symbolic.scenarios.catalog import paper_scenario
from srwnn.verification.trajectory import drift
from tests.robust.flips import flipped

SHORT = dataclasses.replace(paper_scenario(), horizon=300.0)


def test_none_drifts_and_sigma_stays_bounded():
    none = drift.drift_run(paper_design(), SHORT, 3)
    assert none.modification == "none"
    assert not drift.check_bounded(none)[0]
    assert np.all(none.theta_slope() > 0)  # eq. (26) never lets theta_u_hat decrease
    sigma = drift.drift_run(paper_design(modification="sigma"), SHORT, 3)
    ok, growth = drift.check_bounded(sigma)
    assert ok, growth


def test_a_flipped_sigma_sign_drifts():
    run = drift.drift_run(paper_design(modification=flipped("sigma")), SHORT, 3)
    assert not drift.check_bounded(run)[0]


@pytest.mark.parametrize("mod", ["sigma", "projection"])
def test_v3_stays_under_the_proved_envelope(mod):
    settings = {"sigma1": 1.0} if mod == "sigma" else {}
    design = paper_design(modification=mod, lambda1=0.1, **settings)
    r = drift.check_lyapunov_envelope(design, horizon=30.0)
    assert r.passed, r.detail
    assert r.source == "srwnn.verification.trajectory.drift:check_lyapunov_envelope"


def test_the_envelope_fails_for_a_flipped_sign():
    design = paper_design(modification=flipped("sigma", sigma1=1.0), lambda1=0.1)
    r = drift.check_lyapunov_envelope(design, horizon=200.0)
    assert not r.passed, r.detail


def test_no_envelope_without_a_bound():
    r = drift.check_lyapunov_envelope(paper_design(), horizon=1.0)
    assert not r.passed and "no proved bound" in r.detail


def test_projection_holds_the_box_and_a_flipped_one_does_not():
    sc = dataclasses.replace(paper_scenario(), horizon=600.0)
    run = drift.drift_run(paper_design(modification="projection", theta_u_max=0.2), sc, 3)
    assert drift.check_bounded(run)[0] and run.theta_max.max() <= 0.2 + 1e-9
    bad = drift.drift_run(paper_design(modification=flipped("projection", theta_u_max=0.2)),
                          sc, 3)
    assert not drift.check_bounded(bad)[0] and np.nanmax(bad.theta_max) > 0.2
