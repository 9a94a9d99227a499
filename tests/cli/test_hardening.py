"""Bad input and faults, tried as a new user would: one line, the right exit status, no debris."""

from __future__ import annotations

import errno
import json
import os
from pathlib import Path

import numpy as np
import pytest

from srwnn import cli


def _run(argv: list[str], capsys) -> tuple[int, list[str]]:
    try:
        rc = cli.main(argv)
    except SystemExit as ex:  # argparse's own errors
        rc = ex.code
    return rc, capsys.readouterr().err.strip().splitlines()


@pytest.fixture(autouse=True)
def _private_cache(tmp_path_factory: pytest.TempPathFactory,
                   monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SRWNN_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "cli-cache"))


# ---- bounds: exit 2 naming the option, before any work ---------------------------------

@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["simulate", "--period", "0"], "--period"),
        (["simulate", "--period", "-1"], "--period"),
        (["simulate", "--period", "100"], "--period"),
        (["simulate", "--period", "1e-9"], "--period"),
        (["simulate", "--horizon", "1e9"], "--horizon"),
        (["simulate", "--horizon", "0"], "--horizon"),
        (["simulate", "--horizon", "nan"], "--horizon"),
        (["simulate", "--wavelets", "100000"], "--wavelets"),
        (["simulate", "--wavelets", "0"], "--wavelets"),
        (["simulate", "--seeds", "100000000000"], "--seeds"),
        (["simulate", "--lambda1", "1e308"], "--lambda1"),
        (["simulate", "--k1", "1e12"], "--k1"),
        (["simulate", "--k2", "inf"], "--k2"),
        (["simulate", "--beta", "1e300"], "--beta"),
        (["simulate", "--delta-max", "100deg"], "--delta-max"),
        (["simulate", "--delta-max", "2"], "--delta-max"),
        (["simulate", "--force"], "--force"),
        (["reproduce", "--force"], "--force"),
        (["reproduce", "--seeds", "100000000000", "--out", "unused-folder"], "--seeds"),
        (["reproduce", "--sweep-seeds", "0", "--out", "unused-folder"], "--sweep-seeds"),
        (["reproduce", "--period", "100", "--out", "unused-folder"], "--period"),
        (["codegen", "--out", "unused-folder", "--period", "1e-300"], "--period"),
        (["codegen", "--out", "unused-folder", "--lambda1", "1e308"], "--lambda1"),
        (["design", "--show", "--period", "nan"], "--period"),
        (["bench", "--quick", "--period", "100"], "--period"),
        (["bench", "--quick", "--lambda1", "-1"], "--lambda1"),
        (["derive", "--bounds", "1,0.5,3,1.3"], "--bounds"),  # without --modification
        (["codegen", "--out", "unused-folder", "--seed", "-1"], "--seed"),
        (["simulate", "--plant", "6dof", "--plant-split", "zero"], "--plant-split"),
        (["tune", "--batch-size", "0", "--out", "unused-folder"], "--batch-size"),
        (["tune", "--horizon", "0.01", "--out", "unused-folder"], "--horizon"),
        (["tune", "--long-horizon", "1e9", "--out", "unused-folder"], "--long-horizon"),
        (["tune", "--plant", "6dof", "--plant-split", "zero"], "--plant-split"),
        (["simulate", "--modification", "sigma", "--sigma1", "1e308"], "--sigma1"),
        (["simulate", "--weight-bound", "3"], "--weight-bound"),
        # item 8, second pass: every count and value capped before any work
        (["simulate", "--modification", "sigma", "--sigma2", "1e308"], "--sigma2"),
        (["simulate", "--modification", "projection", "--weight-bound", "1e308"],
         "--weight-bound"),
        (["simulate", "--modification", "projection", "--theta-u-max", "1e308"],
         "--theta-u-max"),
        (["simulate", "--modification", "deadzone", "--deadzone", "1e308"], "--deadzone"),
        (["simulate", "--horizon", "1e5"], "--period/--horizon"),  # the VM reached 7 GB
        (["simulate", "--seeds", "25", "--horizon", "2e4", "--no-progress"],
         "--period/--horizon"),
        (["simulate", "--delta-max", "1e400"], "--delta-max"),  # overflows to inf
        (["compare", "--seeds", "100000000"], "--seeds"),
        (["bench", "--quick", "--repeats", "100000000"], "--repeats"),
        (["bench", "--quick", "--monte-carlo", "100000000"], "--monte-carlo"),
        (["bench", "--quick", "--wavelets", "100000"], "--wavelets"),
        (["verify", "--period", "1e-300"], "--period"),
        (["derive", "--modification", "sigma", "--bounds", "1e308,1,3,1.3"], "--bounds"),
        (["tune", "--bounds", "k1=1e-300:1e308", "--out", "unused-folder"], "--bounds"),
        (["tune", "--bounds", "k1=1e-300:1", "--out", "unused-folder"], "--bounds"),
        (["tune", "--bounds", "sigma1=0.1:1", "--out", "unused-folder"], "--bounds"),
        (["tune", "--train-seeds", "100000000", "--out", "unused-folder"], "--train-seeds"),
        (["tune", "--holdout-seeds", "100000000", "--out", "unused-folder"],
         "--holdout-seeds"),
        (["tune", "--popsize", "100000000", "--out", "unused-folder"], "--popsize"),
        (["tune", "--workers", "1000", "--out", "unused-folder"], "--workers"),
        (["tune", "--budget", "100000000000000", "--out", "unused-folder"], "--budget"),
        (["tune", "--long-horizon", "1e6", "--out", "unused-folder"], "--long-horizon"),
        (["tune", "--scheduler", "tls://127.0.0.1:8786", "--out", "unused-folder"],
         "--scheduler"),  # a traceback before: TLS without Dask's TLS settings
        (["tune", "--scheduler", "tcp://127.0.0.1", "--out", "unused-folder"], "--scheduler"),
        (["tune", "--scheduler", "127.0.0.1:8786", "--out", "unused-folder"], "--scheduler"),
        (["tune", "--scheduler", "tcp://127.0.0.1:99999", "--out", "unused-folder"],
         "--scheduler"),
    ],
)
def test_bad_bound_is_one_line_exit_2(argv, needle, capsys, tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    rc, err = _run(argv, capsys)
    assert rc == 2 and len(err) == 1 and needle in err[0], (rc, err)
    assert not (tmp_path / "unused-folder").exists()  # refused before any work
    assert not (tmp_path / "results").exists()


def test_lambda1_1e308_is_a_bad_value_not_a_derivation_failure() -> None:
    from srwnn.symbolic.params import MAX_GAIN, ControllerParams

    for field in ("k1", "k2", "lambda1", "lambda2", "beta"):
        with pytest.raises(ValueError, match=field):
            ControllerParams(**{field: 1e308})
        ControllerParams(**{field: MAX_GAIN})  # the bound itself is allowed


def test_codegen_into_a_file_fails_before_any_work(tmp_path, capsys) -> None:
    import time

    target = tmp_path / "afile"
    target.write_text("x")
    t0 = time.perf_counter()
    rc, err = _run(["codegen", "--out", str(target)], capsys)
    assert rc == 2 and len(err) == 1 and "not a folder" in err[0], err
    assert time.perf_counter() - t0 < 10  # refused before the certificate's checks
    assert target.read_text() == "x"


def test_tune_refuses_its_own_earlier_outputs_without_force(tmp_path, capsys) -> None:
    for name in ("best-so-far.toml", "rejected-design.toml"):
        out = tmp_path / name.split(".")[0]
        out.mkdir()
        (out / name).write_text("# an earlier run\n")
        rc, err = _run(["tune", "--budget", "4", "--out", str(out)], capsys)
        assert rc == 2 and len(err) == 1 and "--force" in err[0], err
        assert (out / name).read_text() == "# an earlier run\n"


def test_codegen_tiny_period_writes_nothing(tmp_path, capsys) -> None:
    out = tmp_path / "c"
    rc, err = _run(["codegen", "--out", str(out), "--period", "1e-300"], capsys)
    assert rc == 2 and len(err) == 1 and "1e-300" in err[0]
    assert not out.exists() or not any(out.iterdir())


# ---- OS errors: one line, exit 1 -------------------------------------------------------

@pytest.mark.parametrize("command", [
    ["simulate", "--seed", "1", "--out"],
    ["simulate", "--seeds", "2", "--no-progress", "--out"],
    ["codegen", "--out"],
    ["reproduce", "--seeds", "1", "--sweep-seeds", "1", "--quick", "--out"],
])
def test_parent_is_a_file_is_one_line_exit_1(command, tmp_path, capsys) -> None:
    (tmp_path / "file").write_text("x")
    rc, err = _run([*command, str(tmp_path / "file" / "sub")], capsys)
    assert rc == 1 and len(err) == 1 and "Not a directory" in err[0], err
    assert "Traceback" not in "\n".join(err)


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0,
                    reason="root ignores permissions; the parent-is-a-file case covers it")
def test_read_only_folder_is_one_line_exit_1(tmp_path, capsys) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        rc, err = _run(["simulate", "--seed", "1", "--out", str(ro / "s")], capsys)
    finally:
        ro.chmod(0o700)
    assert rc == 1 and len(err) == 1 and "Permission denied" in err[0]


def test_disk_full_is_one_line_exit_1_and_leaves_no_partial_file(tmp_path, capsys,
                                                                 monkeypatch) -> None:
    from srwnn.numeric import files

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(files.os, "replace", full)
    out = tmp_path / "s"
    rc, err = _run(["simulate", "--seed", "1", "--out", str(out)], capsys)
    assert rc == 1 and len(err) == 1 and "No space left on device" in err[0], err
    assert list(out.iterdir()) == []  # no run.csv, no truncated temporary file


def test_figure_write_is_atomic(tmp_path, monkeypatch) -> None:
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    from srwnn.numeric.plots import paper as plots

    target = tmp_path / "f.png"
    target.write_bytes(b"old")
    fig, _ = plt.subplots()

    def broken(self, fname, **kw):
        Path(fname).write_bytes(b"\x89PNG half")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", broken)
    with pytest.raises(OSError):
        plots.save(fig, target, overwrite=True)
    assert target.read_bytes() == b"old" and sorted(p.name for p in tmp_path.iterdir()) == [
        "f.png"]
    with pytest.raises(FileExistsError):
        plots.save(fig, target)


def test_interrupted_reproduce_is_marked_incomplete(tmp_path, monkeypatch, capsys) -> None:
    from srwnn.numeric.files import INCOMPLETE
    from srwnn.reproduction import run, stages

    out = tmp_path / "r"
    out.mkdir()
    (out / run.MARKER).write_text("written by srwnn reproduce\n")
    (out / "report.md").write_text("the report of an earlier run")
    (out / "summary.json").write_text("{}")

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(stages, "external_checks", interrupt)
    rc, err = _run(["reproduce", "--out", str(out), "--seeds", "1", "--sweep-seeds", "1",
                    "--quick"], capsys)
    assert rc == 130 and "interrupted" in err[-1]
    assert (out / INCOMPLETE).exists()
    assert not (out / "report.md").exists() and not (out / "summary.json").exists()


# ---- strict JSON -----------------------------------------------------------------------

def _strict(text: str) -> object:
    def refuse(name: str) -> None:
        raise ValueError(f"non-strict JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def test_json_outputs_are_strict(tmp_path, capsys) -> None:
    from srwnn.numeric.files import json_text

    assert json_text({"a": float("nan"), "b": [float("inf"), np.float64(1.5)]}) == (
        '{\n "a": null,\n "b": [\n  null,\n  1.5\n ]\n}\n')
    for argv in (["simulate", "--json", "--seed", "1", "--out", str(tmp_path / "s")],
                 ["simulate", "--json", "--seeds", "2", "--no-progress", "--out",
                  str(tmp_path / "m")],
                 ["design", "--show", "--json", "--delta-max", "inf"]):
        assert cli.main(argv) == 0
        _strict(capsys.readouterr().out)
    for path in tmp_path.rglob("*.json"):
        _strict(path.read_text())


# ---- smaller -----------------------------------------------------------------------------

def test_numpy_integers_are_accepted_where_an_int_is() -> None:
    from srwnn.numeric.simulate.run import monte_carlo, simulate
    from srwnn.symbolic.design import paper_design
    from srwnn.symbolic.networks.approximator import srwnn_approximator
    from srwnn.symbolic.scenarios.catalog import Scenario

    assert srwnn_approximator(np.int64(2)).options["n_wavelets"] == 2
    assert paper_design(n_wavelets=np.int64(2)).approximator.n_A == 16
    assert Scenario(substeps=np.int32(4)).substeps == 4
    d = paper_design()
    assert simulate(d, seed=np.int64(3)).mse == simulate(d, seed=3).mse
    assert monte_carlo(d, seeds=np.int64(2)).seeds.tolist() == [0, 1]


def test_scenario_by_name_is_a_value_error() -> None:
    import srwnn

    with pytest.raises(ValueError, match="scenario"):
        srwnn.simulate(scenario="paper")
    with pytest.raises(ValueError, match="scenario"):
        srwnn.generate_c_package(srwnn.paper_design(), "unused-folder", scenario="paper")


def test_wrong_length_arrays_are_refused_not_broadcast() -> None:
    import srwnn

    with pytest.raises(ValueError, match="A0"):
        srwnn.simulate(srwnn.paper_design(), srwnn.paper_scenario(), A0=[0.1])
    with pytest.raises(ValueError, match="A0"):
        srwnn.simulate(srwnn.paper_design(), srwnn.paper_scenario(), A0=np.zeros(10))


def test_two_tunes_into_one_folder_do_not_both_write_it(tmp_path, capsys) -> None:
    """A tune into a folder another run holds fails at once (exit 1), before any search."""
    import fcntl

    out = tmp_path / "t"
    out.mkdir()
    fd = os.open(out, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        rc, err = _run(["tune", "--budget", "4", "--out", str(out)], capsys)
    finally:
        os.close(fd)
    assert rc == 1 and len(err) == 1 and "another srwnn run" in err[0], err
    assert list(out.iterdir()) == []


def test_a_folder_being_written_is_not_interleaved(tmp_path, capsys) -> None:
    """A second reproduction into a folder another run holds fails at once (exit 1)."""
    import fcntl

    out = tmp_path / "r"
    out.mkdir()
    fd = os.open(out, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        rc, err = _run(["reproduce", "--out", str(out), "--seeds", "1", "--sweep-seeds", "1",
                        "--quick"], capsys)
    finally:
        os.close(fd)
    assert rc == 1 and len(err) == 1 and "another srwnn run" in err[0], err
    assert list(out.iterdir()) == []


# ---- item 8, second pass ------------------------------------------------------------------

def test_a_multi_line_message_is_printed_as_one_line(monkeypatch, capsys) -> None:
    from srwnn.commands import design as design_command

    def refuse(args):
        raise ValueError("first line\n  Possible prototypes are:\n    SX()")

    monkeypatch.setattr(design_command, "run", refuse)
    rc, err = _run(["design", "--show"], capsys)
    assert rc == 2 and err == ["srwnn design: error: first line"]


NAN_PLANT = """
import casadi as ca
from srwnn.symbolic.plants.model import PlantModel

def plant() -> PlantModel:
    x, delta, t = ca.SX.sym("x", 2), ca.SX.sym("delta"), ca.SX.sym("t")
    r_dot = -0.5 * x[1] + 0.5 * delta + x[1] * ca.sqrt(-1 - x[0] ** 2)  # NaN everywhere
    y = ca.SX.sym("y", 2)
    return PlantModel(
        rhs=ca.Function("nan", [x, delta, t], [ca.vertcat(x[1], r_dot)]),
        heading=ca.Function("heading", [x], [x]),
        nominal_F=ca.Function("F_bar", [y], [-0.5 * y[1]]),
        nominal_B=ca.Function("B_bar", [y], [ca.SX(0.5)]),
        x0=(0.0, 0.0), name="nan plant", heading_index=(0, 1))
"""


@pytest.mark.parametrize("command", [
    ["simulate"], ["simulate", "--seeds", "2", "--no-progress"],
    ["simulate", "--out", "{out}"],
    ["codegen", "--out", "{out}"], ["codegen", "--no-certificate", "--out", "{out}"],
    ["export-fmu", "--no-certificate", "--out", "{out}.fmu"],
])
def test_a_nan_plant_is_one_line_and_no_output(command, tmp_path, capsys) -> None:
    """A plant with r sqrt(-1 - psi^2) is not simulated, exported or written: one line,
    exit 1 (the checks that it fails are the checks' own tests)."""
    (tmp_path / "nanplant.py").write_text(NAN_PLANT)
    (tmp_path / "nan.toml").write_text('plant = "nanplant:plant"\n')
    out = tmp_path / "out"
    argv = [a.replace("{out}", str(out)) for a in command]
    rc, err = _run([*argv, "--design", str(tmp_path / "nan.toml")], capsys)
    assert rc == 1 and len(err) == 1 and "nan" in err[0], err
    assert "Traceback" not in err[0]
    assert not (tmp_path / "out.fmu").exists()
    assert not out.exists() or not any(out.iterdir())


# ---- tune: scheduler, Ctrl-C ----------------------------------------------------------------

TUNE_SMALL = ["tune", "--budget", "4", "--horizon", "5", "--long-horizon", "5",
              "--train-seeds", "1", "--holdout-seeds", "1", "--no-progress"]


@pytest.fixture
def short_scheduler_timeout(monkeypatch):
    from srwnn.numeric.tuning import cluster

    monkeypatch.setattr(cluster, "SCHEDULER_TIMEOUT", 1.0)
    return cluster


def _silent_listener():
    import socket

    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    s.listen(8)  # accepts connections (the backlog), never answers
    return s


def test_a_listener_that_never_answers_is_exit_1_in_bounded_time(
        short_scheduler_timeout, capsys) -> None:
    """A non-Dask service on the address hung past --scheduler's timeout: the comm
    handshake is outside distributed's connect timeout (dask/distributed#8071)."""
    import time

    with _silent_listener() as s:
        t0 = time.perf_counter()
        rc, err = _run([*TUNE_SMALL, "--scheduler", f"tcp://127.0.0.1:{s.getsockname()[1]}"],
                       capsys)
        took = time.perf_counter() - t0
    assert rc == 1 and len(err) == 1 and "no Dask scheduler answered within 1 s" in err[0]
    assert took < 60


def test_a_refused_port_and_a_service_of_another_protocol_are_exit_1(
        short_scheduler_timeout, capsys) -> None:
    import socket
    import threading

    with socket.socket() as s:  # a free port: nothing listens once it is closed
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    rc, err = _run([*TUNE_SMALL, "--scheduler", f"tcp://127.0.0.1:{port}"], capsys)
    assert rc == 1 and len(err) == 1 and "cannot connect" in err[0], err

    srv = _silent_listener()

    def http_like() -> None:  # answers anything with an HTTP error and hangs up
        for _ in range(4):
            try:
                conn, _ = srv.accept()
            except OSError:
                return
            with conn:
                conn.recv(1024)
                conn.sendall(b"HTTP/1.0 400 Bad Request\r\n\r\n")

    threading.Thread(target=http_like, daemon=True).start()
    try:
        rc, err = _run([*TUNE_SMALL, "--scheduler",
                        f"tcp://127.0.0.1:{srv.getsockname()[1]}"], capsys)
    finally:
        srv.close()
    assert rc == 1 and len(err) == 1 and "Dask scheduler" in err[0], err


def test_a_scheduler_without_workers_and_a_worker_address_are_exit_1(
        short_scheduler_timeout, capsys) -> None:
    from dask.distributed import LocalCluster

    kw = {"processes": False, "protocol": "tcp", "host": "127.0.0.1",
          "dashboard_address": "127.0.0.1:0"}
    with LocalCluster(n_workers=0, **kw) as empty:
        rc, err = _run([*TUNE_SMALL, "--scheduler", empty.scheduler_address], capsys)
    assert rc == 1 and len(err) == 1 and "no worker joined it within 1 s" in err[0], err
    with LocalCluster(n_workers=1, **kw) as one:
        worker = next(iter(one.scheduler_info["workers"]))
        rc, err = _run([*TUNE_SMALL, "--scheduler", worker], capsys)
    assert rc == 1 and len(err) == 1 and "not a Dask scheduler" in err[0], err


def test_ctrl_c_during_tune_is_one_line_exit_130_and_the_workers_stop(tmp_path) -> None:
    """A terminal's Ctrl-C (SIGINT to the process group) printed ~70 lines of worker
    tracebacks; now: one line, exit 130, best-so-far.toml, no worker left."""
    import re
    import signal
    import subprocess
    import sys
    import threading
    import time

    psutil = pytest.importorskip("psutil")
    out = tmp_path / "t"
    env = dict(os.environ, SRWNN_CACHE_DIR=str(tmp_path / "cache"))
    proc = subprocess.Popen(
        [sys.executable, "-m", "srwnn", "tune", "--budget", "100000", "--horizon", "20",
         "--workers", "1", "--out", str(out)], stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE, start_new_session=True, env=env, cwd=tmp_path,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    chunks: list[bytes] = []
    reader = threading.Thread(target=lambda: chunks.extend(iter(
        lambda: proc.stderr.read1(4096), b"")), daemon=True)
    reader.start()
    deadline = time.monotonic() + 240
    searching = re.compile(rb"\| *[1-9][0-9]*/100000")  # the bar has counted evaluations
    while not searching.search(b"".join(chunks)) and time.monotonic() < deadline:
        time.sleep(0.2)
    workers = psutil.Process(proc.pid).children(recursive=True)
    os.killpg(proc.pid, signal.SIGINT)
    rc = proc.wait(timeout=120)
    reader.join(timeout=10)
    text = b"".join(chunks).decode(errors="replace")
    lines = [ln for ln in text.replace("\r", "\n").splitlines() if ln.strip()
             and not ln.startswith("tune:")]  # the progress bar's own refreshes
    assert rc == 130, text[-2000:]
    assert len(lines) == 1 and lines[0].startswith("srwnn tune: interrupted"), lines[:20]
    assert (out / "best-so-far.toml").exists() and not (out / "design.toml").exists()
    time.sleep(1)
    assert workers and not [w for w in workers if w.is_running()
                            and w.status() != psutil.STATUS_ZOMBIE]
