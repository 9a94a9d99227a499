"""Run a package's own closed-loop rollout (a part of ``srwnn check-package``).

The rest of check-package certifies the step (against CasADi's VM within the rounding bound,
its safety contract by fault injection). ``srwnn_rollout`` and ``srwnn_rollout_batch`` were
only compiled, and ``example_main`` calls the rollout without a state log, so a loop that
logs the state before the sample instead of after passed (the mutation run's "C rollout logs
the old state", issue 20). Here the package's compiled C runs the manifest's scenario, as
``example_main`` does (``z0``, ``n_steps`` samples at ``t_n = n T`` rounded to the package's
precision), and is compared:

1. **with its own sample chained**: ``srwnn_sample`` applied ``n_steps`` times from the same
   ``z0``, in the package's precision. Both run the same compiled sample, so the states and
   the logs must agree **bit for bit**: any difference is the rollout's loop (a state or a log
   from the wrong sample, a row or a run at the wrong offset). ``srwnn_rollout_batch`` runs
   two rows (``z0`` and the state after the first sample, each against its own chain) in one
   call: its states, logs, final states and finite-sample counts bit for bit too, and its
   mean squares of the log rows within ``2 (n + 2) u`` of the chained logs' (``u`` the unit
   roundoff; recursive summation of ``n`` non-negative terms errs by at most
   ``gamma_(n-1) sum``, Higham, *Accuracy and Stability of Numerical Algorithms*, ch. 4, plus
   the squares' and the division's roundings).
2. **with the design's CasADi graphs** (the VM, in double): each sample of ``srwnn_rollout``
   against ``sampled_step_function`` from the C's own state before it and the same time,
   within ``SAMPLE_RTOL[precision] (1 + |VM|)`` entrywise (one sample's rounding, never
   compounded); in double also the whole rollout against ``rollout_function`` from the same
   ``z0``, within ``ROLLOUT_RTOL (1 + |VM|)``. In single precision the whole rollout is not
   compared: the rounding compounds through the closed loop by a factor that depends on the
   loop (measured 4e-3 relative on examples/nomoto.toml's 600 samples, 2e-2 on an order-3
   chain as it diverges, while each of their samples stays within 6e-6). The 0/1
   ``saturated`` log is not compared at samples where the VM's ``|delta_unsat|`` is within
   the tolerance of the rudder limit (there either flag is a rounding of the same command).

A loop that diverges is compared up to the sample where its state stopped being finite; the
rollout must report the divergence at the sample where the chained sample refused.
"""

from __future__ import annotations

import numpy as np

from srwnn.numeric.codegen.binding import BatchRollout, CompiledController
from srwnn.numeric.codegen.status import ControllerFaultError
from srwnn.numeric.simulate.rollout import LOG_FIELDS, rollout_function, sampled_step_function
from srwnn.numeric.state import state_names
from srwnn.symbolic.errors import DivergenceError, SrwnnError
from srwnn.symbolic.scenarios.catalog import Scenario

#: Tolerance of a double package's whole rollout from ``z0`` against the VM's, entrywise
#: ``|C - VM| <= rtol (1 + |VM|)``: the compiled C runs the VM's operations in the VM's order
#: (measured 0 on every design tried); 1e-9, the unit tests' (tests/numeric/
#: test_compiled_equivalence.py), leaves room for a compiler that fuses multiply-adds.
ROLLOUT_RTOL = 1e-9
#: Tolerance of each sample of the package's rollout against the VM's sample from the same
#: (the C's own) state and time: one sample's rounding, not compounded. Single: measured at
#: most 6e-6 on eight designs (docs/verification.md); a state from the wrong sample misses by
#: its change over one period.
SAMPLE_RTOL = {"double": 1e-9, "single": 1e-4}


def sample_times(n_steps: int, T: float, dtype: type) -> np.ndarray:
    """``t_n = n T`` computed in double and rounded to the package's precision, as
    ``example_main`` computes them."""
    return (np.arange(n_steps, dtype=float) * T).astype(dtype)


def chained(ctrl: CompiledController, z0: np.ndarray, t: np.ndarray
            ) -> tuple[np.ndarray, np.ndarray, int]:
    """``srwnn_sample`` applied at every time of ``t`` from ``z0``.

    Returns
    -------
    (Z, LOG, k)
        ``n_z x n`` states after each sample and ``N_LOG x n`` logs, in the package's
        precision; ``k`` the samples before the first refused one (``n`` if none was: a
        refused sample and every later column are NaN).
    """
    Z = np.full((ctrl.n_z, t.size), np.nan, ctrl.dtype)
    LOG = np.full((ctrl.sizes["N_LOG"], t.size), np.nan, ctrl.dtype)
    z = z0
    for k, tk in enumerate(t):
        try:
            z, LOG[:, k] = ctrl.sample(z, tk)
        except ControllerFaultError:  # a non-finite state or log: the loop diverged here
            LOG[:, k] = np.nan
            return Z, LOG, k
        Z[:, k] = z
    return Z, LOG, t.size


def first_difference(what: str, got: np.ndarray, want: np.ndarray, rows: list[str],
                     k: int) -> str | None:
    """``None`` if the first ``k`` columns are equal bit for bit, else the first entry that is
    not (``what[row]`` at sample ``n``: got vs want)."""
    a, b = got[:, :k], want[:, :k]
    if a.shape == b.shape and np.array_equal(a, b):
        return None
    if a.shape != b.shape:
        return f"{what}: shape {got.shape}, want {want.shape}"
    i, n = (int(v[0]) for v in np.nonzero(a != b))
    return f"{what}[{rows[i]}] at sample {n}: {float(a[i, n])!r}, want {float(b[i, n])!r}"


def check_rollout(ctrl: CompiledController, z0: object, n_steps: int, scenario: Scenario,
                  failures: list[str], passed: list[str], skipped: list[str]) -> None:
    """Run the package's rollouts and compare them with its chained sample and the VM.

    Parameters
    ----------
    ctrl : CompiledController
        The package's own C, compiled from the files on disk; ``ctrl.design`` the design
        rebuilt from the manifest.
    z0 : array_like
        The manifest's initial state.
    n_steps : int
        The manifest's samples (``example_main``'s).
    scenario : Scenario
    failures, passed, skipped : list of str
        Appended to: one line for the chained comparison, one for each VM comparison (the
        whole rollout's is skipped in single precision, with the reason).
    """
    design, dt = ctrl.design, ctrl.dtype
    t = sample_times(n_steps, design.params.T, dt)
    z0 = np.asarray(z0, dtype=float).astype(dt)
    states, logs = state_names(design), list(LOG_FIELDS)
    try:
        Zc, Lc, k = chained(ctrl, z0, t)
    except ValueError as exc:  # a status the sample of a finite state never returns
        failures.append(f"C rollout not run: its srwnn_sample refused a finite state ({exc})")
        return
    diffs: list[str | None] = []
    Z = LOG = None
    try:
        Z, LOG = ctrl.rollout(z0, t)
    except DivergenceError as exc:
        if k == n_steps:
            diffs.append(f"srwnn_rollout diverged ({exc}), its chained sample did not")
        elif exc.time != float(t[k]) + design.params.T:
            diffs.append(f"srwnn_rollout diverged at t = {exc.time!r} s, its chained sample "
                         f"at sample {k} (t = {float(t[k]) + design.params.T!r} s)")
    except (ValueError, SrwnnError) as exc:  # any other status: the rollout refused
        diffs.append(f"srwnn_rollout refused ({exc})")
    else:
        if k < n_steps:
            diffs.append(f"srwnn_rollout ran all {n_steps} samples, the chained sample "
                         f"refused sample {k}")
        diffs += [first_difference("srwnn_rollout Z", Z, Zc, states, k),
                  first_difference("srwnn_rollout LOG", LOG, Lc, logs, k)]
    batch, res = _batch(ctrl, z0, (Zc, Lc, k), t, states, logs)
    diffs = [d for d in diffs + batch if d]
    ran = f"{k} of {n_steps} samples (the loop diverges there)" if k < n_steps else (
        f"{n_steps} samples")
    if diffs:
        failures.append(f"C rollout vs its own srwnn_sample chained from z0 ({ran}, "
                        f"{ctrl.precision}): " + "; ".join(diffs))
    else:
        passed.append(f"C rollout vs its own srwnn_sample chained from z0: srwnn_rollout and "
                      f"srwnn_rollout_batch equal it bit for bit ({ran}, states and logs, "
                      f"{ctrl.precision})")
    if Z is None:  # srwnn_rollout raised: the batch kept the run
        if res is None:
            return  # both refused (the line above says so): nothing to hold against the VM
        Z, LOG = res.Z[0], res.LOG[0]
    _against_vm(ctrl, Z, LOG, k, z0, t, scenario, states, (failures, passed, skipped))


def _batch(ctrl: CompiledController, z0: np.ndarray, chain: tuple[np.ndarray, np.ndarray, int],
           t: np.ndarray, states: list[str], logs: list[str]
           ) -> tuple[list[str | None], BatchRollout | None]:
    """``srwnn_rollout_batch`` in one call on ``z0`` and (a second, different run) the state
    after the first sample, each against its own chained sample."""
    n = t.size
    rows, starts = [chain], [z0]
    if chain[2]:
        rows.append(chained(ctrl, chain[0][:, 0], t))
        starts.append(chain[0][:, 0])
    try:
        res = ctrl.rollout_batch(np.stack(starts), t, full=True, threads=1)
    except (ValueError, SrwnnError) as exc:  # a divergence is data (n_finite), not a status
        return [f"srwnn_rollout_batch refused ({exc})"], None
    out: list[str | None] = []
    u = float(np.finfo(ctrl.dtype).eps) / 2
    for b, (Zr, Lr, kr) in enumerate(rows):
        what = f"srwnn_rollout_batch run {b}"
        if int(res.n_finite[b]) != kr:
            out.append(f"{what}: {int(res.n_finite[b])} finite samples, want {kr}")
        out += [first_difference(f"{what} Z", res.Z[b], Zr, states, kr),
                first_difference(f"{what} LOG", res.LOG[b], Lr, logs, kr)]
        if kr < n:
            continue
        out.append(first_difference(f"{what} z_final", res.z_final[b][:, None],
                                    Zr[:, -1:], states, 1))
        want = np.sum(Lr.astype(float) ** 2, axis=1) / n
        tol = 2 * (n + 2) * u * want + n * float(np.finfo(ctrl.dtype).tiny)
        bad = np.flatnonzero(~(np.abs(res.log_ms[b] - want) <= tol))
        if bad.size:
            i = int(bad[0])
            out.append(f"{what} mean square of {logs[i]}: {float(res.log_ms[b][i])!r}, "
                       f"want {float(want[i])!r} within {float(tol[i]):.3g}")
    return out, res


def _against_vm(ctrl: CompiledController, Z: np.ndarray, LOG: np.ndarray, k: int,
                z0: np.ndarray, t: np.ndarray, scenario: Scenario, states: list[str],
                report: tuple[list[str], list[str], list[str]]) -> None:
    """The package's ``srwnn_rollout`` (its first ``k`` samples) against the design's CasADi
    sample from each of its own states, and (double) the CasADi rollout from ``z0``."""
    if k == 0:
        return  # the first sample was refused: nothing ran (the chained line says so)
    design, failures, passed, skipped = ctrl.design, *report
    tf = t.astype(float)[None, :]
    prev = np.hstack([z0[:, None], Z[:, :k - 1]]).astype(float)
    one = sampled_step_function(design, scenario).map(k)(prev, tf[:, :k])
    line = _within(design, Z, LOG, one, k, states, SAMPLE_RTOL[ctrl.precision])
    (passed if _holds(line) else failures).append(
        f"C rollout vs the design's CasADi sample (VM) from each of its own states, {k} "
        f"samples ({ctrl.precision}): {line}")
    if ctrl.precision != "double":
        skipped.append("C rollout vs the design's CasADi rollout from z0: compared in double "
                       "only (in single the rounding compounds through the closed loop by "
                       "how much depends on the loop; each sample is compared instead)")
        return
    whole = rollout_function(design, scenario, t.size)(z0.astype(float), tf)
    line = _within(design, Z, LOG, whole, k, states, ROLLOUT_RTOL)
    (passed if _holds(line) else failures).append(
        f"C rollout vs the design's CasADi rollout (VM) from z0, {k} samples: {line}")


def _within(design: object, Z: np.ndarray, LOG: np.ndarray, vm: tuple, k: int,
            states: list[str], rtol: float) -> str:
    """``"max |C - VM| / (1 + |VM|) = e within rtol"``, or (a failure) where it exceeds and
    at how many samples the 0/1 ``saturated`` flag differs."""
    worst, where, flag = 0.0, "", np.zeros(0, dtype=int)
    for what, got, want, rows in (("Z", Z, vm[0], states), ("LOG", LOG, vm[1], LOG_FIELDS)):
        want = np.asarray(want, dtype=float)[:, :k]
        with np.errstate(invalid="ignore"):
            err = np.abs(got[:, :k].astype(float) - want) / (1 + np.abs(want))
        err[np.isnan(err)] = np.inf  # one side not finite where the other is
        if what == "LOG":
            s = LOG_FIELDS.index("saturated")
            if design.params.saturated:
                # the flag of a command within rounding of the limit may go either way
                lim = design.params.delta_max
                unsat = np.abs(want[LOG_FIELDS.index("delta_unsat")])
                err[s, np.abs(unsat - lim) <= rtol * (1 + lim)] = 0.0
            flag, err[s] = np.flatnonzero(err[s] > rtol), 0.0
        if err.max() > worst:
            i, n = np.unravel_index(int(np.argmax(err)), err.shape)
            worst = float(err[i, n])
            where = (f" at {what}[{rows[i]}], sample {n}: {float(got[i, n])!r} vs VM "
                     f"{float(want[i, n])!r}")
    line = (f"max |C - VM| / (1 + |VM|) = {worst:.3g}"
            + (f" within {rtol:g}" if worst <= rtol else f"{where} EXCEEDS {rtol:g}"))
    if flag.size:
        line += (f"; the saturated flag disagrees with the VM's at {flag.size} samples (first: "
                 f"sample {int(flag[0])})")
    return line


def _holds(line: str) -> bool:
    return "EXCEEDS" not in line and "flag disagrees" not in line
