"""Every file of a C package folder accounted for (a part of ``srwnn check-package``).

A file in the folder is one of three kinds, or it is a failure:

* the manifest;
* a generated file: its bytes must equal the regeneration from the manifest (the README
  included, with its measured and verified sections), and its digest the manifest's
  ``sha256`` entry;
* a build product of the package's own Makefile (``make``, ``make cortex-m4``): it must equal,
  byte for byte, a rebuild of the regenerated sources in a scratch folder with the
  Makefile's defaults. gcc and binutils build these reproducibly (measured: two folders give
  identical bytes), so a replaced ``libsrwnn_controller.so`` fails, and so does one built
  with other flags (the message says to ``make clean``).

Anything else (``evil.c``, ``math_override.h``, a sub-folder, a symbolic link) is a failure
naming it: a header beside the sources can shadow a system one at the next build.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from srwnn.numeric.codegen.sources import BASENAME, MANIFEST
from srwnn.numeric.codegen.spec import HOST_PRODUCTS, TARGET_PRODUCTS

#: Seconds a rebuild of the build products may take.
REBUILD_TIMEOUT = 600


def sha256_bytes(data: bytes) -> str:
    """SHA-256 hex digest of ``data``."""
    return hashlib.sha256(data).hexdigest()


def _first_difference(disk: bytes, want: bytes) -> str:
    a = disk.decode("utf-8", "replace").split("\n")
    b = want.decode("utf-8", "replace").split("\n")
    for i, (x, y) in enumerate(zip(a, b, strict=False), start=1):
        if x != y:
            # show the lines around their first differing character (a \r, a sign, a digit)
            c = next((k for k, (p, q) in enumerate(zip(x, y, strict=False)) if p != q),
                     min(len(x), len(y)))
            lo = max(0, c - 30)
            return f"line {i}: {x[lo:c + 30]!r} != regenerated {y[lo:c + 30]!r}"
    if len(a) != len(b):
        return f"{len(a)} lines != regenerated {len(b)}"
    return "the bytes differ (line endings or encoding)"


def check_files(directory: Path, texts: dict[str, str], recorded_sha: dict[str, str],
                target: str | None, failures: list[str], passed: list[str]) -> None:
    """Compare the folder with the regenerated ``texts``; append what held and what did not.

    Parameters
    ----------
    directory : pathlib.Path
    texts : dict
        Every generated file's regenerated text (the full README).
    recorded_sha : dict
        The manifest's ``sha256``.
    target : {None, "cortex-m4"}
    failures, passed : list of str
    """
    want = {name: text.encode() for name, text in texts.items()}
    products = set(HOST_PRODUCTS) | (set(TARGET_PRODUCTS) if target else set())
    built, n_same = [], 0
    for entry in sorted(os.scandir(directory), key=lambda e: e.name):
        name = entry.name
        if entry.is_symlink():
            failures.append(f"{name} is a symbolic link: a package holds regular files only")
        elif entry.is_dir():
            failures.append(f"{name}/ is a folder that no package has")
        elif name == MANIFEST:
            continue
        elif not entry.is_file():
            failures.append(f"{name} is not a regular file")
        elif name in want:
            disk = Path(entry.path).read_bytes()
            if disk == want[name]:
                n_same += 1
            else:
                failures.append(f"{name} differs from the regeneration from the manifest: "
                                f"{_first_difference(disk, want[name])}")
        elif name in products:
            built.append(name)
        else:
            failures.append(f"{name} is not a file of the package: srwnn codegen did not "
                            "write it and its Makefile does not build it (remove it)")
    for name in want:
        if not (directory / name).exists() and not (directory / name).is_symlink():
            failures.append(f"{name} is missing")
    if n_same == len(want):
        passed.append(f"{n_same} generated files byte-identical to the regeneration")
    fresh_sha = {name: sha256_bytes(data) for name, data in want.items()}
    if recorded_sha == fresh_sha:
        passed.append("the manifest's sha256 of every file matches the regeneration")
    else:
        bad = sorted(set(recorded_sha) ^ set(fresh_sha)
                     | {k for k in fresh_sha if recorded_sha.get(k) != fresh_sha[k]})
        failures.append(f"the manifest's sha256 differs from the regeneration for: "
                        f"{', '.join(bad)}")
    if built:
        _check_products(directory, texts, built, failures, passed)


def _make_targets(products: list[str]) -> list[str]:
    # the stack-usage file is a by-product of the Cortex-M4 object's rule
    return sorted({f"{BASENAME}_cm4.o" if p.endswith(".su") else p for p in products})


def _check_products(directory: Path, texts: dict[str, str], products: list[str],
                    failures: list[str], passed: list[str]) -> None:
    """Rebuild the present build products from the regenerated sources; compare bytes."""
    make = shutil.which("make")
    if make is None:
        for name in products:
            failures.append(f"{name} is a build product, and make is not installed here to "
                            "rebuild it and vouch for it (remove it, or make clean)")
        return
    with tempfile.TemporaryDirectory(prefix="srwnn-rebuild-") as tmp:
        for name, text in texts.items():
            (Path(tmp) / name).write_text(text)
        try:
            proc = subprocess.run([make, "-s", "-C", tmp, *_make_targets(products)],
                                  capture_output=True, text=True, check=False,
                                  timeout=REBUILD_TIMEOUT)
            why = "" if proc.returncode == 0 else (proc.stderr.strip().splitlines() or [""])[-1]
        except subprocess.TimeoutExpired:
            why = f"the rebuild took more than {REBUILD_TIMEOUT} s"
        same = []
        for name in products:
            fresh = Path(tmp) / name
            if not fresh.is_file():
                failures.append(f"{name} is a build product that cannot be rebuilt here to "
                                f"vouch for it ({why[:100] or 'not built'}): remove it "
                                "(make clean)")
            elif fresh.read_bytes() != (directory / name).read_bytes():
                failures.append(f"{name} differs from a rebuild of the checked sources with "
                                "the Makefile's defaults (replaced, or built with other flags "
                                "or another compiler): remove it (make clean) and rebuild")
            else:
                same.append(name)
    if same:
        passed.append(f"build products identical to a rebuild of the checked sources: "
                      f"{', '.join(same)}")
