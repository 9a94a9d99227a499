"""The one file guard: refuse to overwrite unless asked, write atomically, strict JSON.

Every writer of srwnn (results, CSV, figures, the C package, the derivation, the report)
goes through these, so that no output is overwritten silently, a full disk or an interrupted
run never leaves a truncated file (a temporary file in the same folder is renamed over the
target), and JSON output never holds ``NaN`` or ``Infinity`` (they are written as ``null``).
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np


def refuse_overwrite(path: str | Path, overwrite: bool, *, hint: str = "overwrite=True"
                     ) -> Path:
    """Return ``path``; raise ``FileExistsError`` if it exists and ``overwrite`` is false."""
    path = Path(path)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path} exists; pass {hint} to replace it")
    return path


@contextlib.contextmanager
def atomic_path(path: str | Path, *, overwrite: bool = True, hint: str = "overwrite=True"
                ) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it over ``path`` when the block ends.

    On an exception the temporary file is removed and ``path`` is left as it was.
    """
    path = refuse_overwrite(path, overwrite, hint=hint)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.replace(tmp_path, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp_path.unlink()
        raise


def atomic_write_text(path: str | Path, text: str, *, overwrite: bool = False,
                      hint: str = "overwrite=True") -> Path:
    """Write ``text`` to ``path`` atomically (refusing an existing file unless ``overwrite``)."""
    path = Path(path)
    with atomic_path(path, overwrite=overwrite, hint=hint) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
    return path


def strict(obj: object) -> object:
    """``obj`` with every non-finite float replaced by ``None`` and NumPy scalars unboxed."""
    if isinstance(obj, dict):
        return {str(k): strict(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [strict(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return strict(obj.tolist())
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def json_text(obj: object, *, indent: int | None = 1) -> str:
    """Strict JSON (no NaN, no Infinity: they become ``null``), newline-terminated."""
    return json.dumps(strict(obj), indent=indent, allow_nan=False) + "\n"


def write_json(path: str | Path, obj: object, *, overwrite: bool = False,
               hint: str = "overwrite=True") -> Path:
    """Write strict JSON atomically."""
    return atomic_write_text(path, json_text(obj), overwrite=overwrite, hint=hint)


#: Marker file of a folder whose writer has not finished (interrupted, failed or running).
INCOMPLETE = "INCOMPLETE"


def prepare_folder(path: str | Path, marker: str, *, force: bool, owner: str,
                   hint: str = "--force") -> str:
    """Create the output folder ``path`` or accept it; refuse a foreign one unless ``force``.

    A folder is accepted if it is new or empty (``"new"``), holds ``marker`` (an earlier run
    of ``owner``: ``"ours"``) or ``force`` is given (``"forced"``). ``marker`` is written.

    Raises
    ------
    FileExistsError
        ``path`` is a file, or a non-empty folder without ``marker`` and ``force`` is false.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise FileExistsError(f"{path} exists and is not a folder")
    state = "new"
    if path.is_dir() and any(path.iterdir()):
        if (path / marker).exists():
            state = "ours"
        elif force:
            state = "forced"
        else:
            raise FileExistsError(f"{path} is a non-empty folder not written by {owner}; "
                                  f"pass {hint} to write into it")
    path.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path / marker, f"written by {owner}\n", overwrite=True)
    return state


@contextlib.contextmanager
def incomplete_marker(folder: str | Path, what: str) -> Iterator[Path]:
    """Mark ``folder`` :data:`INCOMPLETE` while the block runs; unmark it when it succeeds.

    An interrupted or failed run leaves the marker (saying so), so a folder never passes for
    a finished run while it holds a part of one.
    """
    marker = Path(folder) / INCOMPLETE
    atomic_write_text(marker, f"{what} did not finish: the files here may be partial or mix "
                              "two runs; run it again\n", overwrite=True)
    yield marker
    marker.unlink()


@contextlib.contextmanager
def folder_lock(folder: str | Path, *, wait: bool = True) -> Iterator[None]:
    """Hold an exclusive lock on the folder ``folder`` (``flock`` on its descriptor).

    Two runs writing the same folder take turns, so the files of one write (``run.csv`` and
    ``run.json``; a whole reproduction) never mix two runs. No file is created; where
    ``fcntl`` is missing (Windows) no lock is taken.

    Raises
    ------
    BlockingIOError
        ``wait`` is false and another process holds the lock.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        yield
        return
    fd = os.open(folder, os.O_RDONLY)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
        except BlockingIOError:
            raise BlockingIOError(errno.EWOULDBLOCK, "being written by another srwnn run",
                                  str(folder)) from None
        yield
    finally:
        os.close(fd)  # closing the descriptor releases the lock
