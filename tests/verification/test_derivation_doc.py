"""docs/derivation.md is generated, deterministic, and regenerating it reproduces the file."""

from __future__ import annotations

from pathlib import Path

import pytest
import sympy as sp

from srwnn.symbolic.design import paper_design
from srwnn.verification.proofs.derivation_doc import (
    derivation_json,
    derivation_markdown,
    derivation_text,
    derive,
    write_derivation_doc,
)

ROOT = Path(__file__).resolve().parents[2]


def test_committed_document_is_reproduced() -> None:
    committed = (ROOT / "docs" / "derivation.md").read_text(encoding="utf-8")
    assert derivation_markdown(paper_design()) == committed


def test_derivation_contents() -> None:
    d = derive(paper_design())
    assert all(c == 0 for c in d.coef_A_tilde) and len(d.coef_A_tilde) == 9
    assert d.law_is_lambda1_E2_gradient
    E2, lam2 = sp.Symbol("E2", real=True), sp.Symbol("lambda2", real=True)
    assert d.theta_u_hat_dot[0] == lam2 * sp.Abs(E2)  # eq. (26), first entry
    psi, r = sp.Symbol("psi", real=True), sp.Symbol("r", real=True)
    assert d.gradient[:2] == [psi, r]  # dy/da_k = x_k
    j = derivation_json(d)
    assert set(j) == {"vdot3", "residual", "adaptation_laws", "theorem1", "symbols"}
    assert set(j["adaptation_laws"]) == {"A_hat_dot", "theta_u_hat_dot"}
    assert set(j["theorem1"]) == {"beta_zero", "beta_positive", "bound", "proved", "applies"}
    assert sp.sympify(j["residual"]) == d.residual  # srepr round-trips


def test_two_wavelets_and_recurrent() -> None:
    d = derive(paper_design(n_wavelets=2, gradient="recurrent"))
    assert len(d.coef_A_tilde) == 16 and all(c == 0 for c in d.coef_A_tilde)
    assert d.law_is_lambda1_E2_gradient


def test_write_refuses_to_overwrite(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import srwnn.verification.proofs.derivation_doc as doc

    monkeypatch.setattr(doc, "derivation_markdown", lambda design: "x\n")
    out = write_derivation_doc(paper_design(), tmp_path / "d.md")
    assert out.read_text() == "x\n"
    with pytest.raises(FileExistsError, match="exists"):
        write_derivation_doc(paper_design(), out)
    write_derivation_doc(paper_design(), out, overwrite=True)


def test_derivation_keeps_the_designs_beta() -> None:
    """beta = 0 is the sign controller: the derivation must report that design (and the
    Theorem 1 case and certificates that go with it), not the beta it used internally."""
    d = derive(paper_design(beta=0.0))
    assert d.design.params.beta == 0.0
    assert "proved: True" in derivation_text(d)


def test_derive_refuses_params() -> None:
    with pytest.raises(ValueError, match="design must be a Design"):
        derive(paper_design().params)
