"""verification.proofs.piecewise: exact case splits on Max, Min, Piecewise; budget."""

from __future__ import annotations

import threading
import time

import sympy as sp

from srwnn.verification.proofs.budget import within_budget
from srwnn.verification.proofs.piecewise import (
    canonical,
    decide_zero,
    groups,
    infeasible,
    opaque_branches,
)
from srwnn.verification.proofs.witness import evaluate

x, y = sp.symbols("x y", real=True)
e0 = sp.Symbol("e0", positive=True)


def _step(cond: sp.Basic) -> sp.Expr:
    return sp.Piecewise((1, cond), (0, True), evaluate=False)


def test_a_true_piecewise_identity_is_proved() -> None:
    assert decide_zero(sp.Max(x, 0, evaluate=False) + sp.Min(x, 0, evaluate=False) - x
                       ).verdict == "proved"
    # the dead zone, written twice: min(max(|E2|/e0 - 1, 0), 1) and the three branches
    a = sp.Abs(y)
    rates = sp.Min(sp.Max(a / e0 - 1, 0, evaluate=False), 1, evaluate=False)
    stated = sp.Piecewise((0, a <= e0), (1, a >= 2 * e0), ((a - e0) / e0, True))
    d = decide_zero(rates - stated)
    assert d.verdict == "proved" and d.cases >= 3, d


def test_a_wrong_identity_is_refuted_with_a_point() -> None:
    a = sp.Abs(y)
    rates = sp.Min(sp.Max(a / e0 - 1, 0, evaluate=False), 1, evaluate=False)
    wrong = sp.Piecewise((0, a <= e0), (1, a >= 3 * e0), ((a - e0) / e0, True))  # 3 e0
    d = decide_zero(rates - wrong)
    assert d.verdict == "disproved" and set(d.witness) >= {"y", "e0"}, d
    point = {sp.Symbol(k, real=True) if k == "y" else e0: sp.Float(v, 30)
             for k, v in d.witness.items()}
    assert abs(sp.N((rates - wrong).subs(point))) > 0


def test_an_impossible_region_is_shown_impossible() -> None:
    """f > 0 and ||u||^2 <= 1e-300 cannot hold when f = 11 ||u||^2 / M^2 - 10, M > 0.05
    (the projection's guard): the guarded and the unguarded quotient agree."""
    u = sp.symbols("u0:3", real=True)
    m = sp.Symbol("m", positive=True)
    M = sp.Rational(1, 20) + m
    uu = sum(v**2 for v in u)
    f = 11 * uu / M**2 - 10
    floor = sp.Rational(1, 10**300)
    assert infeasible([(f, True), (floor - uu, False)])
    assert not infeasible([(f, True), (uu - floor, False)])
    guarded = sp.Max(f, 0, evaluate=False) / sp.Max(uu, floor, evaluate=False)
    plain = sp.Piecewise((f / uu, f > 0), (0, True), evaluate=False)
    d = decide_zero(guarded - plain)
    assert d.verdict == "proved" and d.infeasible >= 1, d


def test_keys_meet_when_written_differently() -> None:
    c = sp.Symbol("c", positive=True)
    assert canonical(c * (x - y))[0] == canonical(y - x)[0]
    assert canonical(c * (x - y))[1] == -canonical(y - x)[1]


def test_groups_opaque_and_evaluate() -> None:
    a, b = sp.Max(x, 0, evaluate=False), sp.Max(y, 1, evaluate=False)
    assert sorted(map(sorted, groups([a, b, a + 1]))) == [[0, 2], [1]]
    o = opaque_branches([a + b, 2 * a])
    assert not o[0].atoms(sp.Max) and (o[1] / 2).free_symbols <= o[0].free_symbols
    assert evaluate(sp.Piecewise((x, x > 1), (2, True), evaluate=False), {x: 3}) == 3


def test_the_budget_stops_work_and_says_so() -> None:
    z = sp.Symbol("z")

    def slow():
        return sp.expand((z + 1) ** 4000 * (z - 1) ** 4000)

    t0 = time.perf_counter()
    r = within_budget(slow, 0.3)
    assert r.timed_out and r.value is None and time.perf_counter() - t0 < 5
    assert within_budget(lambda: 7, 5).value == 7
    out = []
    worker = threading.Thread(target=lambda: out.append(within_budget(slow, 0.3)))
    worker.start()
    worker.join(20)
    assert out and out[0].timed_out and out[0].how == "process"
