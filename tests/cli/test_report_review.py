"""The report states what was measured: its claims follow the numbers, a broken module fails."""

from __future__ import annotations

import pytest

from srwnn.numeric import diagnostics
from srwnn.reproduction import report
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.scenarios.catalog import paper_scenario


def _summary(median: float, best: float, ideal_slow: float, ideal_fast: float) -> dict:
    band = {"median": median, "p05": median, "p95": median, "n": 5, "diverged": 0,
            "saturated_fraction_median": 0.25}
    return {
        "table1": {"with": band},
        "sweep": [{"plant_split": "exact", "saturation": "none", "lambda1": 1.0,
                   "with": {**band, "median": best}}],
        "ideal": [{"plant_split": "exact", "T": 0.1, "mse": ideal_slow},
                  {"plant_split": "exact", "T": 0.001, "mse": ideal_fast}],
        "physics": diagnostics.rudder_authority(paper_design(), paper_scenario(True)),
    }


def test_explanation_claims_a_gap_only_when_there_is_one() -> None:
    paper = report.PAPER_TABLE1["with"]
    far = report._explanation(_summary(100 * paper, 10 * paper, 20 * paper, 0.5 * paper))
    assert "do not reproduce" in far and "100 times" in far
    assert "no reading in the sweep reaches it" in far
    assert "nearly continuous controller" in far
    near = report._explanation(_summary(1.1 * paper, 0.9 * paper, 1.2 * paper, paper))
    assert "do not reproduce" not in near and "within a factor of 2" in near
    assert "no reading in the sweep reaches it" not in near
    assert "nearly continuous controller" not in near


def test_rudder_authority_follows_the_plant_and_limit() -> None:
    # Oracle typed from the reference sheet: N_rr / (I_zz - N_rdot), B = 6.15 u0^2 / 8.33,
    # psi_d_dot = 0.7 cos(0.7 t) - 0.6 sin(0.3 t) peaks below 1.3 rad/s.
    phys = diagnostics.rudder_authority(paper_design(), paper_scenario(True))
    assert phys["f_quadratic"] == pytest.approx(-94.0 / 8.33, rel=1e-12)
    assert phys["rudder_authority"] == pytest.approx(0.5 * 6.15 * 1.54**2 / 8.33, rel=1e-12)
    assert 1.2 < phys["peak_ref_rate"] < 1.3
    wider = diagnostics.rudder_authority(paper_design(delta_max=1.0), paper_scenario(True))
    assert wider["rudder_authority"] == pytest.approx(2 * phys["rudder_authority"])


def test_a_verification_module_that_raises_is_a_failure(monkeypatch) -> None:
    """A crash while checking is reported as an error (a failed check), never hidden."""
    from srwnn.reproduction import stages
    from srwnn.verification import checks
    from srwnn.verification.proofs import theorem1

    def boom(*args, **kwargs):
        raise RuntimeError("boom in the checks")

    monkeypatch.setattr(checks, "run_checks", boom)
    monkeypatch.setattr(theorem1, "theorem1_verdict", boom)
    ext = stages.external_checks(paper_design(), quick=True)
    assert set(ext["errors"]) == {"srwnn.verification.checks.run_checks",
                                  "srwnn.verification.proofs.theorem1.theorem1_verdict"}
    assert all("boom in the checks" in e for e in ext["errors"].values())
    assert ext["checks"] == [] and ext["theorem1"] is None


def test_sweep_band_does_not_hide_diverged_seeds() -> None:
    """Five of six seeds diverged: the median is infinite, not the survivor's MSE."""
    import numpy as np

    from srwnn.numeric.simulate.results import MonteCarloResult

    mc = MonteCarloResult(
        seeds=np.array([3]), mse=np.array([0.01]), max_abs_delta=np.array([0.5]),
        saturated_fraction=np.array([0.0]), design=paper_design(),
        scenario=paper_scenario(True), diverged=tuple((s, "E1", 1.0) for s in (0, 1, 2, 4, 5)),
    )
    band = diagnostics.mc_band(mc)
    assert band["median"] == float("inf") and band["n"] == 1 and band["diverged"] == 5
    assert mc.mse_median == pytest.approx(0.01)  # the survivors' figure, as documented


def test_replacing_an_earlier_reproduction_is_announced(tmp_path) -> None:
    from srwnn.reproduction.run import MARKER, prepare_output

    said: list[str] = []
    out = tmp_path / "r"
    prepare_output(out, False, said.append)
    assert said == []  # a new folder: nothing replaced
    (out / "report.md").write_text("old")
    prepare_output(out, False, said.append)
    assert len(said) == 1 and "earlier reproduction" in said[0]
    assert not (out / "report.md").exists()  # the old report goes first
    (out / MARKER).unlink()
    (out / "notes.txt").write_text("a user's")
    prepare_output(out, True, said.append)
    assert len(said) == 2 and "--force" in said[1]
