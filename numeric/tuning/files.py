"""The design file ``srwnn tune`` writes: TOML with ``[params]`` and ``[tune]`` tables.

``[params]`` holds every :class:`ControllerParams` field (what ``--design FILE`` reads);
``[tune]`` records the search: plant, manoeuvres, seed, budget, bounds, objective, costs and
the verification verdict. The standard library reads TOML (``tomllib``) but does not write
it; the file is flat (scalars, strings, lists of scalars and sub-tables), so a small writer
does, and a test reads every file back with ``tomllib``.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

from srwnn.numeric.files import atomic_write_text
from srwnn.symbolic.params import ControllerParams


def toml_value(value: object) -> str:
    """One TOML value: bool, int, float (``inf``/``nan`` as TOML spells them), str, list.

    Raises
    ------
    ValueError
        For ``None`` (TOML has no null) or another type.
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)  # shortest repr: reads back bit for bit
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a valid TOML basic string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if hasattr(value, "item"):  # NumPy scalar
        return toml_value(value.item())
    raise ValueError(f"cannot write {value!r} ({type(value).__name__}) as a TOML value")


def _table(name: str, table: dict[str, object]) -> list[str]:
    lines = [f"[{name}]"]
    subs = []
    for key, value in table.items():
        if value is None:
            lines.append(f"# {key}: none")
        elif isinstance(value, dict):
            subs.append((key, value))
        else:
            lines.append(f"{key} = {toml_value(value)}")
    for key, value in subs:
        lines += ["", *_table(f"{name}.{key}", value)]
    return lines


def design_toml(params: ControllerParams, tune: dict[str, object], *,
                header: str = "") -> str:
    """The design file's text.

    Parameters
    ----------
    params : ControllerParams
        Written field by field as ``[params]``.
    tune : dict
        The ``[tune]`` table; nested dicts become ``[tune.NAME]`` sub-tables.
    header : str
        Comment lines at the top.
    """
    fields = {f.name: getattr(params, f.name) for f in dataclasses.fields(params)}
    lines = [f"# {line}" for line in header.splitlines()]
    lines += [*_table("params", fields), "", *_table("tune", tune)]
    return "\n".join(lines) + "\n"


def write_design(path: str | Path, params: ControllerParams, tune: dict[str, object], *,
                 header: str = "", overwrite: bool = False) -> Path:
    """Write the design file atomically (an existing file is refused unless ``overwrite``)."""
    return atomic_write_text(path, design_toml(params, tune, header=header),
                             overwrite=overwrite, hint="--force")


def read_params(path: str | Path) -> ControllerParams:
    """The validated ``[params]`` of a design file (``delta_max = inf`` allowed)."""
    import tomllib

    with open(path, "rb") as fh:
        data = tomllib.load(fh)
    if "params" not in data:
        raise ValueError(f"{path}: no [params] table")
    return ControllerParams(**data["params"])
