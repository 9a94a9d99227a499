"""The sampled certificate travels with the code: recorded, re-proved, edits refused."""

import json

from srwnn.cli import main
from srwnn.numeric.plots.certificate import certificate_figure
from srwnn.symbolic.design import paper_design
from srwnn.verification.certificates.manifest_entry import check_sampled_entry, sampled_entry


def test_entry_is_reproved_and_edits_fail():
    design = paper_design(k1=5.0, k2=2.0, lambda1=0.0, lambda2=0.0)
    entry = json.loads(json.dumps(sampled_entry(design, "0.05,0.02,0.01", "single", quick=True)))
    assert entry["proved"] and entry["precision"] == "single"
    passed, failures = [], []
    check_sampled_entry(design, {"sampled": entry}, passed, failures)
    assert not failures and "re-proved" in passed[0]
    for key, value in (("E1_max_deg", entry["E1_max_deg"] / 2),
                       ("reference_bounds", [0.5, 0.02, 0.01]), ("precision", "double")):
        passed, failures = [], []
        check_sampled_entry(design, {"sampled": {**entry, key: value}}, passed, failures)
        assert failures and not passed, key
    # a wrong design under the recorded entry: re-proved, not proved, refused
    passed, failures = [], []
    check_sampled_entry(design.replace(T=0.8), {"sampled": entry}, passed, failures)
    assert failures


def test_codegen_certify_needs_the_certificate(tmp_path, capsys):
    code = main(["codegen", "--out", str(tmp_path / "c"), "--no-certificate",
                 "--certify", "0.05,0.02,0.01"])
    assert code == 2 and "--certify" in capsys.readouterr().err


def test_figure_draws_band_envelope_and_worst():
    cert = {"proved": True, "E1_max_deg": 4.0, "worst_observed_deg": 2.0, "precision": "double",
            "reference_bounds": [0.05, 0.02, 0.01],
            "falsification": {"runs": 10, "worst_run_t": [0.0, 0.1, 0.2],
                              "worst_run_E1": [0.0, 0.01, 0.02],
                              "monte_carlo_envelope": [0.0, 0.02, 0.03]}}
    fig = certificate_figure(cert)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any("certified" in x for x in labels) and any("envelope" in x for x in labels)
    assert any("worst trajectory" in x for x in labels)
