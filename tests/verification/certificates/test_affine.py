"""Affine arithmetic over SX graphs: every enclosure holds the values at sampled points."""

import casadi as ca
import numpy as np
import pytest

from srwnn.symbolic.design import paper_design
from srwnn.verification.certificates import affine as aa
from srwnn.verification.certificates.sampled import law_function


def _check(f: ca.Function, lo: list, hi: list, n_pts: int = 400, cells: int = 7) -> None:
    rng = np.random.default_rng(1)
    k = sum(len(v) for v in lo)
    # several boxes at once: each a random sub-box of the given one
    u = rng.uniform(size=(cells, k, 2))
    flat_lo, flat_hi = np.concatenate(lo), np.concatenate(hi)
    a = flat_lo + (flat_hi - flat_lo) * u.min(axis=2)
    b = flat_lo + (flat_hi - flat_lo) * u.max(axis=2)
    forms, s = [], 0
    for v in lo:
        forms.append([aa.from_box(a[:, s + j], b[:, s + j], k, s + j) for j in range(len(v))])
        s += len(v)
    outs = aa.evaluate(f, forms)
    for c in range(cells):
        pts = a[c] + (b[c] - a[c]) * rng.uniform(size=(n_pts, k))
        s, args = 0, []
        for v in lo:
            args.append(pts[:, s:s + len(v)].T)
            s += len(v)
        vals = f.map(n_pts)(*args)
        for i, row in enumerate(outs):
            got = np.asarray(vals[i] if f.n_out() > 1 else vals).reshape(len(row), n_pts)
            for j, form in enumerate(row):
                assert np.all(got[j] >= form.lo[c] - 1e-12), (i, j)
                assert np.all(got[j] <= form.hi[c] + 1e-12), (i, j)


@pytest.mark.parametrize("expr", ["exp", "inv", "fabs", "sq", "sin", "cos", "sqrt", "fmax",
                                  "lt", "sign", "mul"])
def test_unary_and_binary_rules_enclose(expr):
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    e = {"exp": ca.exp(x - y), "inv": 1 / (x + 3), "fabs": ca.fabs(x - 0.3 * y),
         "sq": (x - y) ** 2, "sin": ca.sin(3 * x), "cos": ca.cos(x * y),
         "sqrt": ca.sqrt(x + 2.5), "fmax": ca.fmin(ca.fmax(x, y * 0.5), 0.4),
         "lt": (x < y) * y, "sign": ca.sign(x) * y, "mul": x * y - y * x + x}[expr]
    f = ca.Function("f", [x, y], [e])
    _check(f, [[-2.0], [-1.0]], [[2.0], [1.5]])


def test_the_law_graph_is_enclosed():
    f = law_function(paper_design(k1=5.0, k2=2.0))
    _check(f, [[-0.5, -0.5], [-0.2, -0.05, -0.02], [-1.0], [0.0, 0.0, 0.0]],
           [[0.5, 0.5], [0.2, 0.05, 0.02], [1.0], [0.5, 0.5, 0.5]])


def test_correlation_is_kept():
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [x - x, (x + 1) - x])
    (a,), (b,) = aa.evaluate(f, [[aa.from_box(np.array([-5.0]), np.array([5.0]), 1, 0)]])
    assert abs(a.hi[0]) < 1e-12 and abs(b.hi[0] - 1) < 1e-12


def test_a_division_by_a_range_with_zero_is_refused():
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [1 / x])
    with pytest.raises(aa.AffineError):
        aa.evaluate(f, [[aa.from_box(np.array([-1.0]), np.array([1.0]), 1, 0)]])
