"""C export of every robust modification (issue 9, item 6): equal to the CasADi VM, no malloc.

The hypothesis comparison and the symbol check are the ones of test_compiled_equivalence.py
and test_codegen.py, run on each modification; the step inputs reach far outside the
projection sets (weights up to 1e3), so the projection's correction is exercised.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from srwnn.numeric.codegen.load import build_controller
from srwnn.numeric.codegen.package import generate_c_package
from srwnn.numeric.codegen.sources import BASENAME
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.scenarios.catalog import paper_scenario
from tests.numeric.test_codegen import ALLOWED_UNDEFINED, object_file, undefined_symbols
from tests.numeric.test_compiled_equivalence import ROWS, compare_batch, run_hypothesis

MODS = ("sigma", "e", "projection", "deadzone")


@pytest.fixture(scope="module", autouse=True)
def _private_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    mp = pytest.MonkeyPatch()
    mp.setenv("SRWNN_CACHE_DIR", str(tmp_path_factory.mktemp("srwnn-cache")))
    yield
    mp.undo()


@pytest.mark.parametrize("mod", MODS)
def test_modified_step_equals_casadi_vm(mod: str) -> None:
    # the projection's radius and box are tightened where the modification has them
    tight = {"projection": {"weight_bound": 2.0, "theta_u_max": 1.0}}.get(mod, {})
    design = paper_design(modification=mod, **tight)
    c = build_controller(design, paper_scenario(), opt=("-O1",))
    assert run_hypothesis(c, design, 40) >= 40 * ROWS


def test_the_comparison_sees_a_wrong_modification() -> None:
    design = paper_design(modification="sigma")
    c = build_controller(design, paper_scenario(), opt=("-O1",))
    rng = np.random.default_rng(2)
    A = np.vstack([rng.uniform(-1, 1, (4, ROWS)), rng.uniform(0.1, 1, (2, ROWS)),
                   rng.uniform(-1, 1, (3, ROWS))])
    cols = [rng.uniform(-3, 3, (2, ROWS)), rng.uniform(-3, 3, (3, ROWS)), A,
            rng.uniform(-0.6, 0.6, (2, ROWS)), rng.uniform(0, 1, (3, ROWS))]
    assert compare_batch(c, controller_step_function(design).map(ROWS), cols) == 0
    wrong = design.replace(sigma2=5.5)
    assert compare_batch(c, controller_step_function(wrong).map(ROWS), cols) > 0


@pytest.mark.parametrize("mod", MODS)
def test_modified_package_does_not_allocate(mod: str, tmp_path: Path) -> None:
    out = tmp_path / "c"
    generate_c_package(paper_design(modification=mod), out, paper_scenario(), seed=0)
    undefined = undefined_symbols(object_file(out / f"{BASENAME}.c", tmp_path))
    assert undefined <= ALLOWED_UNDEFINED, undefined - ALLOWED_UNDEFINED
