"""check-package's exercise of the C step's contract on a step with the controller's own
states (``aux``: a law structure's, the (r, delta_prev) map's kept command). The harness
called ``srwnn_step`` with the buffers of a step without them: ``srwnn check-package`` on a
command-filtered or (r, delta_prev) package died of a segmentation fault."""

from __future__ import annotations

import pytest

from srwnn.numeric.codegen.sources import BASENAME
from srwnn.numeric.codegen.spec import render_package, spec_from_design
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.networks.inputs import with_input_map
from srwnn.verification.certificates.step_contract import check_step_contract

DESIGNS = {
    "command-filtered": lambda: paper_design().replace(law="command-filtered"),
    "integral": lambda: paper_design().replace(law="integral"),
    "r-delta_prev": lambda: with_input_map(paper_design(), "r-delta_prev"),
    "recurrent, integral": lambda: paper_design(gradient="recurrent").replace(law="integral"),
}


def _contract(design: Design, edit=lambda source: source) -> tuple[list[str], list[str]]:
    spec = spec_from_design(design)
    texts = render_package(spec)[0]
    failures: list[str] = []
    passed: list[str] = []
    check_step_contract(edit(texts[f"{BASENAME}.c"]), texts[f"{BASENAME}.h"], spec,
                        failures, passed)
    return failures, passed


@pytest.mark.parametrize("name", list(DESIGNS))
def test_the_contract_holds_on_a_step_with_controller_states(name: str) -> None:
    failures, passed = _contract(DESIGNS[name]())
    assert not failures and any("C step contract" in p for p in passed), failures


def test_a_dropped_check_of_aux_next_is_caught() -> None:
    needle = "\n        || !srwnn_within(aux_next, SRWNN_N_AUX, SRWNN_INPUT_MAX)"

    def drop(source: str) -> str:
        assert needle in source
        return source.replace(needle, "", 1)

    failures, _ = _contract(DESIGNS["command-filtered"](), drop)
    assert any("aux_next[0] = nan injected" in f for f in failures), failures
