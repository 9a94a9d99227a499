"""The sampled certificate: proved for a good design, refused with a witness for wrong ones,
never exceeded by its falsifier (issue 16, items 1-3)."""

import math

import casadi as ca
import pytest

from srwnn.symbolic.design import paper_design
from srwnn.verification.certificates.falsify import SHAPES, falsify
from srwnn.verification.certificates.sampled import certify, check_law_is_step
from srwnn.verification.certificates.sampled_claim import ReferenceClass

CLASS = "0.05,0.02,0.01"


@pytest.fixture(scope="module")
def good():
    design = paper_design(k1=5.0, k2=2.0, lambda1=0.0, lambda2=0.0)
    return design, certify(design, CLASS, quick=True)


def test_good_design_is_proved_with_the_claim(good):
    _, cert = good
    out = cert.to_dict()
    assert out["proved"], cert.reason
    assert 0 < out["E1_max_deg"] < 15
    assert out["sampled"] and out["reference_bounds"] == [0.05, 0.02, 0.01]
    assert "starts on the reference" in out["claim"] and "T_s = 0" in out["claim"]
    for key in ("design", "saturation", "precision", "E2_max_deg_s", "weights_max",
                "method", "seconds", "worst_observed_deg", "tightness"):
        assert key in out
    assert cert.law_check < 1e-12


def test_falsifier_never_exceeds_the_bound(good):
    design, cert = good
    f = falsify(design, CLASS, runs=1200, cma_budget=48)
    assert f.runs >= 1200
    assert 0 < f.worst <= cert.E1_max, (math.degrees(f.worst), cert.E1_max_deg)


@pytest.fixture(scope="module")
def good_wide(good):
    """The good design on a wider class (the rudder test needs room to swing)."""
    design, _ = good
    return design, certify(design, WIDE, quick=True, cells=128)


WIDE = "0.2,0.05,0.02"


def _flipped(design):
    y = ca.SX.sym("y", 2)
    B = design.plant.nominal_B
    flipped = ca.Function("nominal_B", [y], [-B(y)], ["heading"], ["B_bar"])
    return design.replace(plant=design.plant.replace(nominal_B=flipped))


@pytest.mark.parametrize("wrong", ["flipped sign", "long period", "small rudder"])
def test_wrong_design_is_refused_with_a_witness(good, good_wide, wrong):
    design, cert = good_wide if wrong == "small rudder" else good
    klass = WIDE if wrong == "small rudder" else CLASS
    assert cert.proved, cert.reason
    bad = {"flipped sign": lambda: _flipped(design),
           "long period": lambda: design.replace(T=0.8),
           "small rudder": lambda: design.replace(delta_max=1e-4)}[wrong]()
    res = certify(bad, klass, quick=True)
    assert not res.proved and res.E1_max is None
    # the witness: a compiled run of the wrong design leaves the good design's set
    # (a rudder that cannot turn the vehicle: the heading stays while the reference swings)
    f = falsify(bad, klass, runs=64, cma_budget=0, horizon=300.0, shapes=SHAPES[:1])
    assert f.worst > cert.E1_max, (wrong, math.degrees(f.worst), cert.E1_max_deg)


def test_the_law_analysed_is_the_generated_step():
    assert check_law_is_step(paper_design(modification="projection"), n=20) < 1e-12


def test_bad_reference_class_is_refused():
    with pytest.raises(ValueError, match="reference_bounds"):
        ReferenceClass.parse("1,2")
    with pytest.raises(ValueError, match="P1"):
        ReferenceClass.parse("0.1,nan,0.1")
