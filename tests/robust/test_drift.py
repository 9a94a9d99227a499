"""Weight drift along compiled rollouts and the V3 envelope (issue 9, item 4), short horizons."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import srwnn.symbolic.laws.adaptation as adaptation
from srwnn.symbolic.laws.modifications import modify_rates
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.scenarios.catalog import paper_scenario
from srwnn.verification.trajectory import drift

SHORT = dataclasses.replace(paper_scenario(), horizon=300.0)


def _flip(monkeypatch):
    def flipped(params, A_dot, th_dot, A_hat, th_hat, E2, **kw):
        Am, tm = modify_rates(params, A_dot, th_dot, A_hat, th_hat, E2, **kw)
        return 2 * A_dot - Am, 2 * th_dot - tm

    monkeypatch.setattr(adaptation, "modify_rates", flipped)


def test_none_drifts_and_sigma_stays_bounded():
    none = drift.drift_run(ControllerParams(), SHORT, 3)
    assert not drift.check_bounded(none)[0]
    assert np.all(none.theta_slope() > 0)  # eq. (26) never lets theta_u_hat decrease
    sigma = drift.drift_run(ControllerParams(modification="sigma"), SHORT, 3)
    ok, growth = drift.check_bounded(sigma)
    assert ok, growth


def test_a_flipped_sigma_sign_drifts(monkeypatch):
    _flip(monkeypatch)
    run = drift.drift_run(ControllerParams(modification="sigma", sigma1=0.1001), SHORT, 3)
    assert not drift.check_bounded(run)[0]


@pytest.mark.parametrize("mod", ["sigma", "projection"])
def test_v3_stays_under_the_proved_envelope(mod):
    p = ControllerParams(modification=mod, lambda1=0.1, sigma1=1.0)
    r = drift.check_lyapunov_envelope(p, horizon=30.0)
    assert r["passed"], r


def test_the_envelope_fails_for_a_flipped_sign(monkeypatch):
    _flip(monkeypatch)
    p = ControllerParams(modification="sigma", lambda1=0.1, sigma1=1.0, sigma2=5.001)
    r = drift.check_lyapunov_envelope(p, horizon=200.0)
    assert not r["passed"], r


def test_no_envelope_without_a_bound():
    assert not drift.check_lyapunov_envelope(ControllerParams(), horizon=1.0)["passed"]


def test_projection_holds_the_box_and_a_flipped_one_does_not(monkeypatch):
    sc = dataclasses.replace(paper_scenario(), horizon=600.0)
    run = drift.drift_run(ControllerParams(modification="projection", theta_u_max=0.2), sc, 3)
    assert drift.check_bounded(run)[0] and run.theta_max.max() <= 0.2 + 1e-9
    _flip(monkeypatch)
    bad = drift.drift_run(ControllerParams(modification="projection", theta_u_max=0.2001),
                          sc, 3)
    assert not drift.check_bounded(bad)[0] and np.nanmax(bad.theta_max) > 0.2001
