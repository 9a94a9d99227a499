"""Every check of the registry on every kind of law and input the Design can state: none
raises, and every one that applies to a right design passes.

The review of the unified law object (one ``design.law``: eq. 24, command-filtered,
integral, the order-n strict-feedback law; network inputs that add controller states and
measured extras) found nine checks that built their inputs for eq. (24) on ``[psi, r]``
and crashed on the others (a crash is a failed check: verify failed right designs and tune
rejected them). This matrix holds the registry to all of them at once.
"""

from __future__ import annotations

import pytest

from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.networks.inputs import with_input_map
from srwnn.symbolic.plants.library import get_plant
from srwnn.verification.checks import run_checks


def _sway() -> Design:
    return paper_design().replace(plant=get_plant("sway-yaw"))


def _strict_feedback() -> Design:
    from srwnn.symbolic.laws.strict_feedback.design import paper_as_strict_feedback

    return paper_as_strict_feedback()


MATRIX = {
    "command-filtered, sway-yaw": lambda: _sway().replace(law="command-filtered"),
    "integral, sigma": lambda: paper_design(modification="sigma").replace(law="integral"),
    "(r, delta_prev), sway-yaw, projection": lambda: with_input_map(
        paper_design(modification="projection").replace(plant=get_plant("sway-yaw")),
        "r-delta_prev"),
    "(v, r), sway-yaw, e": lambda: with_input_map(
        paper_design(modification="e").replace(plant=get_plant("sway-yaw")), "v-r"),
    "strict feedback, n = 2": _strict_feedback,
}


@pytest.mark.parametrize("name", list(MATRIX))
def test_no_check_raises_and_a_right_design_passes(name: str) -> None:
    results = run_checks(MATRIX[name](), quick=True)
    raised = [r.name for r in results if r.name.endswith("(raised)")]
    assert not raised, raised
    failed = [(r.name, r.detail[:160]) for r in results if not r.passed]
    assert not failed, failed
    assert len(results) >= 10, [r.name for r in results]
