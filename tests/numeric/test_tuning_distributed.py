"""The same seed gives the same design on 1 or 2 local workers and on an external cluster.

Small budget, short horizon, few seeds; the external cluster is a ``dask scheduler`` and a
``dask worker`` on 127.0.0.1 at a free port, started and stopped here within bounded time.
"""

import dataclasses
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from srwnn.numeric.tuning import search as tuning
from srwnn.numeric.tuning.cluster import dask_client
from srwnn.numeric.tuning.distributed import DaskEvaluator, worker_stats
from srwnn.numeric.tuning.gains import CORE_GAINS
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.scenarios.catalog import paper_scenario

pytest.importorskip("distributed")

SHORT = dataclasses.replace(paper_scenario(), horizon=10.0)
BUDGET, SEED = 16, 11


@pytest.fixture(scope="module")
def problem():
    d = paper_design()
    runs = tuning.run_set(d, [SHORT], range(4), CORE_GAINS)
    guard = tuning.run_set(d, [dataclasses.replace(SHORT, horizon=30.0)], range(1),
                           CORE_GAINS)
    ref = tuning.search(d, runs, tuning.local_evaluator, budget=BUDGET, seed=SEED, guard=guard)
    return d, runs, guard, ref


def _listeners() -> list[str]:
    """The addresses this process and its children listen on (TCP)."""
    psutil = pytest.importorskip("psutil")
    me = psutil.Process()
    out = []
    for proc in (me, *me.children(recursive=True)):
        out += [c.laddr.ip for c in proc.net_connections(kind="tcp")
                if c.status == psutil.CONN_LISTEN]
    return out


def test_the_listener_check_sees_a_listener_on_all_interfaces():
    with socket.socket() as s:  # the check's teeth: 0.0.0.0 is not the loopback
        s.bind(("0.0.0.0", 0))
        s.listen()
        assert "0.0.0.0" in _listeners()


def _search_on(client, problem, batch_size):
    d, runs, guard, _ = problem
    ev = DaskEvaluator(client, batch_size=batch_size)
    res = tuning.search(d, runs, ev, budget=BUDGET, seed=SEED, guard=guard)
    return res, ev, client.run(worker_stats)


@pytest.mark.parametrize("workers,batch", [(1, 64), (2, 3)])
def test_local_cluster_gives_the_local_design(problem, workers, batch):
    _, runs, guard, ref = problem
    kernels = {s.digest for s in runs.specs + guard.specs}  # the horizon is not in the C
    with dask_client(workers=workers) as client:
        res, ev, stats = _search_on(client, problem, batch)
        listening = _listeners()
    # the local cluster (scheduler, dashboard, workers) listens on the loopback only
    assert listening and all(ip == "127.0.0.1" for ip in listening), listening
    assert res.best_gains == ref.best_gains and res.history == ref.history
    assert len(stats) == workers
    # tasks of `batch` rollouts; each worker built each kernel (training, guard) once
    assert ev.tasks > res.generations
    for st in stats.values():  # warmed by client.run: every kernel on every worker, once
        assert st["loads"] == len(st["digests"]) == len(kernels)
        assert st["calls"] >= st["loads"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _dask_cli() -> list[str]:
    exe = Path(sys.executable).with_name("dask")
    found = str(exe) if exe.exists() else shutil.which("dask")
    if found is None:
        pytest.skip("the dask command line is not installed")
    return [found]


def test_external_scheduler_gives_the_local_design(problem, tmp_path):
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ)
    log = open(tmp_path / "dask.log", "w")
    procs = [subprocess.Popen([*_dask_cli(), "scheduler", "--host", "127.0.0.1", "--port",
                               str(port), "--no-dashboard"], stdout=log, stderr=log, env=env)]
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
                break
            except OSError:
                time.sleep(0.2)
        procs.append(subprocess.Popen(
            [*_dask_cli(), "worker", addr, "--nworkers", "1", "--nthreads", "1",
             "--no-dashboard", "--host", "127.0.0.1"], stdout=log, stderr=log, env=env))
        with dask_client(addr) as client:
            client.wait_for_workers(1, timeout=60)
            res, _, stats = _search_on(client, problem, 8)
        assert res.best_gains == problem[3].best_gains
        assert len(stats) == 1
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in reversed(procs):
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=5)
        log.close()


def test_bad_scheduler_address_is_refused():
    with pytest.raises(ValueError, match="scheduler"):
        with dask_client("localhost:8786"):
            pass
    with pytest.raises(ValueError, match="workers"):
        with dask_client(workers=0):
            pass
    with pytest.raises(ValueError, match="batch_size"):
        DaskEvaluator(None, batch_size=0)
