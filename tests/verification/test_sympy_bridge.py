"""The CasADi -> sympy translator replays graphs exactly."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from srwnn.verification.proofs.sympy_bridge import (
    TranslationError,
    function_to_sympy,
    input_symbols,
    sx_to_sympy,
)


def test_every_supported_operation_evaluates_like_casadi() -> None:
    x = ca.SX.sym("x", 3)
    a, b, c = x[0], x[1], x[2]
    exprs = [
        a + b, a - b, a * b, a / b, -a, ca.exp(a), ca.log(ca.fabs(b) + 1), ca.sqrt(c**2 + 1),
        a**2, 2 * a, 1 / b, ca.sin(a), ca.cos(a), ca.tan(a), ca.atan(a), ca.tanh(b),
        ca.sinh(a), ca.cosh(a), ca.fabs(a), ca.sign(b), ca.fmin(a, b), ca.fmax(a, b),
        ca.fabs(b) ** c, ca.atan2(a, b), ca.floor(a), ca.ceil(b), a < b, a <= b,
        ca.if_else(a < b, a * c, 0), a**3, ca.asin(ca.tanh(a)), ca.erf(b),
        ca.copysign(a, b), ca.hypot(a, b), a == b, a != b, ca.logic_and(a < b, b < c),
        ca.logic_or(a < b, b < c), ca.logic_not(a < b), ca.log1p(ca.fabs(a)), ca.expm1(a),
        ca.asinh(a), ca.acos(ca.tanh(a)), ca.acosh(ca.fabs(a) + 1), ca.atanh(ca.tanh(a) / 2),
    ]
    f = ca.Function("f", [x], [ca.vertcat(*exprs)])
    [m] = function_to_sympy(f)
    syms = input_symbols(f)[0]
    rng = np.random.default_rng(0)
    for _ in range(5):
        pt = rng.uniform(-2, 2, 3)
        num = np.asarray(f(pt)).ravel()
        sym = [float(e.subs(dict(zip(syms, map(sp.Float, pt), strict=True)))) for e in m]
        np.testing.assert_allclose(sym, num, rtol=1e-12, atol=1e-12)


def test_constants_are_exact_and_sparsity_is_kept() -> None:
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [ca.vertcat(0.1 * x, 0, x**2).T, ca.SX(2, 2)])
    out, zero = function_to_sympy(f, [[sp.Symbol("y")]])
    assert out.shape == (1, 3)
    assert out[0, 0] == sp.Rational(0.1) * sp.Symbol("y")
    assert out[0, 0] != sp.Rational(1, 10) * sp.Symbol("y")  # the binary double, not 1/10
    assert out[0, 1] == 0
    assert zero == sp.zeros(2, 2)


def test_sx_to_sympy_names_and_values() -> None:
    v = ca.SX.sym("v", 2)
    w = ca.SX.sym("w")
    [m] = sx_to_sympy([v[0] * w + v[1]], [v, w])
    assert {str(s) for s in m[0].free_symbols} == {"v_0", "v_1", "w"}
    [m2] = sx_to_sympy([v[0] * w], [v, w], [[sp.Integer(3), sp.Integer(0)], [sp.Integer(2)]])
    assert m2[0] == 6


def test_bad_inputs_and_unknown_operations() -> None:
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [ca.erfinv(x)])
    with pytest.raises(TranslationError, match="operation code"):
        function_to_sympy(f)
    g = ca.Function("g", [x], [x])
    with pytest.raises(ValueError, match="inputs"):
        function_to_sympy(g, [[sp.Integer(1)], [sp.Integer(2)]])
    with pytest.raises(ValueError, match=r"inputs\[0\] \(i0\)"):
        function_to_sympy(g, [[]])
