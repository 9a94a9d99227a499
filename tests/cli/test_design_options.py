import argparse
import json
import math

import pytest

from srwnn import cli
from srwnn.options import rudder_limit
from srwnn.symbolic.design import paper_design


def test_rudder_limit_reads_rad_deg_and_inf():
    assert rudder_limit("0.5") == 0.5
    assert rudder_limit("0.5rad") == 0.5
    assert rudder_limit("0.5deg") == pytest.approx(math.radians(0.5))
    assert rudder_limit("inf") == math.inf
    for bad in ("infdeg", "nandeg", "half"):
        with pytest.raises(argparse.ArgumentTypeError, match="delta_max"):
            rudder_limit(bad)


def test_simulate_takes_the_design_from_options(capsys):
    assert cli.main(["simulate", "--json", "--delta-max", "0.5deg", "--k2", "0.6",
                     "--wavelets", "2", "--plant-split", "exact"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["params"]["delta_max"] == pytest.approx(math.radians(0.5))
    assert out["params"]["k2"] == 0.6
    want = paper_design("exact", n_wavelets=2, k2=0.6, delta_max=math.radians(0.5))
    assert out["design"]["fingerprint"] == want.fingerprint()
    assert out["max_abs_delta"] <= math.radians(0.5) + 1e-15
    assert len(out["A0"]) == 3 * 2 * 2 + 2 + 2


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["simulate", "--k1", "-2"], "k1"),
        (["simulate", "--lambda2", "-1"], "lambda2"),
        (["simulate", "--period", "nan"], "T"),
        (["simulate", "--beta", "-0.1"], "beta"),
        (["simulate", "--delta-max", "0"], "delta_max"),
        (["simulate", "--delta-max", "half"], "delta_max"),
        (["simulate", "--wavelets", "0"], "n_wavelets"),
        (["simulate", "--delta-max", "infdeg"], "delta_max"),
        (["simulate", "--out", ""], "--out"),
        (["codegen", "--out", ""], "--out"),
        (["codegen", "--out", "unused", "--seed", "-1"], "--seed"),
        (["codegen", "--out", "unused", "--k2", "-1"], "k2"),
    ],
)
def test_bad_design_option_is_one_line_exit_2(argv, needle, capsys):
    try:
        rc = cli.main(argv)
    except SystemExit as ex:  # argparse's own type errors
        rc = ex.code
    assert rc == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err
