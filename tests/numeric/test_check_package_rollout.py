"""`srwnn check-package` runs the package's own closed-loop rollout (issue 20: the mutation
run's "C rollout logs the old state" was caught only by a unit test).

The rollout and the batch against the package's own ``srwnn_sample`` chained from z0 (bit for
bit), each sample against the design's CasADi sample and, in double, the whole rollout against
CasADi's: a fresh package passes (the paper's design in double and single, a user's
strict-feedback chain, a loop that diverges), a bug planted in the rollout's loop fails the
chained comparison, one planted in the sample fails only the VM's.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import casadi as ca
import pytest

import srwnn
from srwnn.numeric.codegen import sources
from srwnn.numeric.codegen.package import generate_c_package
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.plants.strict_feedback import chain_plant
from srwnn.symbolic.scenarios.catalog import Scenario
from srwnn.verification.certificates.package import PackageReport, certificate, check_package

DESIGN = paper_design()
CHAINED = "C rollout vs its own srwnn_sample chained from z0"
SAMPLE = "C rollout vs the design's CasADi sample (VM)"
WHOLE = "C rollout vs the design's CasADi rollout (VM) from z0"


def _package(out: Path, design: Design = DESIGN, scenario: Scenario | None = None,
             precision: str = "double") -> PackageReport:
    cert = certificate(design, precision, scenario=scenario, n_measure=50, checks=False)
    generate_c_package(design, out, scenario, precision=precision, certificate=cert)
    return check_package(out, checks=False, n_equivalence=100, scenario=scenario)


def _lines(rep: PackageReport, start: str, where: str = "passed") -> list[str]:
    return [line for line in getattr(rep, where) if line.startswith(start)]


def _planted(old: str, new: str) -> Callable[[str], object]:
    """``sources.template`` with ``old`` replaced by ``new`` (once) in the C API template."""
    real = sources.template

    def template(name: str) -> object:
        tmpl = real(name)
        if name != "api.c.tmpl":
            return tmpl
        assert tmpl.template.count(old) == 1
        return type(tmpl)(tmpl.template.replace(old, new))

    return template


def _user_chain() -> tuple[Design, Scenario]:
    """examples/strict_feedback_chain.py's order-3 chain with an SRWNN at step 3, on a sine."""
    f = [lambda x: -0.5 * ca.sin(x[0]), lambda x: 0.0, lambda x: -x[2] + 0.8 * x[0] * x[1]]
    g = [lambda x: 1.0, lambda x: 1.0 + 0.1 * x[0] ** 2, lambda x: 2.0]
    plant = srwnn.StrictFeedbackPlant(f, g, nominal_f=[f[0], f[1], lambda x: -x[2]],
                                      x0=[0.4, 0.0, 0.0], u_max=1.5, name="my chain")
    design = srwnn.backstepping_design(
        plant, gains=[2.0, 2.0, 2.0], approximators={3: srwnn.srwnn_approximator(1, n_inputs=3)},
        params=srwnn.ControllerParams(lambda1=0.5, lambda2=0.05, beta=0.1, delta_max=1.5))
    scenario = srwnn.Scenario(name="sine", disturbance=False, horizon=30.0,
                              heading=lambda t: 0.5 * ca.sin(0.4 * t))
    return design, scenario


@pytest.mark.parametrize("precision", ["double", "single"])
def test_a_fresh_paper_package_runs_its_rollout(tmp_path: Path, precision: str) -> None:
    rep = _package(tmp_path / "p", precision=precision)
    assert rep.ok, rep.failures
    assert len(_lines(rep, CHAINED)) == 1 and "bit for bit (600 samples" in _lines(rep, CHAINED)[0]
    assert len(_lines(rep, SAMPLE)) == 1
    if precision == "double":
        assert "= 0 within" in _lines(rep, WHOLE)[0]
    else:  # the whole trajectory is compared in double only, and the report says why
        assert not _lines(rep, WHOLE) and _lines(rep, "C rollout vs the design's CasADi rollout",
                                                 "skipped")


def test_a_user_chain_and_a_diverging_loop_pass(tmp_path: Path) -> None:
    design, scenario = _user_chain()
    rep = _package(tmp_path / "chain", design, scenario)
    assert rep.ok, rep.failures
    assert "(300 samples" in _lines(rep, CHAINED)[0] and _lines(rep, WHOLE)
    # an order-2 chain on the paper's heading diverges: compared up to where it does
    sf2 = srwnn.backstepping_design(chain_plant(2, x0=[0.3, 0.0]), [1.0, 1.0],
                                    {2: srwnn.srwnn_approximator(1)},
                                    params=srwnn.ControllerParams(lambda1=0.5, lambda2=0.5))
    rep = _package(tmp_path / "sf2", sf2)
    assert rep.ok, rep.failures
    assert "of 600 samples (the loop diverges there)" in _lines(rep, CHAINED)[0]


#: Bugs planted in the rollout's loop (the template's), and what the chained comparison names.
LOOP_BUGS = {
    "logs the old state": ("if (Z) srwnn_copy(Z + (long)n * SRWNN_N_Z, nxt, SRWNN_N_Z);",
                           "if (Z) srwnn_copy(Z + (long)n * SRWNN_N_Z, cur, SRWNN_N_Z);",
                           "srwnn_rollout Z[psi] at sample 0"),
    "batch runs share a log": ("LOG ? LOG + b * ls : 0", "LOG ? LOG : 0",
                               "srwnn_rollout_batch run 1 LOG"),
    "sums the log, not its squares": ("log_sumsq[i] += lg[i] * lg[i];", "log_sumsq[i] += lg[i];",
                                      "srwnn_rollout_batch run 0 mean square of"),
    # a status where there should be none is a named failure, not check-package's bad input
    "rollout refuses its arguments": ("if (!z0 || !t || n_steps < 0) return",
                                      "if (!z0 || !t || n_steps >= 0) return",
                                      "srwnn_rollout refused (srwnn_rollout: the C refused"),
}


@pytest.mark.parametrize("name", list(LOOP_BUGS))
def test_check_package_catches_a_bug_planted_in_the_rollout(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str) -> None:
    old, new, want = LOOP_BUGS[name]
    monkeypatch.setattr(sources, "template", _planted(old, new))
    rep = _package(tmp_path / "bug")
    assert not rep.ok
    chained = _lines(rep, CHAINED, "failures")
    assert len(chained) == 1 and want in chained[0], rep.failures
    # the regeneration uses the same (wrong) template: only running the rollout sees the bug
    assert not any("differs" in f for f in rep.failures), rep.failures
    if name == "logs the old state":  # the VM sees it too, sample by sample and whole
        assert _lines(rep, SAMPLE, "failures") and _lines(rep, WHOLE, "failures")


@pytest.mark.parametrize("precision", ["double", "single"])
def test_a_sample_one_period_late_fails_only_against_the_vm(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, precision: str) -> None:
    """The rollout and the sample share the wrong sample: they agree with each other bit for
    bit, and only the design's CasADi graphs tell."""
    monkeypatch.setattr(sources, "template", _planted(
        "  arg[1] = &t;\n  res[0] = z_next;", f"  t += (srwnn_real){DESIGN.params.T};\n"
        "  arg[1] = &t;\n  res[0] = z_next;"))
    rep = _package(tmp_path / "late", precision=precision)
    assert _lines(rep, CHAINED), rep.failures
    sample = _lines(rep, SAMPLE, "failures")
    assert len(sample) == 1 and "EXCEEDS" in sample[0], rep.failures
    assert bool(_lines(rep, WHOLE, "failures")) == (precision == "double")
    assert all(f.startswith("C rollout vs the design's CasADi") for f in rep.failures)
