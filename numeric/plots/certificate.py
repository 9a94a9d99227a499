"""The sampled certificate beside the Monte Carlo envelope (issue 16, item 5).

One panel over the falsification horizon: the certified band ``|E1| <= E1_max``, the Monte
Carlo envelope ``max over runs |E1(t)|``, the worst observed ``|E1|`` and the falsifier's
worst trajectory ``E1(t)``, all in degrees.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, never a window; must precede pyplot

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from srwnn.numeric.files import refuse_overwrite  # noqa: E402
from srwnn.numeric.plots.save import save_png  # noqa: E402


def certificate_figure(cert: Mapping[str, object]) -> Figure:
    """The figure of one ``srwnn certify`` result (``SampledCertificate.to_dict()`` with the
    falsification's trajectories, as :func:`srwnn.verification.certificates.certify.certify`
    returns them)."""
    fal = cert.get("falsification") or {}
    fig, ax = plt.subplots(figsize=(9, 4), constrained_layout=True)
    t = np.asarray(fal.get("worst_run_t") or [], dtype=float)
    if t.size and fal.get("monte_carlo_envelope"):
        env = np.degrees(np.asarray(fal["monte_carlo_envelope"], dtype=float))
        ax.fill_between(t[: env.size], -env, env, color="0.8",
                        label=f"Monte Carlo envelope ({fal.get('runs')} runs)")
    if t.size and fal.get("worst_run_E1"):
        ax.plot(t, np.degrees(np.asarray(fal["worst_run_E1"], dtype=float)), color="C3",
                lw=0.9, label="falsifier's worst trajectory")
    if cert.get("proved"):
        e1 = float(cert["E1_max_deg"])
        ax.axhline(e1, color="C0", lw=1.6, label=f"certified |E1| <= {e1:.3g} deg")
        ax.axhline(-e1, color="C0", lw=1.6)
    worst = cert.get("worst_observed_deg")
    if worst is not None:
        ax.axhline(worst, color="C3", ls="--", lw=0.8, label=f"worst observed {worst:.3g} deg")
        ax.axhline(-worst, color="C3", ls="--", lw=0.8)
    ref = cert.get("reference_bounds")
    ax.set(xlabel="t (s)", ylabel="E1 (deg)",
           title=f"sampled certificate ({cert.get('precision')}) over |psi_d|, |psi_d_dot|, "
                 f"|psi_d_ddot| <= {ref}" + ("" if cert.get("proved") else ": NOT proved"))
    ax.legend(fontsize=7, loc="upper right")
    return fig


def save_certificate_figure(cert: Mapping[str, object], path: str | Path, *,
                            overwrite: bool = False) -> Path:
    """Write :func:`certificate_figure` to ``path`` (PNG), atomically; refuse to overwrite."""
    refuse_overwrite(Path(path), overwrite)  # before drawing
    return save_png(certificate_figure(cert), path, overwrite=overwrite)
