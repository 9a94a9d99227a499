"""A wall-clock budget for symbolic work that can blow up: "undecided", never a hang.

sympy on the ``Max``/``Min``/``Piecewise`` of a projection or a dead zone, or on a large
user network, can run for hours (issue 15: a projection design once spent more than 30
minutes in one proof). :func:`within_budget` runs such work for at most ``seconds`` and
returns :data:`TIMEOUT` instead of its value when the budget is spent; the checks then
report "undecided" and fall back to a check that can still fail
(:mod:`srwnn.verification.proofs.stated_terms`).

In the main thread of a POSIX process the work runs in place under ``setitimer``
(``SIGALRM`` interrupts sympy between two Python bytecodes; CasADi's C calls are short).
Elsewhere (a worker thread, or no ``SIGALRM``) it runs in a forked child process that is
ended when the budget is spent; where neither is possible it runs unbudgeted and says so.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

T = TypeVar("T")


class BudgetSpent(Exception):  # noqa: N818 - a signal, not an error the user sees
    """Raised inside the work when its wall-clock budget is spent."""


@dataclass(frozen=True)
class Budgeted:
    """What :func:`within_budget` gives back.

    Attributes
    ----------
    value : object
        The work's return value (``None`` when it timed out).
    timed_out : bool
    seconds : float
        Wall-clock time spent.
    how : str
        ``"timer"`` (SIGALRM in place), ``"process"`` (a forked child) or ``"unbudgeted"``.
    """

    value: object
    timed_out: bool
    seconds: float
    how: str


def _raise_spent(signum: int, frame: object) -> None:
    raise BudgetSpent


def _in_place(fn: Callable[[], T], seconds: float) -> Budgeted:
    start = time.perf_counter()
    outer, _ = signal.getitimer(signal.ITIMER_REAL)  # an enclosing budget's time left
    ours_first = outer <= 0 or seconds < outer
    old_handler = signal.signal(signal.SIGALRM, _raise_spent)
    signal.setitimer(signal.ITIMER_REAL, seconds if ours_first else outer)
    try:
        value, spent = fn(), False
    except BudgetSpent:
        value, spent = None, True
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old_handler)
    elapsed = time.perf_counter() - start
    if outer > 0:
        if (spent and not ours_first) or outer - elapsed <= 0:
            raise BudgetSpent  # the enclosing deadline: it is the enclosing budget's turn
        signal.setitimer(signal.ITIMER_REAL, outer - elapsed)
    return Budgeted(value, spent, elapsed, "timer")


def _child(fn: Callable[[], T], conn: object) -> None:  # pragma: no cover - in the child
    try:
        conn.send(("ok", fn()))
    except BaseException as exc:  # noqa: BLE001 - everything goes back to the parent
        conn.send(("error", exc))
    finally:
        conn.close()


def _in_process(fn: Callable[[], T], seconds: float) -> Budgeted:
    start = time.perf_counter()
    ctx = multiprocessing.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(fn, child), daemon=True)
    proc.start()
    child.close()
    try:
        ready = parent.poll(seconds)
        if ready:
            status, value = parent.recv()
    finally:
        if proc.is_alive():
            proc.kill()  # our own child, by its handle
        proc.join()
        parent.close()
    elapsed = time.perf_counter() - start
    if not ready:
        return Budgeted(None, True, elapsed, "process")
    if status == "error":
        raise value
    return Budgeted(value, False, elapsed, "process")


def within_budget(fn: Callable[[], T], seconds: float) -> Budgeted:
    """Run ``fn()`` for at most ``seconds`` of wall-clock time.

    Parameters
    ----------
    fn : callable
        The work (no arguments); what it raises is raised here (except the budget's own
        signal).
    seconds : float
        The budget, > 0.

    Returns
    -------
    Budgeted

    Raises
    ------
    ValueError
        If ``seconds`` is not a positive number.
    """
    if not isinstance(seconds, (int, float)) or not seconds > 0:
        raise ValueError(f"seconds must be a positive number, got {seconds!r}")
    if hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread():
        return _in_place(fn, float(seconds))
    if hasattr(os, "fork"):
        return _in_process(fn, float(seconds))
    start = time.perf_counter()
    value = fn()
    return Budgeted(value, False, time.perf_counter() - start, "unbudgeted")


__all__ = ["BudgetSpent", "Budgeted", "within_budget"]
