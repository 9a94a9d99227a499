"""srwnn compare from the command line: JSON fields, files, refusals."""

import json

from srwnn import cli
from srwnn.symbolic.design import paper_design

FIELDS = ("controller", "plant", "scenario", "rms_deg", "max_deg", "iae", "rudder_tv_deg",
          "saturated_fraction", "n_seeds")


def test_compare_json_and_out(tmp_path, capsys):
    out = tmp_path / "cmp"
    args = ["compare", "--scenario", "gentle-sine", "--seeds", "2", "--json", "--out",
            str(out), "--no-progress", "--input-maps"]
    assert cli.main(args) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["design"] == paper_design().identity()
    assert len(data["rows"]) == 6
    for row in data["rows"]:
        assert all(f in row for f in FIELDS)
    assert [r["input_map"] for r in data["input_maps"]] == ["psi-r", "wpsi-r", "e1-e2", "e1-r",
                                                            "r-delta_prev"]
    assert data["winners"]["gentle-sine"] in {r["controller"] for r in data["rows"]}
    assert (out / "compare.json").is_file() and (out / "compare_gentle-sine.png").is_file()
    assert cli.main(args) == 2  # existing output refused without --force
    assert "--force" in capsys.readouterr().err


def test_compare_bad_names_exit_2_one_line(capsys):
    for bad in (["--scenario", "nope"], ["--plant", "nope"], ["--inputs", "v-r"],
                ["--seeds", "0"]):
        assert cli.main(["compare", *bad]) == 2
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1, err
