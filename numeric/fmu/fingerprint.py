"""The design's fingerprint as the FMU records it: one helper, swapped when the API lands.

Issue 15 gives ``Design.fingerprint()`` (sha256 of the description and the CasADi graphs).
Until a design has it, :func:`design_fingerprint` computes a stand-in from what exists
today, and says so: the metadata records which of the two it is.
"""

from __future__ import annotations

import hashlib
import json

from srwnn.numeric.codegen.package import graph_hash
from srwnn.symbolic.design import Design
from srwnn.symbolic.scenarios.catalog import Scenario

#: How the fingerprint was computed (recorded beside it).
NATIVE = "Design.fingerprint()"
PLACEHOLDER = ("placeholder until Design.fingerprint() lands: sha256 of design.describe() "
               "and of the serialized CasADi step and sample graphs")


def design_fingerprint(design: Design, scenario: Scenario | None = None) -> tuple[str, str]:
    """``(fingerprint, how)`` of ``design``: its own ``fingerprint()`` where it has one.

    Parameters
    ----------
    design : Design
    scenario : Scenario, optional
        The closed loop of the sample graph the placeholder hashes (paper scenario default).

    Returns
    -------
    (str, str)
        The hex digest and :data:`NATIVE` or :data:`PLACEHOLDER`.
    """
    native = getattr(design, "fingerprint", None)
    if callable(native):
        return str(native()), NATIVE
    h = hashlib.sha256()
    h.update(json.dumps(design.describe(), sort_keys=True, default=str).encode())
    h.update(b"\0")
    h.update(graph_hash(design, scenario).encode())
    return h.hexdigest(), PLACEHOLDER
