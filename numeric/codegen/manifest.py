"""Read a C package's manifest back: strict JSON, every field's type, the spec it describes.

``srwnn codegen`` writes ``srwnn_manifest.json`` (:mod:`srwnn.numeric.codegen.package`);
``srwnn check-package`` reads it here before anything else. A manifest that is not one srwnn
could have written (not a regular file, too large, not strict JSON, a field missing or of the
wrong type) is bad input: ``ValueError`` naming the field and the value, one line on the
command line (exit 2), never a traceback. Whether a well-formed manifest tells the truth is
``check-package``'s business (:mod:`srwnn.verification.certificates.package`).
"""

from __future__ import annotations

import json
import math
import re
import stat
from collections.abc import Callable
from pathlib import Path

from srwnn.numeric.codegen.embedded import TARGETS
from srwnn.numeric.codegen.input_range import check_input_max
from srwnn.numeric.codegen.sources import (
    MANIFEST,
    SourceInfo,
    graph_sizes,
    summary_parts,
)
from srwnn.numeric.codegen.spec import GRAPH_ENCODING, PackageSpec, decode_graph
from srwnn.symbolic.params import ControllerParams

#: Largest manifest read (a manifest holds the compressed graphs: ~10 kB at N_w = 1).
MAX_MANIFEST_BYTES = 64 * 2**20
_HEX64 = re.compile(r"^[0-9a-f]{64}$")


def _refuse_constant(name: str) -> None:
    raise ValueError(f"non-strict JSON constant {name}")


def read_manifest(directory: str | Path) -> dict:
    """The manifest of the package in ``directory``, as a dict (not yet validated).

    Raises
    ------
    ValueError
        No manifest, not a regular file, larger than :data:`MAX_MANIFEST_BYTES`, not strict
        JSON (NaN and Infinity are refused) or not an object.
    """
    directory = Path(directory)
    path = directory / MANIFEST
    try:
        info = path.lstat()
    except FileNotFoundError:
        raise ValueError(f"{str(directory)!r} holds no {MANIFEST}: not an srwnn package"
                         ) from None
    if not stat.S_ISREG(info.st_mode):
        raise ValueError(f"{path}: the manifest is not a regular file")
    if info.st_size > MAX_MANIFEST_BYTES:
        raise ValueError(f"{path}: the manifest has {info.st_size} bytes, more than "
                         f"{MAX_MANIFEST_BYTES}")
    try:
        man = json.loads(path.read_bytes().decode("utf-8"), parse_constant=_refuse_constant)
    except (UnicodeError, ValueError, RecursionError) as exc:
        raise ValueError(f"{path}: unreadable manifest ({str(exc)[:120]})") from None
    if not isinstance(man, dict):
        raise ValueError(f"{path}: the manifest is not a JSON object")
    return man


def _is_int(v: object) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_number(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _str_list(v: object) -> bool:
    return isinstance(v, list) and all(isinstance(s, str) for s in v)


#: Every top-level field srwnn codegen writes: what its value must be.
FIELDS: dict[str, tuple[str, Callable[[object], bool]]] = {
    "generator": ("a string", lambda v: isinstance(v, str)),
    "casadi": ("a string", lambda v: isinstance(v, str)),
    "files": ("a list of file names", _str_list),
    "source_sha256": ("a sha256 hex digest", lambda v: isinstance(v, str)
                      and bool(_HEX64.match(v))),
    "seed": ("an integer >= 0", lambda v: _is_int(v) and v >= 0),
    "precision": ("'double' or 'single'", lambda v: v in ("double", "single")),
    "target": (f"null or one of {TARGETS}", lambda v: v is None or v in TARGETS),
    "input_max": ("a finite number > 0", lambda v: _is_number(v) and v > 0),
    "sizes": ("an object of integers", lambda v: isinstance(v, dict)
              and all(_is_int(x) for x in v.values())),
    "sample_graph": ("a string", lambda v: isinstance(v, str)),
    "params": ("an object", lambda v: isinstance(v, dict)),
    "scenario": ("an object", lambda v: isinstance(v, dict)),
    "design": ("an object {fingerprint: a sha256 hex digest, name: a string}",
               lambda v: isinstance(v, dict) and set(v) == {"fingerprint", "name"}
               and isinstance(v["fingerprint"], str) and bool(_HEX64.match(v["fingerprint"]))
               and isinstance(v["name"], str)),
    "design_summary": ("an object", lambda v: isinstance(v, dict)),
    "design_serialized": ("a string", lambda v: isinstance(v, str)),
    "n_steps": ("an integer >= 1", lambda v: _is_int(v) and v >= 1),
    "z0": ("a list of finite numbers", lambda v: isinstance(v, list)
           and all(_is_number(x) for x in v)),
    "graphs": (f"an object {{encoding: {GRAPH_ENCODING!r}, step, sample}}",
               lambda v: isinstance(v, dict) and set(v) == {"encoding", "step", "sample"}
               and v["encoding"] == GRAPH_ENCODING),
    "graph_sha256": ("a sha256 hex digest", lambda v: isinstance(v, str)
                     and bool(_HEX64.match(v))),
    "target_figures": ("null or an object", lambda v: v is None or isinstance(v, dict)),
    "certificate": ("null or an object", lambda v: v is None or isinstance(v, dict)),
    "sha256": ("an object of sha256 hex digests", lambda v: isinstance(v, dict) and all(
        isinstance(x, str) and bool(_HEX64.match(x)) for x in v.values())),
}


def _short(value: object) -> str:
    text = json.dumps(value)
    return text if len(text) <= 60 else text[:57] + "..."


def validate_manifest(man: dict) -> None:
    """Refuse a manifest whose fields are missing or of the wrong type.

    Unknown fields are not refused here: ``check-package`` reports each as a failure (a field
    nothing recomputes is a field nothing vouches for).

    Raises
    ------
    ValueError
        ``manifest field 'seed' must be an integer >= 0, got null`` and the like.
    """
    for name, (what, ok) in FIELDS.items():
        if name not in man:
            raise ValueError(f"manifest field {name!r} is missing (not a manifest of this "
                             "srwnn's codegen; regenerate the package)")
        if not ok(man[name]):
            raise ValueError(f"manifest field {name!r} must be {what}, got {_short(man[name])}")
    if man["target_figures"] is not None:
        _validate_figures(man["target_figures"])
    for name in ("T", "delta_max"):
        value = man["params"].get(name)
        if not (_is_number(value) or (name == "delta_max" and value == "inf")):
            raise ValueError(f"manifest field 'params.{name}' must be a number, got "
                             f"{_short(value)}")
    params_from_manifest(man)


def params_from_manifest(man: dict) -> ControllerParams:
    """The manifest's ``params``.

    Raises
    ------
    ValueError
        Naming the field, if they are not valid ControllerParams.
    """
    raw = dict(man["params"])
    if raw.get("delta_max") == "inf":
        raw["delta_max"] = math.inf
    try:
        return ControllerParams(**raw)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"manifest field 'params': {exc}") from None


#: What the README renders of the target figures: their parts and each part's integers.
_FIGURE_PARTS = {"step": ("text", "data", "bss", "stack"),
                 "object": ("text", "data", "bss", "stack_max_frame")}


def _validate_figures(fig: dict) -> None:
    flops = fig.get("flops_per_step")
    if not (isinstance(flops, dict) and all(_is_int(v) for v in flops.values())):
        raise ValueError("manifest field 'target_figures.flops_per_step' must be an object of "
                         f"integers, got {_short(flops)}")
    measured = [part for part in _FIGURE_PARTS if part in fig]
    if measured and len(measured) != len(_FIGURE_PARTS):
        raise ValueError(f"manifest field 'target_figures' has {measured} but not all of "
                         f"{list(_FIGURE_PARTS)}")
    for part in measured:
        keys = _FIGURE_PARTS[part]
        if not (isinstance(fig[part], dict) and all(_is_int(fig[part].get(k)) for k in keys)):
            raise ValueError(f"manifest field 'target_figures.{part}' must hold the integers "
                             f"{keys}, got {_short(fig[part])}")


def spec_from_manifest(man: dict) -> PackageSpec:
    """The :class:`~srwnn.numeric.codegen.spec.PackageSpec` a validated manifest describes.

    The step and the sample come from their serialized text, so no design is rebuilt.

    Raises
    ------
    ValueError
        A graph that CasADi cannot read, or one without the step's or the sample's signature.
    """
    step = decode_graph(man["graphs"]["step"], "graphs.step")
    sample = decode_graph(man["graphs"]["sample"], "graphs.sample")
    try:
        sizes = graph_sizes(step, sample)
    except ValueError as exc:
        raise ValueError(f"manifest field 'graphs': {exc}") from None
    if len(man["z0"]) != sizes["N_Z"]:
        raise ValueError(f"manifest field 'z0' must have {sizes['N_Z']} entries (the sample's "
                         f"state), got {len(man['z0'])}")
    summary = man["design_summary"]
    n_w = summary.get("n_wavelets")
    if not _is_int(n_w) or n_w < 0:
        raise ValueError(f"manifest field 'design_summary.n_wavelets' must be an integer >= 0, "
                         f"got {_short(n_w)}")
    info = SourceInfo(n_wavelets=n_w, params=man["params"], scenario=man["scenario"],
                      design=summary_parts(summary))
    return PackageSpec(step=step, sample=sample, info=info, precision=man["precision"],
                       target=man["target"], seed=man["seed"],
                       z0=tuple(float(v) for v in man["z0"]), n_steps=man["n_steps"],
                       input_max=check_input_max(man["input_max"], man["precision"]))
