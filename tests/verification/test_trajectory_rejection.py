"""The trajectory checks reject a wrong law (the registry's rejection check): on the paper's
design every case fails with eq. (25)'s sign flipped, and checks made lenient show up."""

from __future__ import annotations

import pytest

import srwnn.verification.trajectory.cases as cases
from srwnn.symbolic.design import paper_design
from srwnn.verification.result import CheckResult


def _lenient(design, **kwargs):  # the planted defect: a trajectory check that always passes
    return CheckResult(name="a lenient case", passed=True, figure=0.0, detail="always passes",
                       source="test")


def test_every_case_rejects_the_flipped_law() -> None:
    [row] = cases.rejection_results(paper_design(), quick=True)
    assert row.passed and row.figure == 3  # (a), (b) with the paper's beta = 0.7, (c)
    assert row.data["cannot_tell"] == [], row.detail


def test_trajectory_checks_that_cannot_fail_fail_it(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cases, "check_continuous_decrease", _lenient)
    [row] = cases.rejection_results(paper_design().replace(beta=0.0), quick=True)
    assert row.passed and "cannot tell: a lenient case" in row.detail  # (c) still tells
    monkeypatch.setattr(cases, "check_sampling_remainder", _lenient)
    [row] = cases.rejection_results(paper_design().replace(beta=0.0), quick=True)
    assert not row.passed and row.figure == 0
