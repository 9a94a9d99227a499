"""`srwnn certify`: the JSON contract, the exit codes, bad input in one line."""

import json
from pathlib import Path

import pytest

from srwnn.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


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


# ---- designs the one-sample map is not of: said, not crashed ------------------------------


@pytest.mark.parametrize("argv, why", [
    (["--law", "command-filtered"], "runs the command-filtered backstepping"),
    (["--law", "integral"], "runs the backstepping with integral action"),
])
def test_certify_says_a_law_structure_is_outside_it(argv, why, capsys):
    """It raised (the step has the law's states; the map is eq. 24's) with a traceback."""
    code = main(["certify", *argv, "--quick", "--runs", "20", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 1 and out["proved"] is False and why in out["reason"], out["reason"]
    assert out["worst_observed_deg"] is None and out["falsification"] is None
    assert out["law_equals_step"] is None  # NaN broke the strict JSON


def test_certify_says_a_network_reading_the_kept_command_is_outside_it(tmp_path, capsys):
    path = tmp_path / "d.toml"
    path.write_text('[approximator]\ninputs = "r-delta_prev"\n')
    assert main(["certify", "--design", str(path), "--quick", "--json"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert "also reads delta_prev" in out["reason"], out["reason"]


def test_certify_json_of_a_design_it_does_not_cover_is_strict(capsys):
    """A user's network: the early answer's NaN fields made --json exit 2 ('Out of range
    float values are not JSON compliant')."""
    code = main(["certify", "--design", str(EXAMPLES / "nomoto.toml"), "--quick", "--no-falsify",
                 "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 1 and out["proved"] is False and out["delta_rounding_bound"] is None


def test_certify_refuses_a_strict_feedback_design_by_its_law(tmp_path, capsys):
    (tmp_path / "sf.py").write_text(
        "from srwnn import Design\n"
        "from srwnn.symbolic.laws.strict_feedback.design import paper_as_strict_feedback\n\n\n"
        "def design() -> Design:\n    return paper_as_strict_feedback()\n")
    (tmp_path / "sf.toml").write_text('design = "sf:design"\n')
    assert main(["certify", "--design", str(tmp_path / "sf.toml"), "--quick"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "'strict-feedback'" in err, err
