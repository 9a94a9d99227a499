"""The trajectory checks reject a wrong law (the registry's rejection rows): on the paper's
design each case fails with eq. (25)'s sign flipped, and a check made lenient shows up."""

from __future__ import annotations

import pytest

import srwnn.verification.trajectory.cases as cases
from srwnn.symbolic.design import paper_design
from srwnn.verification.result import CheckResult


def test_every_case_rejects_the_flipped_law() -> None:
    rows = cases.rejection_results(paper_design(), quick=True)
    assert len(rows) == 3  # (a), (b) with the paper's beta = 0.7, (c)
    assert all(r.passed for r in rows), [r.detail for r in rows]
    assert all("rejects a flipped adaptation sign" in r.name for r in rows)


def test_a_check_that_cannot_fail_fails_its_rejection_row(monkeypatch: pytest.MonkeyPatch
                                                          ) -> None:
    def lenient(design, **kwargs):  # the planted defect: case (a) always passes
        return CheckResult(name="V3 non-increasing (case a)", passed=True, figure=0.0,
                           detail="always passes", source="test")

    monkeypatch.setattr(cases, "check_continuous_decrease", lenient)
    rows = cases.rejection_results(paper_design().replace(beta=0.0), quick=True)
    assert len(rows) == 2
    assert not rows[0].passed and "cannot tell" in rows[0].detail
    assert rows[1].passed
