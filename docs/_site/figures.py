"""Refresh the site's page of `srwnn reproduce` figures (run by hand, not by the docs build).

Usage: python docs/_site/figures.py [--from RESULTS_DIR]

Runs ``srwnn reproduce`` into a temporary folder (about 90 s on two cores; or reads the
folder of an earlier run with ``--from``), then writes ``docs/reproduction/report.md`` (the
run's own report, headed by where it came from: srwnn version, git commit, date, command) and
its PNG figures, reduced to a 128-colour palette (about a third of the bytes; the plots have
few colours). The docs build only reads these committed files: a full reproduction is too
slow for every build, and drawing the figures from a shortened run would show figures that
are not the report's.
"""

from __future__ import annotations

import argparse
import datetime as dt
import io
import subprocess
import sys
import tempfile
from pathlib import Path

from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
TARGET = ROOT / "docs" / "reproduction"


def _commit() -> str:
    done = subprocess.run(["git", "-C", str(ROOT), "describe", "--always", "--dirty"],
                          capture_output=True, text=True, check=False)
    return done.stdout.strip() or "unknown"


def _small_png(path: Path) -> bytes:
    img = Image.open(path).convert("RGB").quantize(colors=128)
    buf = io.BytesIO()
    img.save(buf, format="PNG", optimize=True)
    return buf.getvalue()


def main() -> int:
    """Run (or read) a reproduction and write the page and its figures."""
    from srwnn import __version__

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--from", dest="source", type=Path, default=None,
                    help="folder of an earlier `srwnn reproduce --out` run")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="srwnn-docs-") as tmp:
        source = args.source
        command = f"srwnn reproduce --out {source}" if source else "srwnn reproduce"
        if source is None:
            source = Path(tmp) / "results"
            subprocess.run([sys.executable, "-m", "srwnn", "reproduce", "--out", str(source)],
                           check=True)
        report = (source / "report.md").read_text()
        TARGET.mkdir(parents=True, exist_ok=True)
        for old in TARGET.glob("*.png"):
            old.unlink()
        for png in sorted(source.glob("*.png")):
            (TARGET / png.name).write_bytes(_small_png(png))
    title, _, rest = report.partition("\n")
    note = (f"\n\n!!! note \"Where this page comes from\"\n    The report and figures of "
            f"`{command}` (srwnn {__version__}, commit `{_commit()}`, "
            f"{dt.date.today().isoformat()}), copied by `python docs/_site/figures.py`. The "
            "docs build does not rerun it (about 90 s): run that script to refresh them.\n")
    (TARGET / "report.md").write_text(title + note + rest)
    print(f"wrote {TARGET / 'report.md'} and {len(list(TARGET.glob('*.png')))} figures")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
