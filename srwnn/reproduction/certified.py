"""The "certified set" section of ``srwnn reproduce`` (issue 16, item 5).

:func:`certified_section` proves the sampled certificate of the design over a reference class,
runs its falsifier (Monte Carlo plus CMA-ES on the compiled loop), writes the figure of the
certified band beside the Monte Carlo envelope and the falsifier's worst trajectory
(:mod:`srwnn.numeric.plots.certificate`) and returns the section's Markdown and its figures as
strict-JSON data. ``srwnn/commands/reproduce.py`` calls it once and appends the Markdown to
the report and the data to ``summary.json`` (key ``"certified_set"``).
"""

from __future__ import annotations

from pathlib import Path

from srwnn.numeric.plots.certificate import save_certificate_figure
from srwnn.verification.certificates.certify import certify

FIGURE_NAME = "certified_set.png"


def _num(v: object, fmt: str = ".3g") -> str:
    return "-" if v is None else format(v, fmt)


def certified_section(design: object, out_dir: str | Path, *,
                      reference_bounds: str = "0.2,0.05,0.02", precision: str = "double",
                      quick: bool = False, overwrite: bool = False
                      ) -> tuple[str, dict[str, object]]:
    """Markdown and data of the certified set of ``design`` (module docstring)."""
    cert = certify(design, reference_bounds, precision=precision, quick=quick)
    out = cert.to_dict()
    fig = save_certificate_figure(out, Path(out_dir) / FIGURE_NAME, overwrite=overwrite)
    fal = out.get("falsification") or {}
    data = {k: v for k, v in out.items() if k != "falsification"}
    data["falsification"] = {k: v for k, v in fal.items()
                             if k not in ("worst_run_E1", "worst_run_t",
                                          "monte_carlo_envelope")}
    data["figure"] = fig.name
    md = [
        "\n## Certified set of the sampled loop (srwnn certify)\n",
        f"Claim: {cert.claim()}.\n",
        "| E1_max (deg) | E2_max (deg/s) | worst observed (deg) | tightness | runs | "
        "seconds |", "|---|---|---|---|---|---|",
        f"| {_num(out['E1_max_deg'], '.4g')} | {_num(out['E2_max_deg_s'], '.4g')} | "
        f"{_num(out['worst_observed_deg'], '.4g')} | {_num(out['tightness'])} | "
        f"{fal.get('runs', '-')} | {out['seconds']:.1f} |",
        f"\nMethod: {out['method']}.\n", f"![certified set]({fig.name})\n"]
    return "\n".join(md), data
