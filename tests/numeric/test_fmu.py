"""The FMI 2.0 FMUs (numeric/fmu): FMPy validates them, FMPy's co-simulation of the controller
FMU with the plant and of the closed-loop FMU equal ``simulate(backend="c")`` to 1e-12 over
the paper scenario, a non-finite input is an error status with a message, and fmi2DoStep
allocates nothing."""

from __future__ import annotations

import json
import shutil
import subprocess
import zipfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")

from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.model_description import read_model_description  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

from srwnn.numeric.codegen.compile import build_flags, run_compiler  # noqa: E402
from srwnn.numeric.fmu.build import METADATA, check_fmi_version, export_fmu  # noqa: E402
from srwnn.numeric.fmu.cosim import (  # noqa: E402
    callbacks,
    cosimulate_closed_loop,
    cosimulate_controller,
)
from srwnn.numeric.fmu.sources import C_FILES  # noqa: E402
from srwnn.numeric.simulate.run import simulate  # noqa: E402
from srwnn.symbolic.design import paper_design  # noqa: E402
from srwnn.symbolic.params import ControllerParams  # noqa: E402
from srwnn.symbolic.scenarios.catalog import paper_scenario  # noqa: E402

TOL = 1e-12


@pytest.fixture(scope="module", autouse=True)
def _private_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    mp = pytest.MonkeyPatch()
    mp.setenv("SRWNN_CACHE_DIR", str(tmp_path_factory.mktemp("srwnn-cache")))
    yield
    mp.undo()


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fmu")


@pytest.fixture(scope="module")
def ctrl(folder: Path) -> Path:
    return export_fmu(paper_design(), folder / "ctrl.fmu", seed=0).path


@pytest.fixture(scope="module")
def loop(folder: Path) -> Path:
    return export_fmu(paper_design(), folder / "loop.fmu", kind="closed-loop", seed=0).path


@pytest.fixture(scope="module")
def reference() -> object:
    return simulate(paper_design(), paper_scenario(), seed=0, backend="c")


class Slave:
    """An FMU2Slave of an extracted FMU whose log messages are kept."""

    def __init__(self, path: Path, where: Path) -> None:
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        fmpy.extract(str(path), str(where))
        self.messages: list[tuple[int, str]] = []
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=str(where),
                             modelIdentifier=self.md.coSimulation.modelIdentifier)
        self.fmu.instantiate(callbacks=callbacks(lambda s, m: self.messages.append((s, m))))

    def start(self) -> Slave:
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        return self

    def set(self, **values: float) -> None:
        self.fmu.setReal([self.vr[k] for k in values], list(values.values()))

    def get(self, *names: str) -> list[float]:
        return self.fmu.getReal([self.vr[k] for k in names])


def _max_diff(a: object, b: object) -> float:
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def test_fmpy_validation_passes(ctrl: Path, loop: Path) -> None:
    assert validate_fmu(str(ctrl)) == []
    assert validate_fmu(str(loop)) == []


def test_fmpy_validation_fails_on_a_broken_model_description(ctrl: Path, tmp_path: Path
                                                             ) -> None:
    """The validation is a real check: an output missing from ModelStructure is found."""
    with zipfile.ZipFile(ctrl) as zf:
        xml = zf.read("modelDescription.xml").decode()
    broken = xml.replace('<Unknown index="6" dependencies="1 2 3 4 5" />', "")
    assert broken != xml
    bad = tmp_path / "broken.fmu"
    with zipfile.ZipFile(bad, "w") as zf:
        zf.writestr("modelDescription.xml", broken)
    assert validate_fmu(str(bad)) != []


def test_archive_files_and_model_description(ctrl: Path, loop: Path) -> None:
    with zipfile.ZipFile(ctrl) as zf:
        names = set(zf.namelist())
        meta = json.loads(zf.read(METADATA))
    assert {"modelDescription.xml", "binaries/linux64/srwnn_controller_fmu.so",
            "sources/fmi2_srwnn.c", "sources/srwnn_controller.c",
            "sources/srwnn_fmu_config.h", "sources/fmi2Functions.h", METADATA} <= names
    md = read_model_description(str(ctrl))
    cs = md.coSimulation
    assert cs.modelIdentifier == "srwnn_controller_fmu"
    assert not cs.canHandleVariableCommunicationStepSize
    assert float(md.defaultExperiment.stepSize) == ControllerParams().T
    by = {v.name: v for v in md.modelVariables}
    for name, unit in (("psi", "rad"), ("r", "rad/s"), ("psi_d", "rad"),
                       ("psi_d_dot", "rad/s"), ("psi_d_ddot", "rad/s2")):
        assert by[name].causality == "input" and by[name].unit == unit
    assert by["delta"].causality == "output" and by["delta"].unit == "rad"
    for gain in ("k1", "k2", "lambda1", "lambda2", "beta", "delta_max", "T"):
        assert by[gain].causality == "parameter"
        assert float(by[gain].start) == getattr(ControllerParams(), gain)
    a0 = [v for v in md.modelVariables if v.name.startswith("A0[")]
    assert [float(v.start) for v in a0] == meta["A0"]
    assert all(v.description for v in md.modelVariables)
    assert sum(v.causality == "local" for v in md.modelVariables) == 9 + 2 + 3
    assert meta["design"]["fingerprint"] and meta["kind"] == "controller"
    assert {v.name for v in read_model_description(str(loop)).modelVariables
            if v.causality == "input"} == set()


def test_metadata_records_fingerprint_and_certificate(tmp_path: Path) -> None:
    cert = {"theorem1": "recorded"}
    exp = export_fmu(paper_design(), tmp_path / "c.fmu", certificate=cert)
    assert exp.metadata["certificate"] == cert
    assert f'fingerprint="{exp.fingerprint}"' in exp.model_description
    assert 'certified="true"' in exp.model_description
    # another design has another fingerprint (the record can tell designs apart)
    other = export_fmu(paper_design(k1=0.6), tmp_path / "o.fmu")
    assert other.fingerprint != exp.fingerprint and 'certified="false"' in \
        other.model_description


def test_controller_fmu_in_a_loop_with_the_plant_equals_simulate_c(ctrl: Path,
                                                                   reference: object) -> None:
    """fmpy.simulate_fmu of the controller FMU, the plant integrated between the steps by
    the package's RK4, over the paper scenario (60 s, 600 samples)."""
    cs = cosimulate_controller(ctrl, paper_design(), paper_scenario(), seed=0)
    assert cs.delta.size == reference.delta.size == 600
    assert _max_diff(cs.t, reference.t) == 0.0
    assert _max_diff(cs.delta, reference.delta) <= TOL
    assert _max_diff(cs.psi, reference.psi) <= TOL
    assert _max_diff(cs.r, reference.r) <= TOL
    assert _max_diff(cs.states[:-1, :9], reference.A_hat) <= TOL
    assert _max_diff(cs.states[-1], reference.final_state[2:]) <= TOL


def test_the_cosimulation_comparison_can_fail(folder: Path, reference: object) -> None:
    """An FMU of another seed does not pass for the reference run."""
    other = export_fmu(paper_design(), folder / "seed1.fmu", seed=1).path
    cs = cosimulate_controller(other, paper_design(), paper_scenario(), seed=0)
    assert _max_diff(cs.delta, reference.delta) > 1e-3


def test_closed_loop_fmu_equals_simulate_c(loop: Path, reference: object) -> None:
    cl = cosimulate_closed_loop(loop)
    assert cl.delta.size == 600
    assert _max_diff(cl.t, reference.t) == 0.0
    for name in ("delta", "psi", "r", "E1", "E2", "psi_d", "Omega", "Omega_hat",
                 "delta_u_hat", "delta_unsat"):
        assert _max_diff(cl.log[name], getattr(reference, name)) <= TOL, name
    assert _max_diff(cl.log["saturated"] > 0.5, reference.saturated) == 0.0
    assert _max_diff(cl.states[:-1, :9], reference.A_hat) <= TOL


def test_recurrent_gradient_fmus_equal_simulate_c(tmp_path: Path) -> None:
    """The wrapper's dmem_dA paths (recurrent gradient, N_w = 2), both kinds."""
    design = paper_design(n_wavelets=2, gradient="recurrent")
    scenario = paper_scenario()
    ref = simulate(design, scenario, seed=2, backend="c")
    ctrl = export_fmu(design, tmp_path / "rc.fmu", scenario, seed=2).path
    loop = export_fmu(design, tmp_path / "rl.fmu", scenario, kind="closed-loop", seed=2).path
    assert validate_fmu(str(ctrl)) == [] and validate_fmu(str(loop)) == []
    cs = cosimulate_controller(ctrl, design, scenario, seed=2)
    assert _max_diff(cs.delta, ref.delta) <= TOL
    cl = cosimulate_closed_loop(loop)
    assert _max_diff(cl.log["E1"], ref.E1) <= TOL


def test_nan_input_gives_an_error_status_and_no_command(ctrl: Path, tmp_path: Path) -> None:
    s = Slave(ctrl, tmp_path / "x").start()
    s.set(psi=2.0, r=0.0, psi_d=2.0, psi_d_dot=0.7, psi_d_ddot=-0.18)
    assert np.isfinite(s.get("delta")[0])
    s.set(psi=float("nan"))
    with pytest.raises(FMICallException) as err:
        s.fmu.doStep(0.0, 0.1)
    assert err.value.status == 3  # fmi2Error
    assert any(st == 3 and "psi = nan" in m for st, m in s.messages), s.messages
    with pytest.raises(FMICallException):  # no rudder value after the refusal
        s.get("delta")
    s.fmu.freeInstance()


@pytest.mark.parametrize("name", ["r", "psi_d_ddot"])
def test_infinite_input_is_refused_when_delta_is_read(ctrl: Path, tmp_path: Path,
                                                      name: str) -> None:
    s = Slave(ctrl, tmp_path / name).start()
    s.set(**{name: float("inf")})
    with pytest.raises(FMICallException):
        s.get("delta")
    assert any(f"{name} = inf" in m for _, m in s.messages), s.messages
    s.fmu.freeInstance()


def test_nan_parameter_is_named(loop: Path, tmp_path: Path) -> None:
    s = Slave(loop, tmp_path / "p")
    s.fmu.setupExperiment(startTime=0.0)
    s.set(**{"A0[w_1]": float("nan")})
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.fmu.doStep(0.0, 0.1)
    assert any("A0[w_1] = nan" in m for _, m in s.messages), s.messages
    s.fmu.freeInstance()


def test_a_changed_gain_and_a_wrong_step_are_refused(ctrl: Path, tmp_path: Path) -> None:
    s = Slave(ctrl, tmp_path / "g")
    s.set(k1=0.5)  # the compiled-in value is accepted
    with pytest.raises(FMICallException):
        s.set(k1=0.6)
    assert any("srwnn export-fmu --k1 0.6" in m for _, m in s.messages), s.messages
    s.fmu.reset()
    s.start()
    with pytest.raises(FMICallException):
        s.fmu.doStep(0.0, 0.05)
    assert any("communicationStepSize" in m for _, m in s.messages)
    s.fmu.freeInstance()


def test_fmu_state_get_and_set_replays_the_same_steps(ctrl: Path, tmp_path: Path) -> None:
    s = Slave(ctrl, tmp_path / "st").start()
    s.set(psi=0.01, r=0.0, psi_d=0.0, psi_d_dot=0.0, psi_d_ddot=0.0)  # unsaturated
    state = s.fmu.getFMUState()
    first = []
    for n in range(5):
        first.append(s.get("delta")[0])
        s.fmu.doStep(n * 0.1, 0.1)
    s.fmu.setFMUState(state)
    again = []
    for n in range(5):
        again.append(s.get("delta")[0])
        s.fmu.doStep(n * 0.1, 0.1)
    s.fmu.freeFMUState(state)
    assert first == again and len(set(first)) > 1
    s.fmu.freeInstance()


def test_the_source_fmu_builds_from_its_sources_alone(ctrl: Path, tmp_path: Path,
                                                      reference: object) -> None:
    """A tool that compiles sources/ (its SourceFiles, -I sources) gets a working binary."""
    where = tmp_path / "src"
    fmpy.extract(str(ctrl), str(where))
    md = read_model_description(str(ctrl))
    (build,) = md.buildConfigurations  # FMPy's reading of <SourceFiles>
    assert build.sourceFileSets[0].sourceFiles == list(C_FILES)
    lib = where / "binaries" / "linux64" / "srwnn_controller_fmu.so"
    lib.unlink()
    run_compiler([where / "sources" / f for f in C_FILES], lib,
                 build_flags(shared=True, extra=("-Werror",)), [where / "sources"])
    rebuilt = tmp_path / "rebuilt.fmu"
    shutil.make_archive(str(rebuilt.with_suffix("")), "zip", where)
    rebuilt.with_suffix(".zip").rename(rebuilt)
    cs = cosimulate_controller(rebuilt, paper_design(), paper_scenario(), seed=0)
    assert _max_diff(cs.delta, reference.delta) <= TOL


def test_closed_loop_sources_compile_without_warnings(loop: Path, tmp_path: Path) -> None:
    fmpy.extract(str(loop), str(tmp_path / "l"))
    src = tmp_path / "l" / "sources"
    run_compiler([src / f for f in C_FILES], tmp_path / "l.so",
                 build_flags(shared=True, extra=("-Werror",)), [src])


def test_a_wrong_guid_is_refused(ctrl: Path, tmp_path: Path) -> None:
    md = read_model_description(str(ctrl))
    fmpy.extract(str(ctrl), str(tmp_path / "g"))
    fmu = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}",
                    unzipDirectory=str(tmp_path / "g"),
                    modelIdentifier=md.coSimulation.modelIdentifier)
    with pytest.raises(Exception, match="instantiate"):
        fmu.instantiate(callbacks=callbacks(None))


def test_fmi_3_and_bad_arguments_are_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="FMI 3.0 export is not implemented"):
        check_fmi_version("3")
    with pytest.raises(ValueError, match="kind"):
        export_fmu(paper_design(), tmp_path / "x.fmu", kind="plant")
    with pytest.raises(ValueError, match=r"\.fmu"):
        export_fmu(paper_design(), tmp_path / "x.zip")
    (tmp_path / "e.fmu").write_text("user file")
    with pytest.raises(FileExistsError):
        export_fmu(paper_design(), tmp_path / "e.fmu")
    assert (tmp_path / "e.fmu").read_text() == "user file"


ALLOC_DRIVER = r"""
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include "fmi2Functions.h"

/* Count every allocation the process makes while `counting` is set. */
static int counting = 0;
static long allocations = 0;
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
void *malloc(size_t n) { if (counting) ++allocations; return __libc_malloc(n); }
void *calloc(size_t a, size_t b) { if (counting) ++allocations; return __libc_calloc(a, b); }
void *realloc(void *p, size_t n) { if (counting) ++allocations; return __libc_realloc(p, n); }

static void logger(fmi2ComponentEnvironment e, fmi2String name, fmi2Status s,
                   fmi2String cat, fmi2String msg, ...) {
  (void)e; (void)name; (void)s; (void)cat; (void)msg;
}
static void *alloc_cb(size_t a, size_t b) { ++allocations; return __libc_calloc(a, b); }

int main(int argc, char **argv) {
  fmi2CallbackFunctions cb = {logger, alloc_cb, free, NULL, NULL};
  fmi2ValueReference in[5] = {0, 1, 2, 3, 4}, out = 5;
  double u[5] = {2.0, 0.0, 2.0, 0.7, -0.18}, delta = 0.0;
  long before;
  int n;
  fmi2Component c;
  (void)argc;
  c = fmi2Instantiate("alloc", fmi2CoSimulation, argv[1], "", &cb, 0, 0);
  if (!c) return 3;
  if (fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) || fmi2EnterInitializationMode(c)
      || fmi2ExitInitializationMode(c)) return 4;
  before = allocations;
  counting = 1;
  for (n = 0; n < 600; ++n) {
    u[0] = 2.0 - 1e-3 * n;
    if (fmi2SetReal(c, in, 5, u) || fmi2GetReal(c, &out, 1, &delta)
        || fmi2DoStep(c, n * 0.1, 0.1, fmi2True)) return 5;
  }
  counting = 0;
  printf("%ld %.17g\n", allocations - before, delta);
  fmi2FreeInstance(c);
  return 0;
}
"""


def test_do_step_allocates_nothing(ctrl: Path, tmp_path: Path) -> None:
    """600 samples of fmi2SetReal/fmi2GetReal/fmi2DoStep: no malloc, calloc or realloc
    (the driver interposes them) and no allocation callback."""
    where = tmp_path / "a"
    fmpy.extract(str(ctrl), str(where))
    src = where / "sources"
    driver = src / "alloc_driver.c"
    driver.write_text(ALLOC_DRIVER)
    exe = tmp_path / "alloc"
    run_compiler([driver, *(src / f for f in C_FILES)], exe,
                 build_flags(shared=False, opt=("-O1",)), [src])
    guid = read_model_description(str(ctrl)).guid
    done = subprocess.run([str(exe), guid], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    count, delta = done.stdout.split()
    assert int(count) == 0 and np.isfinite(float(delta))


def test_the_allocation_count_can_fail(ctrl: Path, tmp_path: Path) -> None:
    """The driver does see an allocation: fmi2Instantiate's, counted the same way."""
    where = tmp_path / "b"
    fmpy.extract(str(ctrl), str(where))
    src = where / "sources"
    text = ALLOC_DRIVER.replace("  c = fmi2Instantiate(",
                                "  counting = 1;\n  c = fmi2Instantiate(")
    text = text.replace("  before = allocations;\n  counting = 1;", "  before = 0;")
    (src / "alloc_driver.c").write_text(text)
    exe = tmp_path / "alloc2"
    run_compiler([src / "alloc_driver.c", *(src / f for f in C_FILES)], exe,
                 build_flags(shared=False, opt=("-O1",)), [src])
    done = subprocess.run([str(exe), read_model_description(str(ctrl)).guid],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert int(done.stdout.split()[0]) >= 2  # the instance and its name
