"""Compile generated C with the system compiler; cache shared libraries by a source hash.

Every flag srwnn passes to the compiler is defined here. The cache lives in
``$SRWNN_CACHE_DIR`` (or ``~/.cache/srwnn``); an entry's name is the SHA-256 of the compiler,
its version line, the flags and every source's bytes, so a changed design, compiler or flag
never reuses a stale library.
"""

from __future__ import annotations

import functools
import hashlib
import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path

from srwnn.symbolic.errors import CompilationError

#: Language and warning flags of every build (the issue's no-warning contract).
STD_FLAGS = ("-std=c99", "-Wall", "-Wextra")
#: Optimisation of product builds.
OPT_FLAGS = ("-O3",)
#: Extra flags of a shared library. Without -fno-semantic-interposition every call between
#: the generated functions (even CasADi's tiny casadi_sq) would go through the PLT, uninlined.
SHARED_FLAGS = ("-fPIC", "-shared", "-fno-semantic-interposition")
#: Sanitizer builds: abort at the first report so a test sees a non-zero exit.
SANITIZE_FLAGS = (
    "-O1", "-g", "-fsanitize=address,undefined", "-fno-omit-frame-pointer",
    "-fno-sanitize-recover=all",
)
#: Libraries to link.
LINK_LIBS = ("-lm",)
#: Environment variable of the cache directory.
CACHE_ENV = "SRWNN_CACHE_DIR"


def cache_dir() -> Path:
    """The compile cache directory (created on first use)."""
    root = os.environ.get(CACHE_ENV)
    path = Path(root) if root else Path.home() / ".cache" / "srwnn"
    path.mkdir(parents=True, exist_ok=True)
    return path


def compiler() -> str:
    """The C compiler: ``$CC`` if set, else the first of ``cc``, ``gcc``, ``clang`` on PATH.

    Raises
    ------
    CompilationError
        If none is found.
    """
    env = os.environ.get("CC")
    candidates = [env] if env else ["cc", "gcc", "clang"]
    for name in candidates:
        path = shutil.which(name)
        if path:
            return path
    raise CompilationError(f"no C compiler found (tried {', '.join(candidates)}; set CC)")


@functools.lru_cache(maxsize=8)
def _version_line(cc: str) -> str:
    try:
        out = subprocess.run([cc, "--version"], capture_output=True, text=True, check=False)
    except OSError as exc:  # pragma: no cover - compiler vanished between which() and here
        raise CompilationError(f"cannot run {cc}: {exc}") from exc
    return (out.stdout or out.stderr).splitlines()[0] if (out.stdout or out.stderr) else cc


def build_flags(*, shared: bool = True, opt: Sequence[str] = OPT_FLAGS,
                extra: Sequence[str] = ()) -> list[str]:
    """The full flag list (before sources) of one build.

    Parameters
    ----------
    shared : bool
        A shared library (``-fPIC -shared``) rather than an executable.
    opt : sequence of str
        Optimisation flags; :data:`OPT_FLAGS` by default.
    extra : sequence of str
        Appended last (``-Werror`` in the warning test, :data:`SANITIZE_FLAGS`, ...).
    """
    return [*STD_FLAGS, *opt, *(SHARED_FLAGS if shared else ()), *extra]


def _digest(cc: str, flags: Sequence[str], sources: Sequence[Path]) -> str:
    h = hashlib.sha256()
    for part in (cc, _version_line(cc), *flags):
        h.update(part.encode())
        h.update(b"\0")
    for src in sources:
        h.update(src.name.encode())
        h.update(b"\0")
        h.update(src.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def run_compiler(sources: Sequence[str | Path], output: str | Path, flags: Sequence[str],
                 include_dirs: Sequence[str | Path] = ()) -> str:
    """Run the compiler once; return its diagnostics (stderr), raise on failure.

    Raises
    ------
    CompilationError
        Non-zero exit; the message carries the command's tail of stderr.
    """
    cc = compiler()
    incs = [f"-I{d}" for d in include_dirs]
    cmd = [cc, *flags, *incs, "-o", str(output), *map(str, sources), *LINK_LIBS]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        tail = " | ".join(proc.stderr.strip().splitlines()[-6:])
        raise CompilationError(f"{Path(cc).name} failed (exit {proc.returncode}): {tail}")
    return proc.stderr


def compile_cached(
    sources: Sequence[str | Path],
    *,
    shared: bool = True,
    opt: Sequence[str] = OPT_FLAGS,
    extra: Sequence[str] = (),
    include_dirs: Sequence[str | Path] = (),
    name: str = "srwnn",
) -> Path:
    """Compile ``sources`` into a cached shared library (or executable); return its path.

    Headers the sources include must be passed too (they are part of the hash) or lie in
    ``include_dirs``, whose ``*.h`` files are hashed as well.

    Parameters
    ----------
    sources : sequence of path
        ``.c`` files to compile and ``.h`` files they include.
    shared : bool
        Shared library (default) or executable.
    opt, extra : sequence of str
        See :func:`build_flags`.
    include_dirs : sequence of path
        ``-I`` directories.
    name : str
        Readable prefix of the cached file's name.

    Returns
    -------
    pathlib.Path
        ``<cache>/<name>-<hash16>.so`` (or without suffix for an executable).

    Raises
    ------
    CompilationError
    """
    paths = [Path(s) for s in sources]
    for p in paths:
        if not p.is_file():
            raise ValueError(f"sources: {str(p)!r} is not a file")
    hashed = list(paths)
    for d in include_dirs:
        hashed += sorted(Path(d).glob("*.h"))
    flags = build_flags(shared=shared, opt=opt, extra=extra)
    cc = compiler()
    key = _digest(cc, flags, hashed)[:16]
    target = cache_dir() / (f"{name}-{key}.so" if shared else f"{name}-{key}")
    if target.is_file():
        return target
    c_files = [p for p in paths if p.suffix == ".c"]
    # Compile beside the target and rename: a concurrent reader never sees half a library.
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.")
    os.close(fd)
    try:
        run_compiler(c_files, tmp, flags, include_dirs)
        os.chmod(tmp, 0o755)
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return target


@functools.lru_cache(maxsize=4)
def sanitizers_available() -> tuple[bool, str]:
    """Whether ``-fsanitize=address,undefined`` builds and runs here, and why not if not.

    Returns
    -------
    (bool, str)
        ``(True, "")`` or ``(False, reason)``.
    """
    try:
        cc = compiler()
    except CompilationError as exc:
        return False, str(exc)
    with tempfile.TemporaryDirectory(prefix="srwnn-san-") as tmp:
        src = Path(tmp) / "probe.c"
        src.write_text("#include <stdlib.h>\nint main(void) { int *p = malloc(4); p[0] = 1;"
                       " int r = p[0] - 1; free(p); return r; }\n")
        exe = Path(tmp) / "probe"
        try:
            run_compiler([src], exe, build_flags(shared=False, opt=(), extra=SANITIZE_FLAGS))
        except CompilationError as exc:
            return False, f"{Path(cc).name} cannot build with -fsanitize=address,undefined: {exc}"
        proc = subprocess.run([str(exe)], capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            return False, f"sanitizer runtime does not run here: {proc.stderr.strip()[:200]}"
    return True, ""
