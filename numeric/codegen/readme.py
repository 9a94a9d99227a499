"""The measured and verified sections of the C package's README (target figures, certificate)."""

from __future__ import annotations

import json

#: How the README writes an output without a finite rounding bound (the manifest's null).
NO_BOUND = "none"


def _fmt(value: float | None) -> str:
    return NO_BOUND if value is None else f"{value:.3g}"


def readme_sections(extra: dict[str, object]) -> str:
    """Markdown for the target's size/stack/flops and the design's certificate, if any."""
    parts = []
    fig = extra.get("target_figures")
    if isinstance(fig, dict):
        flops = fig.get("flops_per_step", {})
        lines = ["", "## Cortex-M4F build (`make cortex-m4`, `make size`, `make qemu`)", "",
                 f"Flags: `{fig.get('flags', '')}`; toolchain: {fig.get('toolchain', 'n/a')}.",
                 "`make qemu` runs `target_main.elf` on QEMU's MPS2 AN386 (Cortex-M4F) and "
                 "prints the step, a short rollout and the NaN-input checks as exact bits; "
                 "`make target_main_host` prints the same on the host.", ""]
        if "step" in fig:
            st, ob = fig["step"], fig["object"]
            lines += ["| | .text (+.rodata) | .data | .bss | stack |", "|---|---|---|---|---|",
                      f"| step (`srwnn_step` and its call tree, libm excluded) | {st['text']} "
                      f"| {st['data']} | {st['bss']} | {st['stack']} (worst case, "
                      "`-fstack-usage`, libm frame excluded) |",
                      f"| whole controller object | {ob['text']} | {ob['data']} | {ob['bss']} "
                      f"| largest frame {ob['stack_max_frame']} |", ""]
        else:
            lines += [f"Size and stack not measured: {fig.get('not_measured')}.", ""]
        lines += ["Floating-point operations per step (counted from the CasADi SX graph): "
                  f"{flops.get('total', 0)} (" + ", ".join(
                      f"{k} {v}" for k, v in flops.items() if k != "total") + ")."]
        parts.append("\n".join(lines))
    cert = extra.get("certificate")
    if isinstance(cert, dict):
        lines = ["", "## Certificate (verified by srwnn; `srwnn check-package DIR` re-checks)",
                 ""]
        rb = cert.get("rounding")
        if isinstance(rb, dict) and "not_derived" in rb:
            lines += [f"Rounding error: no rigorous bound for this design ({rb['not_derived']}); "
                      "the error measured against CasADi's double VM on "
                      f"{cert.get('measured_n', 0)} points of the operating box, per output: "
                      + ", ".join(f"{k} {_fmt(max(v, default=0))}"
                                  for k, v in cert.get("measured_error", {}).items()) + ".", ""]
        elif isinstance(rb, dict):
            lines += [f"Rounding error of the {rb['precision']} step over the operating box "
                      f"`{json.dumps(rb['box'])}` (rigorous bound: {rb['method']}; unit "
                      f"roundoff {rb['unit_roundoff']:.3g}, libm within {rb['ulp_libm']} ulp) "
                      "and the error measured against CasADi's double VM on "
                      f"{cert.get('measured_n', 0)} points of the box:", "",
                      "| output | bound | measured |", "|---|---|---|"]
            meas = cert.get("measured_error", {})
            for k, v in rb["max_per_output"].items():
                lines.append(f"| {k} | {_fmt(v)} | {_fmt(max(meas.get(k, [0.0]), default=0))} |")
            unbounded = [k for k, v in rb["max_per_output"].items() if v is None]
            if unbounded:  # e.g. the integral law's conditional integration: a comparison
                lines += ["", f"No finite bound for {', '.join(unbounded)}: an entry depends "
                          "on a value the analysis cannot bound over the box (a comparison "
                          "the rounding can flip, as in conditional integration, or a "
                          "divisor whose range reaches 0); only its measured error is "
                          "given."]
            lines.append("")
        verdict = cert.get("theorem1")
        if isinstance(verdict, dict):
            lines.append(f"Theorem 1 verdict (every proof behind it passed: "
                         f"{verdict.get('proved')}): {verdict.get('applies')}")
            lines.append("")
        checks = cert.get("checks")
        if isinstance(checks, list):
            n_ok = sum(1 for c in checks if c.get("passed"))
            skipped = cert.get("checks_skipped") or []
            lines.append(f"Checks (`run_checks(design, quick=True)`): {n_ok} of {len(checks)} "
                         f"passed, {len(skipped)} did not apply; the list and the reasons are "
                         "in srwnn_manifest.json.")
        ub = cert.get("ultimate_bound")
        if isinstance(ub, dict):
            lines.append(f"Robust modification ({ub.get('modification')}): "
                         + (f"ultimate bound V3_dot <= -c V3 + b proved, c = {ub.get('c')}, "
                            f"b = {ub.get('b')}, E1_max = {ub.get('E1_max')}"
                            if ub.get("proved") else f"no bound proved: {ub.get('text')}")
                         + " (`srwnn derive --modification ...`).")
        lines.append(f"Graph hash (sha256 of the serialized step and sample): "
                     f"`{cert.get('graph_sha256', '')}`.")
        parts.append("\n".join(lines))
    return "\n".join(parts) + ("\n" if parts else "")
