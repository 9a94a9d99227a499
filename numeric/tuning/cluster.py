"""Where a search's candidates run: a local Dask cluster, or a remote scheduler, checked.

:func:`dask_client` gives the client. A ``LocalCluster`` listens on 127.0.0.1 only and its
workers ignore SIGINT, so a terminal's Ctrl-C stops the search (which keeps its best design)
and the cluster is closed, with no worker tracebacks. A remote ``--scheduler`` address is
checked first: ``tcp://HOST:PORT`` or ``tls://HOST:PORT`` (the latter with Dask's TLS
configuration), a bad one is a ``ValueError``; then the service there must answer as a Dask
scheduler, with a worker, within :data:`SCHEDULER_TIMEOUT` s, or an ``OSError`` says what
failed (``distributed.Client(timeout=)`` does not bound the comm handshake: a listener that
never answers hung it, dask/distributed#8071).
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import multiprocessing
import os
import signal
import socket
import threading
import time
import urllib.parse
from collections.abc import Iterator

#: Seconds a remote scheduler has to answer (connect, handshake and identity) and to show
#: at least one worker; a service that is not a Dask scheduler fails in this time.
SCHEDULER_TIMEOUT = 20.0


def scheduler_address(address: object) -> tuple[str, str, int]:
    """``(scheme, host, port)`` of ``tcp://HOST:PORT`` or ``tls://HOST:PORT``.

    Raises
    ------
    ValueError
        Naming the address, for anything else.
    """
    bad = ValueError(f"scheduler must be an address tcp://HOST:PORT or tls://HOST:PORT, got "
                     f"{address!r}")
    if not isinstance(address, str):
        raise bad
    try:
        parts = urllib.parse.urlsplit(address.strip())
        port = parts.port
    except ValueError:  # a port that is not a number in [0, 65535], an unclosed [
        raise bad from None
    if (parts.scheme not in ("tcp", "tls") or not parts.hostname or port is None
            or not 0 < port < 65536 or parts.path not in ("", "/") or parts.query
            or parts.fragment):
        raise bad
    return parts.scheme, parts.hostname, port


def scheduler_security(address: str) -> object:
    """The ``distributed.Security`` a connection to ``address`` uses: Dask's configuration.

    Raises
    ------
    ValueError
        A ``tls://`` address while Dask's configuration holds no TLS settings for a client
        (``distributed.comm.tls.ca-file`` and ``distributed.comm.tls.client.cert`` / ``key``,
        e.g. from ``DASK_DISTRIBUTED__COMM__TLS__CA_FILE``).
    """
    from distributed.security import Security  # heavy: only when a cluster is asked

    scheme, _, _ = scheduler_address(address)
    security = Security()
    if scheme == "tls" and security.get_connection_args("client")["ssl_context"] is None:
        raise ValueError(
            f"scheduler {address}: tls:// needs Dask's TLS settings for a client "
            "(distributed.comm.tls.ca-file, distributed.comm.tls.client.cert and .key in the "
            "Dask configuration or DASK_DISTRIBUTED__COMM__TLS__* variables); none are set")
    return security


async def _identity(address: str, security: object, timeout: float) -> object:
    from distributed.comm import connect

    comm = await connect(address, timeout=timeout, **security.get_connection_args("client"))
    try:
        await comm.write({"op": "identity", "n_workers": 0, "reply": True})
        return await comm.read()
    finally:
        await comm.close()


def check_scheduler(address: str, security: object,
                    timeout: float | None = None) -> dict[str, object]:
    """Ask the service at ``address`` who it is, within ``timeout`` s (connect, handshake and
    reply together: ``Client(timeout=)`` does not bound the handshake, so a listener that
    never answers would hang it).

    Returns
    -------
    dict
        The scheduler's identity (``type`` ``"Scheduler"``, ``n_workers``, ...).

    Raises
    ------
    OSError
        One line: nothing listens, the service does not answer in time, or it is not a Dask
        scheduler.
    """
    timeout = SCHEDULER_TIMEOUT if timeout is None else timeout
    _, host, port = scheduler_address(address)
    try:  # a refused port or an unknown host fails now, not after dask's retries
        socket.create_connection((host, port), timeout=timeout).close()
    except OSError as exc:
        text = exc.strerror or str(exc) or type(exc).__name__
        raise ConnectionError(f"scheduler {address}: cannot connect ({text})") from None
    try:
        ident = asyncio.run(asyncio.wait_for(_identity(address, security, timeout), timeout))
    except (asyncio.TimeoutError, TimeoutError):
        raise TimeoutError(f"scheduler {address}: no Dask scheduler answered within "
                           f"{timeout:g} s") from None
    except Exception as exc:  # refused, reset, a peer that speaks another protocol
        text = " ".join(str(exc).split())[:200] or type(exc).__name__
        raise ConnectionError(f"scheduler {address}: not reachable as a Dask scheduler "
                              f"({text})") from None
    if not isinstance(ident, dict) or ident.get("type") != "Scheduler":
        kind = ident.get("type") if isinstance(ident, dict) else type(ident).__name__
        raise ConnectionError(f"scheduler {address}: the service there is not a Dask "
                              f"scheduler (it answers as {kind!r})")
    return ident


#: The Dask configuration the local workers start with (as environment variables, which a
#: spawned process reads when it imports distributed): only errors in their logs, so that a
#: task cancelled by Ctrl-C does not print a warning.
WORKER_ENVIRONMENT = {"DASK_LOGGING__DISTRIBUTED": "error"}


def _children() -> set[object]:
    """The started child processes of this one (multiprocessing's), read from any thread."""
    while True:
        try:
            return set(multiprocessing.active_children())
        except RuntimeError:  # the set changed while another thread started a process
            continue


def start_local_cluster(workers: int) -> object:
    """A ``LocalCluster`` of ``workers`` processes whose workers ignore SIGINT.

    A terminal's Ctrl-C goes to the whole process group: workers that take it die with some
    70 lines of tracebacks. An ignored signal is the one disposition a spawned process
    inherits (a handler or a blocked mask is reset across exec), so this process ignores
    SIGINT while the worker processes are launched, with :data:`WORKER_ENVIRONMENT` set, and
    takes it back as soon as they exist (the cluster is built in a helper thread meanwhile):
    a Ctrl-C is missed for a fraction of a second, not for the seconds the workers take to
    start. After that Ctrl-C reaches this process alone, which stops the search and closes
    the cluster.
    """
    from dask.distributed import LocalCluster  # heavy: only when a cluster is asked

    box: dict[str, object] = {}

    def build() -> None:
        try:  # every listener on the loopback: ":0" would bind the dashboard to 0.0.0.0,
            # and None does not turn its HTTP server off (it binds port 8787 instead)
            box["cluster"] = LocalCluster(n_workers=workers, threads_per_worker=1,
                                          processes=True, dashboard_address="127.0.0.1:0",
                                          host="127.0.0.1")
        except BaseException as exc:  # handed to the caller's thread below
            box["error"] = exc

    saved = {k: os.environ.get(k) for k in WORKER_ENVIRONMENT}
    before = _children()
    main = threading.current_thread() is threading.main_thread()
    old = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    thread = threading.Thread(target=build, name="srwnn LocalCluster", daemon=True)
    try:
        os.environ.update(WORKER_ENVIRONMENT)
        thread.start()
        deadline = time.monotonic() + 120
        while (thread.is_alive() and len(_children() - before) < workers
               and time.monotonic() < deadline):
            time.sleep(0.01)
    finally:
        if main:
            signal.signal(signal.SIGINT, old)
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
    try:
        thread.join()
    except KeyboardInterrupt:  # the workers are starting: close them before stopping
        thread.join()
        with contextlib.suppress(Exception):
            box["cluster"].close()
        raise
    if "error" in box:
        raise box["error"]
    return box["cluster"]


@contextlib.contextmanager
def dask_client(scheduler: str | None = None, workers: int = 1) -> Iterator[object]:
    """A Dask client: a local cluster of ``workers`` processes, or ``scheduler``'s cluster.

    Parameters
    ----------
    scheduler : str, optional
        ``tcp://HOST:PORT`` (or ``tls://`` with Dask's TLS configuration) of a running
        ``dask scheduler``, checked within :data:`SCHEDULER_TIMEOUT` s to be one and to have
        a worker; ``None`` starts a ``LocalCluster(n_workers=workers, threads_per_worker=1,
        processes=True)`` whose scheduler, workers and dashboard listen on 127.0.0.1 only,
        and whose workers ignore SIGINT (Ctrl-C stops the caller, which closes them).
    workers : int
        Worker processes of the local cluster (ignored with ``scheduler``).

    Raises
    ------
    ValueError
        ``workers`` < 1, a scheduler address that is not ``tcp://HOST:PORT`` or
        ``tls://HOST:PORT``, or ``tls://`` without TLS settings.
    OSError
        The scheduler is not there, does not answer in time, is not a Dask scheduler or has
        no worker (:func:`check_scheduler`).
    """
    from dask.distributed import Client  # heavy: only when a cluster is asked

    if scheduler is None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
        cluster = client = None
        try:
            with _quiet_dask():
                cluster = start_local_cluster(workers)
            client = Client(cluster)
            _drop_unread_gather_exits(client)
            yield client
        finally:  # also after a Ctrl-C that arrived while the workers started
            with _quiet_dask():
                for part in (client, cluster):
                    if part is not None:
                        with contextlib.suppress(Exception):
                            part.close()
        return
    security = scheduler_security(scheduler)
    check_scheduler(scheduler, security)
    client = Client(scheduler, security=security, timeout=f"{SCHEDULER_TIMEOUT:g}s")
    _drop_unread_gather_exits(client)
    try:
        try:
            client.wait_for_workers(1, timeout=SCHEDULER_TIMEOUT)
        except Exception:
            raise TimeoutError(f"scheduler {scheduler}: no worker joined it within "
                               f"{SCHEDULER_TIMEOUT:g} s (start one: dask worker "
                               f"{scheduler})") from None
        yield client
    finally:
        with _quiet_dask(), contextlib.suppress(Exception):
            client.close()


def _drop_unread_gather_exits(client: object) -> None:
    """Drop asyncio's "Task exception was never retrieved" for distributed's ``AllExit``.

    A gather cut short (Ctrl-C, its futures cancelled) leaves one waiting task per future;
    distributed stops reading them at the first, and asyncio logs each of the others with
    a traceback when it is collected. They carry no information; any other exception of
    the client's loop is still handled by the loop's default handler.
    """
    from distributed.client import AllExit

    loop = client.loop.asyncio_loop

    def handler(lp: asyncio.AbstractEventLoop, context: dict) -> None:
        if isinstance(context.get("exception"), AllExit):
            return
        lp.default_exception_handler(context)

    loop.call_soon_threadsafe(loop.set_exception_handler, handler)


@contextlib.contextmanager
def _quiet_dask() -> Iterator[None]:
    """Dask's own log lines (a cancelled task, a closing worker) off while the cluster starts
    and stops: the command reports in one line what went wrong."""
    loggers = [logging.getLogger(n) for n in ("distributed", "asyncio")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


__all__ = ["SCHEDULER_TIMEOUT", "WORKER_ENVIRONMENT", "check_scheduler", "dask_client",
           "scheduler_address", "scheduler_security", "start_local_cluster"]
