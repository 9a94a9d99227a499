"""The FMUs (numeric/fmu), FMI 2.0 and 3.0: FMPy validates them, FMPy's co-simulation of the
controller FMU with the plant and of the closed-loop FMU equal ``simulate(backend="c")`` to
1e-12 over the paper scenario, a non-finite input is an error status with a message, and the
step allocates nothing."""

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
from fmpy.fmi3 import FMU3Slave  # noqa: E402
from fmpy.model_description import read_model_description  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

from srwnn.numeric.codegen.compile import build_flags, run_compiler  # noqa: E402
from srwnn.numeric.fmu.build import METADATA, check_fmi_version, export_fmu  # noqa: E402
from srwnn.numeric.fmu.cosim import (  # noqa: E402
    Slave,
    callbacks,
    cosimulate_closed_loop,
    cosimulate_controller,
)
from srwnn.numeric.fmu.sources import c_files  # noqa: E402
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


@pytest.fixture(scope="module", params=["2", "3"], ids=["fmi2", "fmi3"])
def fmi(request: pytest.FixtureRequest) -> str:
    return request.param


@pytest.fixture(scope="module")
def ctrl(folder: Path, fmi: str) -> Path:
    return export_fmu(paper_design(), folder / f"ctrl{fmi}.fmu", seed=0, fmi=fmi).path


@pytest.fixture(scope="module")
def loop(folder: Path, fmi: str) -> Path:
    return export_fmu(paper_design(), folder / f"loop{fmi}.fmu", kind="closed-loop", seed=0,
                      fmi=fmi).path


@pytest.fixture(scope="module")
def reference() -> object:
    return simulate(paper_design(), paper_scenario(), seed=0, backend="c")


class Logged(Slave):
    """An FMPy instance of an FMU (FMI 2.0 or 3.0) whose log messages are kept."""

    def __init__(self, path: Path, where: Path) -> None:
        md = read_model_description(str(path))
        fmpy.extract(str(path), str(where))
        self.messages: list[tuple[int, str]] = []
        super().__init__(md, str(where), lambda s, m: self.messages.append((s, m)))

    def put(self, **values: float) -> None:
        self.set(list(values), list(values.values()))

    def said(self, text: str) -> bool:
        return any(st == 3 and text in m for st, m in self.messages)


def _max_diff(a: object, b: object) -> float:
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def test_fmpy_validation_passes(ctrl: Path, loop: Path) -> None:
    assert validate_fmu(str(ctrl)) == []
    assert validate_fmu(str(loop)) == []


def test_fmpy_validation_fails_on_a_broken_model_description(ctrl: Path, tmp_path: Path,
                                                             fmi: str) -> None:
    """The validation is a real check: an output missing from ModelStructure is found."""
    with zipfile.ZipFile(ctrl) as zf:
        xml = zf.read("modelDescription.xml").decode()
    output = ('<Unknown index="6" dependencies="1 2 3 4 5" />' if fmi == "2" else
              '<Output valueReference="5" dependencies="0 1 2 3 4" />')
    broken = xml.replace(output, "")
    assert broken != xml
    bad = tmp_path / "broken.fmu"
    with zipfile.ZipFile(bad, "w") as zf:
        zf.writestr("modelDescription.xml", broken)
    assert validate_fmu(str(bad)) != []


def test_archive_files_and_model_description(ctrl: Path, loop: Path, fmi: str) -> None:
    with zipfile.ZipFile(ctrl) as zf:
        names = set(zf.namelist())
        meta = json.loads(zf.read(METADATA))
    platform = "linux64" if fmi == "2" else "x86_64-linux"
    assert {"modelDescription.xml", f"binaries/{platform}/srwnn_controller_fmu.so",
            f"sources/fmi{fmi}_srwnn.c", "sources/srwnn_fmu_core.h",
            "sources/srwnn_controller.c", "sources/srwnn_fmu_config.h",
            f"sources/fmi{fmi}Functions.h", METADATA} <= names
    assert meta["fmi_version"] == f"{fmi}.0"
    if fmi == "3":
        assert "sources/buildDescription.xml" in names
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
    assert [v.name for v in md.modelVariables if v.causality == "independent"] == (
        ["time"] if fmi == "3" else [])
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


def test_the_cosimulation_comparison_can_fail(tmp_path: Path, reference: object) -> None:
    """An FMU of another seed does not pass for the reference run."""
    other = export_fmu(paper_design(), tmp_path / "seed1.fmu", seed=1).path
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
    """The core's dmem_dA paths (recurrent gradient, N_w = 2): the controller through the
    FMI 2.0 interface, the closed loop through the FMI 3.0 one."""
    design = paper_design(n_wavelets=2, gradient="recurrent")
    scenario = paper_scenario()
    ref = simulate(design, scenario, seed=2, backend="c")
    ctrl = export_fmu(design, tmp_path / "rc.fmu", scenario, seed=2, fmi="2").path
    loop = export_fmu(design, tmp_path / "rl.fmu", scenario, kind="closed-loop", seed=2,
                      fmi="3").path
    assert validate_fmu(str(ctrl)) == [] and validate_fmu(str(loop)) == []
    cs = cosimulate_controller(ctrl, design, scenario, seed=2)
    assert _max_diff(cs.delta, ref.delta) <= TOL
    cl = cosimulate_closed_loop(loop)
    assert _max_diff(cl.log["E1"], ref.E1) <= TOL


def test_nan_input_gives_an_error_status_and_no_command(ctrl: Path, tmp_path: Path) -> None:
    s = Logged(ctrl, tmp_path / "x").start()
    s.put(psi=2.0, r=0.0, psi_d=2.0, psi_d_dot=0.7, psi_d_ddot=-0.18)
    assert np.isfinite(s.get(["delta"])[0])
    s.put(psi=float("nan"))
    with pytest.raises(FMICallException) as err:
        s.step(0.0, 0.1)
    assert err.value.status == 3  # fmi2Error / fmi3Error
    assert s.said("psi = nan"), s.messages
    with pytest.raises(FMICallException):  # no rudder value after the refusal
        s.get(["delta"])
    s.fmu.freeInstance()


@pytest.mark.parametrize("name", ["r", "psi_d_ddot"])
def test_infinite_input_is_refused_when_delta_is_read(ctrl: Path, tmp_path: Path,
                                                      name: str) -> None:
    s = Logged(ctrl, tmp_path / name).start()
    s.put(**{name: float("inf")})
    with pytest.raises(FMICallException):
        s.get(["delta"])
    assert s.said(f"{name} = inf"), s.messages
    s.fmu.freeInstance()


def test_nan_parameter_is_named(loop: Path, tmp_path: Path) -> None:
    s = Logged(loop, tmp_path / "p")
    s.put(**{"A0[w_1]": float("nan")})
    s.start()
    with pytest.raises(FMICallException):
        s.step(0.0, 0.1)
    assert s.said("A0[w_1] = nan"), s.messages
    s.fmu.freeInstance()


def test_a_changed_gain_and_a_wrong_step_are_refused(ctrl: Path, tmp_path: Path) -> None:
    s = Logged(ctrl, tmp_path / "g")
    s.put(k1=0.5)  # the compiled-in value is accepted
    with pytest.raises(FMICallException):
        s.put(k1=0.6)
    assert s.said("srwnn export-fmu --k1 0.6"), s.messages
    s.fmu.reset()
    s.start()
    with pytest.raises(FMICallException):
        s.step(0.0, 0.05)
    assert s.said("communicationStepSize")
    s.fmu.freeInstance()


def test_fmu_state_get_and_set_replays_the_same_steps(ctrl: Path, tmp_path: Path) -> None:
    s = Logged(ctrl, tmp_path / "st").start()
    s.put(psi=0.01, r=0.0, psi_d=0.0, psi_d_dot=0.0, psi_d_ddot=0.0)  # unsaturated
    state = s.fmu.getFMUState()
    runs = []
    for _ in range(2):
        deltas = []
        for n in range(5):
            deltas.append(s.get(["delta"])[0])
            s.step(n * 0.1, 0.1)
        runs.append(deltas)
        s.fmu.setFMUState(state)
    s.fmu.freeFMUState(state)
    assert runs[0] == runs[1] and len(set(runs[0])) > 1
    s.fmu.freeInstance()


def _binary(where: Path, fmi: str) -> Path:
    platform = "linux64" if fmi == "2" else "x86_64-linux"
    return where / "binaries" / platform / "srwnn_controller_fmu.so"


def test_the_source_fmu_builds_from_its_sources_alone(ctrl: Path, tmp_path: Path, fmi: str,
                                                      reference: object) -> None:
    """A tool that compiles sources/ (SourceFiles, or FMI 3.0's buildDescription.xml;
    -I sources) gets a working binary, built here with -Werror."""
    where = tmp_path / "src"
    fmpy.extract(str(ctrl), str(where))
    md = read_model_description(str(ctrl))
    (build,) = md.buildConfigurations  # FMPy's reading of the sources' description
    assert build.sourceFileSets[0].sourceFiles == list(c_files(fmi))
    lib = _binary(where, fmi)
    lib.unlink()
    run_compiler([where / "sources" / f for f in c_files(fmi)], lib,
                 build_flags(shared=True, extra=("-Werror",)), [where / "sources"])
    rebuilt = tmp_path / "rebuilt.fmu"
    shutil.make_archive(str(rebuilt.with_suffix("")), "zip", where)
    rebuilt.with_suffix(".zip").rename(rebuilt)
    cs = cosimulate_controller(rebuilt, paper_design(), paper_scenario(), seed=0)
    assert _max_diff(cs.delta, reference.delta) <= TOL


def test_closed_loop_sources_compile_without_warnings(loop: Path, tmp_path: Path, fmi: str
                                                      ) -> None:
    fmpy.extract(str(loop), str(tmp_path / "l"))
    src = tmp_path / "l" / "sources"
    run_compiler([src / f for f in c_files(fmi)], tmp_path / "l.so",
                 build_flags(shared=True, extra=("-Werror",)), [src])


def test_a_wrong_token_is_refused(ctrl: Path, tmp_path: Path, fmi: str) -> None:
    md = read_model_description(str(ctrl))
    fmpy.extract(str(ctrl), str(tmp_path / "g"))
    cls = FMU2Slave if fmi == "2" else FMU3Slave
    fmu = cls(guid="{00000000-0000-0000-0000-000000000000}",
              unzipDirectory=str(tmp_path / "g"),
              modelIdentifier=md.coSimulation.modelIdentifier)
    with pytest.raises(Exception, match="nstantiate"):
        if fmi == "2":
            fmu.instantiate(callbacks=callbacks(None))
        else:
            fmu.instantiate(logMessage=lambda *args: None)


def test_bad_arguments_are_refused(tmp_path: Path) -> None:
    assert check_fmi_version("3.0") == "3" and check_fmi_version(2) == "2"
    with pytest.raises(ValueError, match="fmi must be 2"):
        check_fmi_version("1")
    with pytest.raises(ValueError, match="design must be a srwnn Design"):
        export_fmu(ControllerParams(), tmp_path / "x.fmu")
    with pytest.raises(ValueError, match="kind"):
        export_fmu(paper_design(), tmp_path / "x.fmu", kind="plant")
    with pytest.raises(ValueError, match=r"\.fmu"):
        export_fmu(paper_design(), tmp_path / "x.zip")
    (tmp_path / "e.fmu").write_text("user file")
    with pytest.raises(FileExistsError):
        export_fmu(paper_design(), tmp_path / "e.fmu")
    assert (tmp_path / "e.fmu").read_text() == "user file"


#: Counts every allocation while `counting` is set (malloc, calloc and realloc interposed,
#: plus the FMI 2.0 allocation callback); runs 600 samples of set inputs, get delta, step.
ALLOC_DRIVER = r"""
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include "fmi@Functions.h"

static int counting = 0;
static long allocations = 0;
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
void *malloc(size_t n) { if (counting) ++allocations; return __libc_malloc(n); }
void *calloc(size_t a, size_t b) { if (counting) ++allocations; return __libc_calloc(a, b); }
void *realloc(void *p, size_t n) { if (counting) ++allocations; return __libc_realloc(p, n); }

#if @ == 2
static void logger(fmi2ComponentEnvironment e, fmi2String name, fmi2Status s,
                   fmi2String cat, fmi2String msg, ...) {
  (void)e; (void)name; (void)s; (void)cat; (void)msg;
}
static void *alloc_cb(size_t a, size_t b) { ++allocations; return __libc_calloc(a, b); }
#define INSTANTIATE(token) \
  fmi2Instantiate("alloc", fmi2CoSimulation, token, "", &cb, 0, 0)
#define START(c) (fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) \
  || fmi2EnterInitializationMode(c) || fmi2ExitInitializationMode(c))
#define SAMPLE(c, n) (fmi2SetReal(c, in, 5, u) || fmi2GetReal(c, &out, 1, &delta) \
  || fmi2DoStep(c, (n) * 0.1, 0.1, fmi2True))
#define FREE(c) fmi2FreeInstance(c)
#else
static void logger(fmi3InstanceEnvironment e, fmi3Status s, fmi3String cat, fmi3String msg) {
  (void)e; (void)s; (void)cat; (void)msg;
}
#define INSTANTIATE(token) fmi3InstantiateCoSimulation("alloc", token, "", 0, 0, 0, 0, \
  NULL, 0, NULL, logger, NULL)
#define START(c) (fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0) \
  || fmi3ExitInitializationMode(c))
#define SAMPLE(c, n) (fmi3SetFloat64(c, in, 5, u, 5) || fmi3GetFloat64(c, &out, 1, &delta, 1) \
  || fmi3DoStep(c, (n) * 0.1, 0.1, fmi3True, &flag, &flag, &flag, &last))
#define FREE(c) fmi3FreeInstance(c)
#endif

int main(int argc, char **argv) {
#if @ == 2
  fmi2CallbackFunctions cb = {logger, alloc_cb, free, NULL, NULL};
  fmi2ValueReference in[5] = {0, 1, 2, 3, 4}, out = 5;
  fmi2Component c;
#else
  fmi3ValueReference in[5] = {0, 1, 2, 3, 4}, out = 5;
  fmi3Boolean flag;
  double last;
  fmi3Instance c;
#endif
  double u[5] = {2.0, 0.0, 2.0, 0.7, -0.18}, delta = 0.0;
  long before;
  int n;
  (void)argc;
  COUNT_INSTANTIATE
  c = INSTANTIATE(argv[1]);
  if (!c) return 3;
  if (START(c)) return 4;
  BEFORE
  for (n = 0; n < 600; ++n) {
    u[0] = 2.0 - 1e-3 * n;
    if (SAMPLE(c, n)) return 5;
  }
  counting = 0;
  printf("%ld %.17g\n", allocations - before, delta);
  FREE(c);
  return 0;
}
"""


def _alloc_count(fmu: Path, where: Path, fmi: str, *, count_instantiate: bool
                 ) -> tuple[int, float]:
    fmpy.extract(str(fmu), str(where))
    src = where / "sources"
    text = ALLOC_DRIVER.replace("@", fmi)
    text = text.replace("COUNT_INSTANTIATE", "counting = 1;" if count_instantiate else "")
    text = text.replace("BEFORE", "before = 0;" if count_instantiate else
                        "before = allocations;\n  counting = 1;")
    (src / "alloc_driver.c").write_text(text)
    exe = where / "alloc"
    run_compiler([src / "alloc_driver.c", *(src / f for f in c_files(fmi))], exe,
                 build_flags(shared=False, opt=("-O1",)), [src])
    done = subprocess.run([str(exe), read_model_description(str(fmu)).guid],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    count, delta = done.stdout.split()
    return int(count), float(delta)


def test_do_step_allocates_nothing(ctrl: Path, tmp_path: Path, fmi: str) -> None:
    """600 samples of set inputs, get delta, step: no malloc, calloc, realloc, callback."""
    count, delta = _alloc_count(ctrl, tmp_path / "a", fmi, count_instantiate=False)
    assert count == 0 and np.isfinite(delta)


def test_the_allocation_count_can_fail(ctrl: Path, tmp_path: Path, fmi: str) -> None:
    """The driver does see an allocation: the instantiation's, counted the same way."""
    count, _ = _alloc_count(ctrl, tmp_path / "b", fmi, count_instantiate=True)
    assert count >= 1


def test_an_outlier_is_refused_by_the_input_range(ctrl: Path, tmp_path: Path) -> None:
    """A finite outlier (outside srwnn_step's range |v| <= SRWNN_INPUT_MAX,
    SRWNN_ERR_INPUT_RANGE): no command, the entry named."""
    s = Logged(ctrl, tmp_path / "o").start()
    s.put(psi=0.1, r=1e308, psi_d=-1e308, psi_d_dot=1e308, psi_d_ddot=1e308)
    with pytest.raises(FMICallException):
        s.get(["delta"])
    assert s.said("r = 1e+308 is outside the input range"), s.messages
    s.fmu.freeInstance()


def test_a_step_leaving_the_range_is_an_error_too(ctrl: Path, tmp_path: Path) -> None:
    """Inputs at the range's edge whose step's weights leave it (SRWNN_ERR_OUTPUT_RANGE): no
    command either."""
    s = Logged(ctrl, tmp_path / "e").start()
    s.put(psi=1e6, r=1e6, psi_d=0.5, psi_d_dot=0.0, psi_d_ddot=0.0)
    with pytest.raises(FMICallException):
        s.get(["delta"])
    assert s.said("SRWNN_ERR_OUTPUT_RANGE"), s.messages
    s.fmu.freeInstance()


def test_the_guid_names_the_export(tmp_path: Path) -> None:
    """The same export twice gives the same GUID and model description; another seed, kind
    or FMI version another GUID (a binary cannot pass for another export's)."""
    a = export_fmu(paper_design(), tmp_path / "a.fmu")
    b = export_fmu(paper_design(), tmp_path / "b.fmu")
    assert a.guid == b.guid and a.model_description == b.model_description
    others = {export_fmu(paper_design(), tmp_path / "s.fmu", seed=1).guid,
              export_fmu(paper_design(), tmp_path / "k.fmu", kind="closed-loop").guid,
              export_fmu(paper_design(), tmp_path / "f.fmu", fmi="3").guid}
    assert len(others) == 3 and a.guid not in others
