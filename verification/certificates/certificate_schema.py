"""The shape of the certificate a C package's manifest carries (``check-package`` reads it).

:func:`validate_certificate` refuses a certificate whose fields are missing or of the wrong
type before anything is computed from it: bad input, a ``ValueError`` naming the field (one
line and exit 2 on the command line), not a traceback. Whether its values are true is the
recomputation's business (:mod:`srwnn.verification.certificates.package`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable

#: Largest ``measured_n`` re-measured (a manifest must not make check-package run for ever).
MAX_MEASURED_N = 200_000


def _number(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _lists_of_numbers(v: object) -> bool:
    return isinstance(v, dict) and all(
        isinstance(x, list) and all(_number(y) for y in x) for x in v.values())


def _numbers(v: object) -> bool:
    return isinstance(v, dict) and all(_number(x) for x in v.values())


def _bounds(v: object) -> bool:
    # a rounding bound's entry is null where no finite bound exists (RoundingBound.to_dict)
    return isinstance(v, dict) and all(x is None or _number(x) for x in v.values())


def _lists_of_bounds(v: object) -> bool:
    return isinstance(v, dict) and all(
        isinstance(x, list) and all(y is None or _number(y) for y in x) for x in v.values())


#: Every field :func:`~srwnn.verification.certificates.package.certificate` writes.
CERTIFICATE_KEYS: dict[str, tuple[str, Callable[[object], bool]]] = {
    "design": ("an object", lambda v: isinstance(v, dict)),
    "graph_sha256": ("a string", lambda v: isinstance(v, str)),
    "precision": ("'double' or 'single'", lambda v: v in ("double", "single")),
    "rounding": ("an object", lambda v: isinstance(v, dict)),
    "measured_error": ("an object of lists of numbers", _lists_of_numbers),
    "measured_n": (f"an integer in [1, {MAX_MEASURED_N}]",
                   lambda v: isinstance(v, int) and not isinstance(v, bool)
                   and 1 <= v <= MAX_MEASURED_N),
    "bound_holds": ("true, false or null (no bound)", lambda v: v is None or isinstance(v, bool)),
    "checks": ("null or a list of objects", lambda v: v is None or (
        isinstance(v, list) and all(isinstance(c, dict) and isinstance(c.get("name"), str)
                                    for c in v))),
    "checks_skipped": ("null or a list of [check, reason] string pairs", lambda v: v is None or (
        isinstance(v, list) and all(isinstance(c, list) and len(c) == 2
                                    and all(isinstance(x, str) for x in c) for c in v))),
    "theorem1": ("an object", lambda v: isinstance(v, dict)),
    "ultimate_bound": ("null or an object", lambda v: v is None or isinstance(v, dict)),
}
#: Optional fields: present only when asked for (``sampled``: srwnn codegen --certify, the
#: sampled-loop certificate of manifest_entry.py).
OPTIONAL_CERTIFICATE_KEYS: dict[str, tuple[str, Callable[[object], bool]]] = {
    "sampled": ("an object", lambda v: isinstance(v, dict)),
}
#: The rounding bound's fields (``RoundingBound.to_dict``); the README renders them.
ROUNDING_KEYS: dict[str, tuple[str, Callable[[object], bool]]] = {
    "precision": ("'double' or 'single'", lambda v: v in ("double", "single")),
    "unit_roundoff": ("a number", _number),
    "ulp_libm": ("a number", _number),
    "method": ("a string", lambda v: isinstance(v, str)),
    "box": ("an object of numbers", _numbers),
    "outputs": ("an object of lists of numbers or null (no bound)", _lists_of_bounds),
    "max_per_output": ("an object of numbers or null (no bound)", _bounds),
    "flops": ("an object of numbers", _numbers),
}


def _short(value: object) -> str:
    text = json.dumps(value)
    return text if len(text) <= 60 else text[:57] + "..."


def validate_certificate(cert: dict) -> None:
    """Refuse a certificate with a field missing or of the wrong type.

    Raises
    ------
    ValueError
        ``manifest field 'certificate.rounding.outputs' is missing`` and the like.
    """
    rounding = cert.get("rounding")
    if isinstance(rounding, dict) and set(rounding) == {"not_derived"}:
        rounding_keys = {"not_derived": ("a string", lambda v: isinstance(v, str))}
    else:
        rounding_keys = ROUNDING_KEYS
    for prefix, obj, keys in (("certificate", cert, CERTIFICATE_KEYS),
                              ("certificate.rounding", rounding, rounding_keys)):
        if not isinstance(obj, dict):
            raise ValueError(f"manifest field {prefix!r} must be an object, got {_short(obj)}")
        optional = OPTIONAL_CERTIFICATE_KEYS if keys is CERTIFICATE_KEYS else {}
        for name, (what, ok) in {**keys, **optional}.items():
            if name not in obj:
                if name in optional:
                    continue
                raise ValueError(f"manifest field '{prefix}.{name}' is missing")
            if not ok(obj[name]):
                raise ValueError(f"manifest field '{prefix}.{name}' must be {what}, got "
                                 f"{_short(obj[name])}")
