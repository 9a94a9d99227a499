"""C packages of the law structures (issue 17) end to end: codegen then check-package.

The integral law's conditional integration (a comparison the rounding can flip) leaves
``aux_next`` without a finite rounding bound (null in the manifest): ``srwnn codegen``
crashed with a traceback rendering the README, and check-package refused the manifest."""

from __future__ import annotations

from pathlib import Path

import pytest

from srwnn.numeric.codegen.package import generate_c_package
from srwnn.symbolic.design import paper_design
from srwnn.verification.certificates.package import certificate, check_package


@pytest.mark.parametrize("law", ["integral", "command-filtered"])
def test_a_law_structure_package_is_written_and_holds(law: str, tmp_path: Path) -> None:
    design = paper_design().replace(law=law)
    cert = certificate(design, n_measure=50, checks=False)
    generate_c_package(design, tmp_path / "c", certificate=cert)
    readme = (tmp_path / "c" / "README.md").read_text()
    unbounded = [k for k, v in cert["rounding"]["max_per_output"].items() if v is None]
    if law == "integral":
        assert unbounded == ["aux_next"]
        assert "| aux_next | none |" in readme and "No finite bound for aux_next" in readme
    rep = check_package(tmp_path / "c", checks=False)
    assert rep.ok, rep.failures
    assert rep.design["fingerprint"] == design.fingerprint()
    assert any("C step contract" in p for p in rep.passed)
    line = next(p for p in rep.passed if "compiled package vs CasADi VM" in p)
    assert ("aux_next: no finite bound" in line) == bool(unbounded), line
