"""The arb interval certificate: its claims hold under dense sampling, and it can fail."""

from __future__ import annotations

from fractions import Fraction

import flint
import numpy as np
import pytest
import sympy as sp

from srwnn.symbolic.design import paper_design
from srwnn.symbolic.params import ControllerParams
from srwnn.verification.certificates.arb import arb_compile, interval, pow_int
from srwnn.verification.certificates.region import certify_region, counterexample

D = paper_design()
P = D.params


def _bound(p: ControllerParams, E1, E2, dh):
    """The bound written by hand (the oracle), vectorised."""
    extra = 0.0 if p.beta == 0 else dh * p.beta * np.abs(E2) / (np.abs(E2) + p.beta)
    return -p.k1 * E1**2 - p.k2 * E2**2 + extra


def _exact_bound(p: ControllerParams, E1: float, E2: float, dh: float) -> Fraction:
    E1, E2, dh = Fraction(E1), Fraction(E2), Fraction(dh)
    k1, k2, beta = Fraction(p.k1), Fraction(p.k2), Fraction(p.beta)
    return -k1 * E1**2 - k2 * E2**2 + dh * beta * abs(E2) / (abs(E2) + beta)


def _sample(box, n: int, rng: np.random.Generator) -> np.ndarray:
    lo = np.array([b[0] for b in box])
    hi = np.array([b[1] for b in box])
    return lo + (hi - lo) * rng.random((n, 3))


def test_table1_certificate_agrees_with_dense_sampling() -> None:
    cert = certify_region(D, max_depth=12)
    assert not cert.certified
    rng = np.random.default_rng(0)
    residual = set(cert.residual_boxes)
    # certified boxes: the bound is < 0 at every sampled point
    pts = _sample(cert.box, 40000, rng)
    vals = _bound(P, *pts.T)
    inside_residual = np.zeros(len(pts), dtype=bool)
    for b in residual:
        m = np.all([(pts[:, k] >= b[k][0]) & (pts[:, k] <= b[k][1]) for k in range(3)], axis=0)
        inside_residual |= m
    assert np.all(vals[~inside_residual] < 0)
    # every sampled point with bound >= 0 lies in the residual set
    assert np.all(inside_residual[vals >= 0])
    assert np.any(vals >= 0)
    bb = cert.residual_bounding_box
    for k in range(3):
        assert np.all(pts[vals >= 0, k] >= bb[k][0]) and np.all(pts[vals >= 0, k] <= bb[k][1])
    # the counterexample, re-checked with Python fractions
    ce = cert.counterexample
    assert _exact_bound(P, ce["E1"], ce["E2"], ce["delta_u_hat"]) >= 0
    assert Fraction(sp.Rational(ce["value"]).p, sp.Rational(ce["value"]).q) == _exact_bound(
        P, ce["E1"], ce["E2"], ce["delta_u_hat"])


def test_positive_box_is_not_certified() -> None:
    box = ((0.0, 0.01), (0.05, 0.1), (0.9, 1.0))
    rng = np.random.default_rng(1)
    assert np.all(_bound(P, *_sample(box, 2000, rng).T) > 0)  # the bound is positive there
    cert = certify_region(D, box)
    assert not cert.certified
    assert cert.n_refuted >= 1
    assert cert.counterexample["value_float"] > 0


def test_negative_box_is_certified() -> None:
    box = ((1.0, 2.0), (1.5, 2.0), (0.0, 1.0))
    rng = np.random.default_rng(2)
    assert np.all(_bound(P, *_sample(box, 2000, rng).T) < 0)
    cert = certify_region(D, box)
    assert cert.certified and cert.counterexample is None and cert.certified_fraction == 1.0


def test_theorem1_claim_holds_for_beta_zero_only() -> None:
    zero = certify_region(D.replace(beta=0.0), target="theorem1")
    assert zero.certified
    table1 = certify_region(D, target="theorem1", max_evaluations=3000)
    assert not table1.certified
    ce = table1.counterexample
    excess = _exact_bound(P, ce["E1"], ce["E2"], ce["delta_u_hat"]) - (
        -Fraction(P.k1) * Fraction(ce["E1"]) ** 2 - Fraction(P.k2) * Fraction(ce["E2"]) ** 2)
    assert excess > 0


def test_beta_zero_residual_is_the_origin() -> None:
    cert = certify_region(D.replace(beta=0.0), max_depth=12)
    assert not cert.certified  # the bound is 0 at E1 = E2 = 0
    assert cert.counterexample["value_float"] == 0.0
    assert cert.residual_radius < 0.5


def test_arb_evaluation_encloses() -> None:
    x = sp.Symbol("x", real=True)
    f = arb_compile(sp.Abs(x) ** 2 - x**3 + sp.exp(x) / (1 + sp.Abs(x)), [x])
    ball = flint.arb(0).union(flint.arb(1.5))
    out = f([ball])
    for v in np.linspace(0, 1.5, 200):
        assert out.contains(flint.arb(float(abs(v) ** 2 - v**3 + np.exp(v) / (1 + abs(v)))))


@pytest.mark.parametrize("box", [((0, 1), (0, 1)), ((1, 0), (0, 1), (0, 1)),
                                 ((0, float("inf")), (0, 1), (0, 1))])
def test_bad_box(box) -> None:
    with pytest.raises(ValueError, match="box"):
        certify_region(D, box)


def test_certify_region_refuses_params() -> None:
    with pytest.raises(ValueError, match="design must be a Design"):
        certify_region(P)


def test_float_constants_keep_their_precision() -> None:
    # a 60-digit Float becomes a ball around its exact value, not a point at a double
    f = sp.Float("0.1", 60)
    out = arb_compile(f, [])([])
    q = sp.Rational(f)
    with flint.ctx.workprec(400):
        exact = flint.arb(int(q.p)) / int(q.q)
    assert out.contains(exact)
    assert not flint.arb(float(f)).contains(exact)


def test_counterexample_of_a_non_rational_value_is_decided_on_a_ball() -> None:
    E1, E2, dh = sp.symbols("E1 E2 delta_u_hat", real=True)
    box = ((1.0, 2.0), (0.0, 1.0), (0.0, 1.0))
    ce = counterexample(sp.exp(E1) - 2, [E1, E2, dh], [box], "negative")
    assert ce is not None and ce["value_float"] > 0 and "+/-" in ce["value"]
    # exp(E1) - 8 < 0 on the whole box: no point is a counterexample
    assert counterexample(sp.exp(E1) - 8, [E1, E2, dh], [box], "negative") is None


@pytest.mark.parametrize(("lo", "hi"), [(-0.1, 0.3), (0.0, 0.3), (-0.3, 0.0), (-1e-300, 1.0)])
def test_even_powers_of_a_ball_around_zero_keep_zero(lo: float, hi: float) -> None:
    for n in (2, 4):
        out = pow_int(interval(lo, hi), n)
        assert out.lower() <= 0 and out.upper() >= max(lo**n, hi**n)
