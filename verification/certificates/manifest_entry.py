"""The sampled certificate in the C package's manifest, and its re-check (issue 16, item 5).

``srwnn codegen --certify P0,P1,P2`` records :func:`sampled_entry` under
``certificate["sampled"]``; ``srwnn check-package`` calls :func:`check_sampled_entry`, which
proves the certificate again from the rebuilt design and compares every recorded figure. The
proof is deterministic (same code, same numbers), so any edited figure, reference class or
precision fails.
"""

from __future__ import annotations

from srwnn.symbolic.design import Design
from srwnn.verification.certificates.sampled import certify
from srwnn.verification.certificates.sampled_claim import METHOD, ReferenceClass

#: The manifest fields of the entry that the re-check recomputes.
RECOMPUTED = ("reference_bounds", "precision", "proved", "E1_max_deg", "E2_max_deg_s",
              "weights_max", "weight_set", "delta_rounding_bound", "claim", "method",
              "settling_time_s", "quick")


def sampled_entry(design: Design, reference_bounds: object, precision: str,
                  quick: bool = False) -> dict[str, object]:
    """What the manifest records of the sampled certificate (strict JSON); ``quick``: the
    coarse grid (recorded, so the re-check proves on the same grid)."""
    cert = certify(design, ReferenceClass.parse(reference_bounds), precision=precision,
                   quick=bool(quick))
    out = cert.to_dict()
    out["quick"] = bool(quick)
    return {k: out[k] for k in RECOMPUTED}


def check_sampled_entry(design: Design, certificate: dict, passed: list[str],
                        failures: list[str]) -> None:
    """Re-prove the recorded sampled certificate; append one line to ``passed`` or
    ``failures`` (nothing when the manifest has no ``sampled`` entry)."""
    entry = certificate.get("sampled") if isinstance(certificate, dict) else None
    if entry is None:
        return
    if not isinstance(entry, dict) or entry.get("method") != METHOD:
        failures.append("the sampled certificate entry is malformed or of another method")
        return
    try:
        fresh = sampled_entry(design, entry.get("reference_bounds"), entry.get("precision"),
                              entry.get("quick") is True)
    except ValueError as exc:
        failures.append(f"the sampled certificate entry cannot be re-proved: {exc}")
        return
    bad = [k for k in RECOMPUTED if entry.get(k) != fresh[k]]
    if bad:
        failures.append(f"sampled certificate differs from the re-proof in {', '.join(bad)}")
    elif not fresh["proved"]:
        failures.append(f"sampled certificate re-checked but NOT proved: {fresh['claim']}")
    else:
        passed.append(f"sampled certificate re-proved: |E1| <= {fresh['E1_max_deg']:.4g} deg "
                      f"over {fresh['reference_bounds']} ({fresh['precision']})")
