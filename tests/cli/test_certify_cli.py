"""`srwnn certify`: the JSON contract, the exit codes, bad input in one line."""

import json

from srwnn.cli import main


def test_certify_json_contract(capsys):
    code = main(["certify", "--k1", "5", "--k2", "2", "--lambda1", "0", "--lambda2", "0",
                 "--reference-bounds", "0.05,0.02,0.01", "--quick", "--runs", "200",
                 "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0, out["reason"]
    for key in ("design", "sampled", "saturation", "precision", "reference_bounds", "proved",
                "E1_max_deg", "E2_max_deg_s", "weights_max", "method", "seconds",
                "worst_observed_deg", "tightness", "claim"):
        assert key in out
    assert out["design"]["fingerprint"] and out["proved"] is True
    assert out["worst_observed_deg"] <= out["E1_max_deg"]
    assert out["tightness"] == out["E1_max_deg"] / out["worst_observed_deg"]


def test_certify_refuses_a_diverging_design(capsys):
    code = main(["certify", "--reference-bounds", "0.05,0.02,0.01", "--quick", "--no-falsify"])
    out = capsys.readouterr().out
    assert code == 1 and "NOT proved" in out


def test_certify_bad_input_is_one_line(capsys):
    code = main(["certify", "--reference-bounds", "1,2"])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "reference_bounds" in err
