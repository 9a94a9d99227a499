"""The compiled controller equals the CasADi design: step, rollout, batch, simulate."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from srwnn.numeric.codegen.binding import CompiledController
from srwnn.numeric.codegen.compile import compile_cached
from srwnn.numeric.codegen.load import (
    build_controller,
    compiled_rollout,
    compiled_rollout_batch,
)
from srwnn.numeric.codegen.status import ControllerFaultError
from srwnn.numeric.simulate.rollout import LOG_FIELDS, rollout_function
from srwnn.numeric.simulate.run import simulate
from srwnn.numeric.state import state_layout
from srwnn.symbolic.controller import controller_step_function
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.errors import CompilationError
from srwnn.symbolic.networks.approximator import srwnn_parameter_layout
from srwnn.symbolic.scenarios.catalog import paper_scenario

ROWS = 25  # inputs per hypothesis example
RTOL = 1e-12
PAPER = paper_design()


def _draw(design: Design, seed: int) -> np.ndarray:
    return design.approximator.init(np.random.default_rng(seed))


@pytest.fixture(scope="module", autouse=True)
def _private_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    mp = pytest.MonkeyPatch()
    mp.setenv("SRWNN_CACHE_DIR", str(tmp_path_factory.mktemp("srwnn-cache")))
    yield
    mp.undo()


@pytest.fixture(scope="module")
def ctrl() -> CompiledController:
    return build_controller(PAPER, paper_scenario())


def relative_violations(got: np.ndarray, want: np.ndarray, rtol: float = RTOL) -> int:
    """Entries where ``|got - want| > rtol |want|`` (non-finite entries must match)."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    fin = np.isfinite(want)
    bad = np.zeros(want.shape, dtype=bool)
    with np.errstate(invalid="ignore"):
        bad[fin] = ~(np.abs(got[fin] - want[fin]) <= rtol * np.abs(want[fin]))
    nan_w = np.isnan(want)
    bad[nan_w] = ~np.isnan(got[nan_w])
    inf_w = np.isinf(want)
    bad[inf_w] = got[inf_w] != want[inf_w]
    return int(bad.sum())


def _wide(lo_exp: int, hi_exp: int, shape: tuple[int, ...]) -> st.SearchStrategy:
    """Values m 10^e, m in [-1, 1], e integer in [lo_exp, hi_exp]: many decades, ends kept."""
    mant = arrays(np.float64, shape, elements=st.floats(-1.0, 1.0, width=64))
    expo = arrays(np.int64, shape, elements=st.integers(lo_exp, hi_exp))
    return st.tuples(mant, expo).map(lambda me: me[0] * 10.0 ** me[1])


def step_inputs(design: Design, rows: int = ROWS) -> st.SearchStrategy:
    """Batches of valid, often extreme, step inputs (one column per row of inputs).

    psi up to 1e3 rad, r up to 1e2 rad/s, reference up to 1e3; a, m, w up to 1e3; dilations
    d in [1e-3, 1e3] (Section IV: d > 0); theta up to 10; |mem| <= 1 (wavelet outputs);
    theta_u >= 0 up to 1e2 (eq. 26 only grows it).
    """
    lay = srwnn_parameter_layout(design.approximator)
    nq = lay.n_pairs

    def build(parts: tuple[np.ndarray, ...]) -> list[np.ndarray]:
        x, ref, a, m, d, th, w, mem, thu, *sens = parts
        x = x * np.array([[1.0], [0.1]])
        A = np.vstack([a, m, 1e-3 + np.abs(d), th, w])
        # sens: d(mem)/dA per row as CasADi's column-major vec of the nq x n_A matrix
        return [x, ref, A, np.clip(mem, -1.0, 1.0), np.abs(thu), *sens]

    extra = [_wide(-6, 1, (nq * lay.size, rows))] if design.approximator.recurrent else []
    return st.tuples(
        _wide(-6, 3, (2, rows)), _wide(-6, 3, (3, rows)), _wide(-6, 3, (lay.n_inputs, rows)),
        _wide(-6, 3, (nq, rows)), _wide(-3, 3, (nq, rows)), _wide(-6, 1, (nq, rows)),
        _wide(-6, 3, (lay.n_wavelets, rows)), _wide(-6, 0, (nq, rows)),
        _wide(-6, 2, (3, rows)), *extra,
    ).map(build)


def compare_batch(c: CompiledController, f_map: ca.Function, cols: list[np.ndarray]) -> int:
    """Violations of the compiled step against ``f_map`` (the VM's ``map``) on every row."""
    rows = cols[0].shape[1]
    vm_in = list(cols)
    if len(cols) == 6:  # the recurrent sensitivity enters the map as horzcat of matrices
        nq = cols[3].shape[0]
        vm_in[5] = np.hstack([cols[5][:, j].reshape(nq, -1, order="F") for j in range(rows)])
    want = [np.asarray(v, dtype=float) for v in f_map(*vm_in)]
    bad = 0
    for j in range(rows):
        vm = [w[:, j * (w.shape[1] // rows):(j + 1) * (w.shape[1] // rows)] for w in want]
        if not all(np.all(np.abs(v) <= c.input_max) for v in vm[1:]):
            # the VM's state left the input range: the C's contract is to refuse the step
            with pytest.raises(ControllerFaultError, match="SRWNN_ERR_(OUTPUT_RANGE|NONFINITE)"):
                c.step(*[col[:, j] for col in cols])
            continue
        got = c.step(*[col[:, j] for col in cols])
        for g, w in zip(got, vm, strict=True):
            bad += relative_violations(np.asarray(g, dtype=float).reshape(w.shape), w)
    return bad


def run_hypothesis(c: CompiledController, design: Design, examples: int) -> int:
    f_map = controller_step_function(design).map(ROWS)
    seen: list[int] = []

    @settings(max_examples=examples, deadline=None, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
    @given(cols=step_inputs(design))
    def check(cols: list[np.ndarray]) -> None:
        assert compare_batch(c, f_map, cols) == 0
        seen.append(cols[0].shape[1])

    check()
    return sum(seen)


def test_step_equals_casadi_vm_on_10000_inputs(ctrl: CompiledController) -> None:
    n = run_hypothesis(ctrl, PAPER, 10_000 // ROWS)
    assert n >= 10_000


def test_step_equals_vm_larger_and_recurrent_networks() -> None:
    for design in (paper_design(n_wavelets=4), paper_design(n_wavelets=2,
                                                            gradient="recurrent")):
        c = build_controller(design, paper_scenario(), opt=("-O1",))
        assert run_hypothesis(c, design, 20) >= 20 * ROWS


def test_comparison_fails_on_a_wrong_design(ctrl: CompiledController) -> None:
    """The same comparison flags a controller built with a different adaptation gain."""
    rng = np.random.default_rng(11)
    A = np.vstack([rng.uniform(-1, 1, (4, ROWS)), rng.uniform(0.1, 1, (2, ROWS)),
                   rng.uniform(-1, 1, (3, ROWS))])
    cols = [rng.uniform(-3, 3, (2, ROWS)), rng.uniform(-3, 3, (3, ROWS)), A,
            rng.uniform(-0.6, 0.6, (2, ROWS)), rng.uniform(0, 1, (3, ROWS))]
    f_map = controller_step_function(PAPER).map(ROWS)
    assert compare_batch(ctrl, f_map, cols) == 0  # the right design passes on these inputs
    for wrong in (paper_design(lambda1=0.002), paper_design(k2=0.31)):
        f_map = controller_step_function(wrong).map(ROWS)
        assert compare_batch(ctrl, f_map, cols) > 0


def _z0(design: Design, seed: int) -> np.ndarray:
    sc = paper_scenario()
    return state_layout(design).pack([sc.psi0, sc.r0], _draw(design, seed))


@pytest.mark.parametrize("disturbance", [True, False])
def test_rollout_equals_rollout_function(disturbance: bool) -> None:
    design, sc = PAPER, paper_scenario(disturbance)
    n = sc.n_samples(design.params.T)
    t = np.arange(n) * design.params.T
    ours = compiled_rollout(design, sc, n)
    ref = rollout_function(design, sc, n)
    for seed in (0, 1, 2):
        z0 = _z0(design, seed)
        Z, LOG = ours(z0, t)
        Zr, LOGr = (np.asarray(v) for v in ref(z0, t[None, :]))
        assert Z.shape == Zr.shape == (z0.size, n) and LOG.shape == (len(LOG_FIELDS), n)
        assert np.max(np.abs(Z[0] - Zr[0])) <= 1e-9
        assert relative_violations(Z, Zr, 1e-9) == 0 and relative_violations(LOG, LOGr, 1e-9) == 0


def test_rollout_check_fails_on_a_wrong_loop() -> None:
    """A rollout compiled without the disturbance misses the VM's by far more than 1e-9."""
    n = paper_scenario().n_samples(PAPER.params.T)
    t = np.arange(n) * PAPER.params.T
    z0 = _z0(PAPER, 0)
    Z, _ = compiled_rollout(PAPER, paper_scenario(False), n)(z0, t)
    Zr, _ = rollout_function(PAPER, paper_scenario(True), n)(z0, t[None, :])
    assert np.max(np.abs(Z[0] - np.asarray(Zr)[0])) > 1e-9


def test_recurrent_rollout_equals_rollout_function() -> None:
    design, sc = paper_design(n_wavelets=2, gradient="recurrent"), paper_scenario()
    n = 200
    t = np.arange(n) * design.params.T
    z0 = _z0(design, 0)
    Z, LOG = compiled_rollout(design, sc, n)(z0, t)
    Zr, LOGr = (np.asarray(v) for v in rollout_function(design, sc, n)(z0, t[None, :]))
    assert np.max(np.abs(Z[0] - Zr[0])) <= 1e-9 and relative_violations(Z, Zr, 1e-9) == 0


def test_simulate_backends_agree() -> None:
    for seed in (0, 5):
        a = simulate(PAPER, seed=seed, backend="c")
        b = simulate(PAPER, seed=seed, backend="casadi")
        assert np.max(np.abs(a.psi - b.psi)) <= 1e-9
        assert a.mse == pytest.approx(b.mse, rel=1e-12)


def test_the_controller_carries_its_design(ctrl: CompiledController) -> None:
    assert ctrl.design.fingerprint() == PAPER.fingerprint() and ctrl.params == PAPER.params
    with pytest.raises(ValueError, match="design must be a Design"):
        CompiledController(ctrl.library, ctrl.sizes, PAPER.params, ctrl.scenario, ctrl.digest)


def test_batch_equals_single_rollouts(ctrl: CompiledController) -> None:
    n = 600
    t = np.arange(n) * PAPER.params.T
    Z0 = np.array([_z0(PAPER, s) for s in range(5)])
    batch = compiled_rollout_batch(PAPER, paper_scenario(), n)
    two = batch(Z0, t, full=True, threads=2)
    one = batch(Z0, t, threads=1)
    for b in range(5):
        Z, LOG = ctrl.rollout(Z0[b], t)
        assert np.array_equal(two.Z[b], Z) and np.array_equal(two.LOG[b], LOG)
        assert np.array_equal(two.z_final[b], Z[:, -1])
        assert two.mse[b] == pytest.approx(np.mean(LOG[LOG_FIELDS.index("E1")] ** 2), rel=1e-12)
    assert np.array_equal(one.z_final, two.z_final) and one.Z is None
    assert np.all(two.n_finite == n)


def test_batch_counts_samples_before_divergence(ctrl: CompiledController) -> None:
    z0 = _z0(PAPER, 0)
    bad = z0.copy()
    bad[1] = 1e200  # r|r| overflows in the first RK4 stage
    res = ctrl.rollout_batch(np.vstack([z0, bad]), np.arange(50) * 0.1)
    assert res.n_finite.tolist() == [50, 0]


def test_external_loads_the_generated_function(ctrl: CompiledController) -> None:
    f = controller_step_function(PAPER)
    g = ctrl.external("srwnn_casadi_step")
    args = [[1.9, 0.2], [2.0, 0.6, -0.4], _draw(PAPER, 3), [0.1, -0.2], [0.1, 0.0, 0.2]]
    for u, v in zip(f(*args), g(*args), strict=True):
        assert relative_violations(np.asarray(v).ravel(), np.asarray(u).ravel()) == 0
    with pytest.raises(ValueError, match="name"):
        ctrl.external("nope")


def test_bad_input_names_the_field(ctrl: CompiledController) -> None:
    with pytest.raises(ValueError, match="z0"):
        ctrl.rollout(np.zeros(3), np.zeros(4))
    with pytest.raises(ValueError, match="t must have 600"):
        compiled_rollout(PAPER, paper_scenario(), 600)(np.zeros(16), np.zeros(5))
    with pytest.raises(ValueError, match="A must have 9"):
        ctrl.step([0, 0], [0, 0, 0], np.zeros(8), [0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="n_steps"):
        compiled_rollout(PAPER, paper_scenario(), 0)
    with pytest.raises(ValueError, match="t must be finite"):
        ctrl.rollout(np.zeros(16), [0.0, np.nan])
    with pytest.raises(ValueError, match="z0 must be n_batch"):
        ctrl.rollout_batch(np.zeros(16), np.zeros(3))


def test_library_cache_is_keyed_by_source(tmp_path: Path) -> None:
    src = tmp_path / "f.c"
    src.write_text("double f(double x) { return 2.0 * x; }\n")
    a = compile_cached([src], opt=("-O1",), name="t")
    assert compile_cached([src], opt=("-O1",), name="t") == a  # cache hit
    src.write_text("double f(double x) { return 3.0 * x; }\n")
    assert compile_cached([src], opt=("-O1",), name="t") != a  # new source, new entry
    src.write_text("double f(double x) { return x +; }\n")
    with pytest.raises(CompilationError, match="failed"):
        compile_cached([src], opt=("-O1",), name="t")


def test_missing_compiler_and_source_are_reported(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    from srwnn.numeric.codegen import compile as cmod

    with pytest.raises(ValueError, match="sources"):
        compile_cached([tmp_path / "absent.c"])
    monkeypatch.setenv("CC", "no-such-compiler-srwnn")
    with pytest.raises(CompilationError, match="no C compiler"):
        cmod.compiler()
