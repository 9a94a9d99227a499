"""The design file ``srwnn tune`` writes: TOML that ``--design FILE`` loads back.

The file names every part of the design in the tables the front door's loader reads
(``srwnn/design_file.py``)::

    # header comment lines
    name = "tuned"                  # the design's label
    disturbance = false             # only for a design without a disturbance

    [params]                        # every ControllerParams field
    k1 = 0.62
    ...
    delta_max = 0.5                 # inf for no rudder limit

    [approximator]                  # the SRWNN: N_w and its gradient mode
    wavelets = 1
    gradient = "truncated"

    [plant]                         # a plant of the library (PLANTS)
    name = "remus-yaw"
    split = "linear"                # remus-yaw only

    [modification]                  # a modification of the registry, with its settings
    name = "sigma"
    sigma1 = 0.1
    sigma2 = 5.0

    [law]                           # a law structure of the registry, with its settings
    name = "command-filtered"       # (only when it is not eq. 24)

    [tune]                          # what the search recorded; the loader ignores it
    ...
    [tune.design]                   # the written design's identity (fingerprint, name)

A design the tables cannot name (a user's network, plant, disturbance or Lyapunov
candidate, or a library plant built with other options) is refused with a ``ValueError``
naming the part: written anyway, the file would load as another design. The standard library
reads TOML (``tomllib``) but does not write it; the file is flat (scalars, strings, lists of
scalars and sub-tables), so a small writer does, and a test reads every file back.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import casadi as ca

from srwnn.numeric.files import atomic_write_text
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.lyapunov import v3
from srwnn.symbolic.laws.modifications import MODIFICATIONS
from srwnn.symbolic.laws.structures import DEFAULT_LAW, LAWS
from srwnn.symbolic.networks.approximator import Approximator, srwnn_approximator
from srwnn.symbolic.networks.inputs import INPUT_MAPS, srwnn_on
from srwnn.symbolic.plants.disturbance import PAPER_DISTURBANCE
from srwnn.symbolic.plants.library import PLANTS, get_plant
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.nominal import identified_nominal, with_nominal
from srwnn.symbolic.plants.remus6dof import remus_6dof_plant
from srwnn.symbolic.plants.remus_yaw import remus_yaw_plant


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


def toml_table(name: str, table: dict[str, object]) -> list[str]:
    """The lines of ``[name]``; nested dicts become ``[name.key]`` sub-tables, ``None`` a
    comment (TOML has no null)."""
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
        lines += ["", *toml_table(f"{name}.{key}", value)]
    return lines


def _same_functions(a: object, b: object, names: tuple[str, ...]) -> bool:
    return all(getattr(a, n).serialize() == getattr(b, n).serialize() for n in names)


def same_plant(a: PlantModel, b: PlantModel) -> bool:
    """Whether two plants are the same model: description, graphs and where d enters."""
    return a is b or (a.describe() == b.describe() and a.heading_index == b.heading_index
                      and a.disturbance_input == b.disturbance_input
                      and _same_functions(a, b, ("rhs", "heading", "nominal_F",
                                                 "nominal_B")))


def same_network(a: Approximator, b: Approximator) -> bool:
    """Whether two approximators are the same network: description, graph, positive set."""
    return a is b or (a.describe() == b.describe() and a.positive == b.positive
                      and a.function.serialize() == b.function.serialize()
                      and _same_inputs(a, b))


def _same_inputs(a: Approximator, b: Approximator) -> bool:
    if a.measures != b.measures:
        return False
    h, ref = ca.SX.sym("heading", 2 + len(a.measures)), ca.SX.sym("ref", 3)
    fa = ca.Function("inputs", [h, ref], [ca.SX(a.inputs(h, ref))])
    fb = ca.Function("inputs", [h, ref], [ca.SX(b.inputs(h, ref))])
    return fa.serialize() == fb.serialize()


def plant_table(plant: PlantModel) -> dict[str, object]:
    """``[plant]`` of a library plant: its ``name`` in PLANTS (and ``split`` for remus-yaw).

    Raises
    ------
    ValueError
        If no library plant, with the options the table can state, is this plant.
    """
    model = identified_nominal(plant)
    names = sorted(PLANTS, key=lambda n: n != plant.kind)  # the plant's own kind first
    for name in names:
        candidate = get_plant(name)
        table: dict[str, object] = {"name": name}
        if candidate.kind == "remus-yaw" and plant.kind == "remus-yaw":
            split = str(plant.options.get("split"))
            candidate = remus_yaw_plant(split)
            table["split"] = split
        if candidate.kind == "remus-6dof" and "rudder_rate" in plant.options:
            rate = float(plant.options["rudder_rate"])
            candidate = remus_6dof_plant(rudder_rate=rate)
            table["actuator_rate"] = rate
        if model is not None:  # the [nominal] table states the rest
            candidate = with_nominal(candidate, model)
        if same_plant(plant, candidate):
            return table
    raise ValueError(f"design file: the plant {plant.name!r} (kind {plant.kind!r}) is not a "
                     f"library plant ({', '.join(PLANTS)}) with the options a [plant] table "
                     "states (name, and split for remus-yaw); it cannot be written")


def approximator_table(net: Approximator, design: Design | None = None) -> dict[str, object]:
    """``[approximator]`` of the SRWNN: ``wavelets`` (N_w), ``gradient`` and, for another
    input map than the paper's, ``inputs`` (built with ``design``'s params and plant).

    Raises
    ------
    ValueError
        If the network is not the SRWNN of :func:`srwnn_approximator` (a user's network
        has no table).
    """
    if net.family == "srwnn":  # the table names the SRWNN's options: it applies to it only
        table: dict[str, object] = {"wavelets": int(net.options["n_wavelets"]),
                                    "gradient": net.gradient}
        start = str(net.options.get("start", "paper"))
        if start != "paper":
            table["start"] = start
        if same_network(net, srwnn_approximator(table["wavelets"], net.gradient,
                                                start=start)):
            return table
        name = getattr(net.inputs, "__name__", None)
        if design is not None and name in INPUT_MAPS:
            built = srwnn_on(name, design.params, design.plant, table["wavelets"],
                             start).replace(gradient=net.gradient)
            if same_network(net, built):
                return {**table, "inputs": name}
    raise ValueError(f"design file: the network {net.name!r} (family {net.family!r}) is not "
                     "the SRWNN an [approximator] table states (wavelets, gradient); it "
                     "cannot be written")


def design_tables(design: Design) -> tuple[dict[str, object], dict[str, dict[str, object]]]:
    """The top-level keys and the tables that name ``design`` (module docstring).

    Raises
    ------
    ValueError
        Naming the part the tables cannot state.
    """
    design = require_design(design)
    top: dict[str, object] = {"name": design.name}
    if design.disturbance is None:
        top["disturbance"] = False
    elif design.disturbance is not PAPER_DISTURBANCE:
        raise ValueError(f"design file: the disturbance {design.disturbance!r} is not the "
                         "paper's r sin(5 t) nor none; it cannot be written")
    if design.lyapunov is not v3:
        raise ValueError(f"design file: the Lyapunov candidate {design.lyapunov!r} is not V3 "
                         "of eq. (27); it cannot be written")
    mod = design.modification
    if MODIFICATIONS.get(mod.name) is not type(mod):
        raise ValueError(f"design file: the modification {mod.name!r} "
                         f"({type(mod).__name__}) is not in the registry; it cannot be written")
    tables = {
        "params": design.params.to_dict() | {"delta_max": design.params.delta_max},
        "approximator": approximator_table(design.approximator, design),
        "plant": plant_table(design.plant),
        "modification": {"name": mod.name, **mod.settings()},
    }
    model = identified_nominal(design.plant)
    if model is not None:
        tables["nominal"] = model.describe()
    law = design.law
    if LAWS.get(law.name) is not type(law):
        raise ValueError(f"design file: the law {law.name!r} ({type(law).__name__}) is not in "
                         "the registry; it cannot be written")
    if law.name != DEFAULT_LAW:
        tables["law"] = {"name": law.name, **law.settings()}
    return top, tables


def design_toml(design: Design, tune: dict[str, object], *, header: str = "",
                record: str = "tune") -> str:
    """The design file's text.

    Parameters
    ----------
    design : Design
        Written part by part (module docstring).
    record : str
        The name of the record's table (``tune``; ``identify`` for ``srwnn identify``).
    tune : dict
        The ``[tune]`` table; nested dicts become ``[tune.NAME]`` sub-tables. Its
        ``design`` entry is set to the design's identity.
    header : str
        Comment lines at the top.

    Raises
    ------
    ValueError
        Naming a part of the design the file cannot state.
    """
    top, tables = design_tables(design)
    lines = [f"# {line}" for line in header.splitlines()]
    lines += [f"{key} = {toml_value(value)}" for key, value in top.items()]
    for name, table in tables.items():
        lines += ["", *toml_table(name, table)]
    lines += ["", *toml_table(record, {**tune, "design": design.identity()})]
    return "\n".join(lines) + "\n"


def write_design(path: str | Path, design: Design, tune: dict[str, object], *,
                 header: str = "", overwrite: bool = False, record: str = "tune") -> Path:
    """Write the design file atomically (an existing file is refused unless ``overwrite``).

    Raises
    ------
    ValueError
        Naming a part of the design the file cannot state (nothing is written).
    FileExistsError
        ``path`` exists and ``overwrite`` is false.
    """
    return atomic_write_text(path, design_toml(design, tune, header=header, record=record),
                             overwrite=overwrite, hint="--force")
