"""The one way a figure is written: PNG, atomically, closed, never over a file silently."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display: every figure is written to a file

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from srwnn.numeric.files import atomic_path  # noqa: E402


def save_png(fig: Figure, path: str | Path, *, overwrite: bool = False, dpi: int = 110,
             hint: str = "overwrite=True") -> Path:
    """Write ``fig`` as PNG at ``path`` and close it.

    The PNG is drawn into a temporary file beside ``path`` and renamed over it, so an
    interrupted or failed write never leaves a truncated figure; an existing ``path`` is
    refused unless ``overwrite`` (the error names ``hint``, e.g. ``--force``). The folder is
    created if it is missing.

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path, overwrite=overwrite, hint=hint) as tmp:
            fig.savefig(tmp, dpi=dpi, format="png")
    finally:
        plt.close(fig)
    return path


__all__ = ["save_png"]
