"""A ``--design FILE``: one TOML format, read into a :class:`~srwnn.symbolic.design.Design`.

Every key is optional; a string names a Python object (``module:attribute``), a table a
part srwnn ships::

    name = "my design"               # a label for reports
    design = "mymod:my_design"       # a Design, or a function annotated ``-> Design``
    plant = "mymod:plant"            # a PlantModel (or a function ``-> PlantModel``) ...
    approximator = "mymod:net"       # an Approximator or a casadi.Function (or ``->``) ...
    disturbance = "mymod:d"          # a function (t, x) -> d; false for none
    lyapunov = "mymod:v"             # the Lyapunov candidate

    [params]                         # ControllerParams fields only
    k1 = 1.0                         # k1 k2 lambda1 lambda2 beta T delta_max
    delta_max = "25deg"              # rad, "NUMBERdeg" or "inf"

    [approximator]                   # ... or the SRWNN: N_w and its gradient mode
    wavelets = 2
    gradient = "truncated"           # or "recurrent"
    inputs = "v-r"                   # an input map (srwnn.symbolic.networks.inputs)
    start = "zero-output"            # the weights' start: "paper" or "zero-output"

    [plant]                          # ... or a plant of the library
    name = "remus-yaw"               # srwnn.symbolic.plants.library.PLANTS
    split = "exact"                  # remus-yaw only: linear, exact, zero
    actuator_rate = 0.5              # 6dof only: the rudder actuator's rate limit, rad/s

    [nominal]                        # what the controller is told: Nomoto's model
    model = "nomoto"                 # T r_dot + r + n2 r|r| + n3 r^3 = K delta + bias
    K = 4.74                         # written by `srwnn identify`
    T = 2.70

    [law]                            # a law structure of the registry
    name = "command-filtered"        # srwnn.symbolic.laws.structures.LAWS
    filter_omega = 5.0               # its settings ("inf" for a limit switched off)

    [modification]                   # a robust modification of the registry
    name = "sigma"                   # srwnn.symbolic.laws.modifications.MODIFICATIONS
    sigma1 = 0.2                     # its settings

    [tune]                           # what `srwnn tune` records; loaders ignore it

The parts apply in this order on the paper's design (or on ``design``'s): params, plant,
nominal, approximator, modification, law, disturbance, lyapunov, name. ``[approximator]``
sets the SRWNN's options, so it needs the SRWNN; ``split`` needs the remus-yaw plant.

**A design file is trusted code**: its modules are imported (with the file's folder on
``sys.path``) and run. Only what the keys document is accepted: an object of the key's type,
a bare casadi.Function for ``approximator``, or a Python function taking no arguments whose
return annotation names the type (it is then called); ``disturbance`` and ``lyapunov`` must
be Python functions or callable objects. Anything else (a builtin, a class, a function of
another return type) is refused without being called.

Errors: a file that is not a regular file, larger than :data:`MAX_DESIGN_FILE_BYTES`,
unreadable or malformed, an unknown key, a missing module or attribute, an object of the
wrong type or a value out of range raise ``ValueError`` naming the key (the CLI: one line,
exit 2). User code that fails (an exception or ``SystemExit`` while importing, calling or
building the design's graphs) raises :class:`UserCodeError` naming the attribute (exit 1).
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import importlib
import inspect
import os
import stat
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import casadi as ca

from srwnn.design_parts import (
    rudder_limit,
    with_actuator_rate,
    with_law,
    with_modification,
    with_network,
    with_params,
    with_plant,
)
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.errors import SrwnnError
from srwnn.symbolic.networks.approximator import Approximator
from srwnn.symbolic.params import FIELDS
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.nominal import nomoto_from_table, with_nominal

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

#: Largest design file read (bytes): a design file is a few lines; ``/dev/zero`` is not one.
MAX_DESIGN_FILE_BYTES = 1 << 20

#: Keys whose string value names a Python object, and the tables of srwnn's own parts.
OBJECT_KEYS = ("design", "plant", "approximator", "disturbance", "lyapunov")
TABLE_KEYS = {"params": None, "approximator": ("wavelets", "gradient", "inputs", "start"),
              "plant": ("name", "split", "actuator_rate"), "modification": None,
              "law": None, "nominal": None, "identify": None, "tune": None}
KNOWN_KEYS = tuple(dict.fromkeys(("name", *OBJECT_KEYS, *TABLE_KEYS)))  # each once


class UserCodeError(SrwnnError):
    """Code named by a design file failed (raised, or exited) while srwnn ran it."""


# ---- the file ---------------------------------------------------------------------------

def read_design_file(path: str | Path) -> dict[str, object]:
    """The TOML of ``path``, checked: a regular file, at most the size cap, known keys.

    Raises
    ------
    ValueError
        Naming the file and what is wrong.
    """
    where = f"--design {path}"
    try:
        st = os.stat(path)
    except OSError as exc:
        raise ValueError(f"{where}: cannot read it ({exc.strerror or exc})") from None
    if not stat.S_ISREG(st.st_mode):
        raise ValueError(f"{where}: must be a regular file (a design file is a few lines of "
                         "TOML)")
    if st.st_size > MAX_DESIGN_FILE_BYTES:
        raise ValueError(f"{where}: {st.st_size} bytes; a design file may have at most "
                         f"{MAX_DESIGN_FILE_BYTES}")
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_DESIGN_FILE_BYTES + 1)
        if len(raw) > MAX_DESIGN_FILE_BYTES:
            raise ValueError(f"{where}: larger than {MAX_DESIGN_FILE_BYTES} bytes")
        data = tomllib.loads(raw.decode("utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{where}: cannot read it ({exc})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{where}: not valid TOML ({exc})") from None
    for key, value in data.items():
        if key not in KNOWN_KEYS:
            raise ValueError(f"{where}: unknown key {key!r} (known: "
                             f"{', '.join(sorted(KNOWN_KEYS))})")
        if key in TABLE_KEYS and key not in OBJECT_KEYS and not isinstance(value, dict):
            raise ValueError(f"{where}: key {key!r} must be a table ([{key}])")
        allowed = TABLE_KEYS.get(key)
        if isinstance(value, dict) and allowed is not None:
            for sub in value:
                if sub not in allowed:
                    raise ValueError(f"{where}: unknown key '{key}.{sub}' (known: "
                                     f"{', '.join(allowed)})")
    for sub in data.get("params", {}):
        if sub not in FIELDS:
            raise ValueError(f"{where}: unknown key 'params.{sub}' (ControllerParams "
                             f"fields: {', '.join(FIELDS)})")
    return data


@contextlib.contextmanager
def _on_path(folder: Path) -> Iterator[None]:
    sys.path.insert(0, str(folder))
    try:
        yield
    finally:
        with contextlib.suppress(ValueError):
            sys.path.remove(str(folder))


def _one_line(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".strip().splitlines()
    return text[0][:300] if text else type(exc).__name__


def load_object(ref: object, key: str, folder: Path) -> object:
    """Import ``module:attribute`` named by key ``key`` (``folder`` on ``sys.path``).

    Raises
    ------
    ValueError
        Not a ``module:attribute`` string, a module that is not there, a missing attribute.
    UserCodeError
        The module raised (or exited) while being imported.
    """
    if not isinstance(ref, str) or ref.count(":") != 1 or not all(ref.split(":")):
        raise ValueError(f"key {key!r} must be a 'module:attribute' string, got {ref!r}")
    mod_name, attr = ref.split(":")
    with _on_path(folder):
        try:
            module = importlib.import_module(mod_name)
        except ModuleNotFoundError as exc:
            if exc.name is not None and (mod_name == exc.name
                                           or mod_name.startswith(exc.name + ".")):
                raise ValueError(f"key {key!r}: no module named {exc.name!r}") from None
            raise UserCodeError(f"key {key!r}: importing {mod_name!r} failed "
                                f"({_one_line(exc)})") from None
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # user code: SystemExit included, reported in one line
            raise UserCodeError(f"key {key!r}: importing {mod_name!r} failed "
                                f"({_one_line(exc)})") from None
    obj = module
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise ValueError(f"key {key!r}: module {mod_name!r} has no attribute {attr!r}")
        obj = getattr(obj, part)
    return obj


def _returns(fn: object, cls: type) -> bool:
    """Whether ``fn`` is a Python function of no required argument annotated ``-> cls``."""
    if not inspect.isfunction(fn):
        return False
    sig = inspect.signature(fn)
    try:
        sig.bind()
    except TypeError:
        return False
    ann = sig.return_annotation
    if isinstance(ann, str):
        return ann.strip().rsplit(".", 1)[-1] == cls.__name__
    return isinstance(ann, type) and issubclass(ann, cls)


def instance_of(obj: object, cls: type, key: str, ref: str) -> object:
    """``obj`` if it is a ``cls``, or what a function annotated ``-> cls`` returns.

    Raises
    ------
    ValueError
        Anything else, never called.
    UserCodeError
        The function raised or exited.
    """
    if isinstance(obj, cls) or (cls is Approximator and isinstance(obj, ca.Function)):
        return obj
    if not _returns(obj, cls):
        raise ValueError(f"key {key!r} must name a {cls.__name__} or a function of no "
                         f"arguments annotated '-> {cls.__name__}', got "
                         f"{type(obj).__name__} {ref!r}")
    try:
        out = obj()
    except KeyboardInterrupt:
        raise
    except BaseException as exc:
        raise UserCodeError(f"key {key!r}: calling {ref} failed ({_one_line(exc)})") from None
    if not isinstance(out, cls):
        raise ValueError(f"key {key!r}: {ref} returned {type(out).__name__}, not a "
                         f"{cls.__name__}")
    return out


def callable_of(obj: object, key: str, ref: str) -> Callable[..., object]:
    """``obj`` if it is a Python function or a callable object (not a class or a builtin)."""
    ok = (inspect.isfunction(obj) or isinstance(obj, functools.partial)
          or (callable(obj) and not isinstance(obj, type) and not inspect.isbuiltin(obj)
              and not inspect.ismodule(obj) and not inspect.ismethoddescriptor(obj)))
    if not ok:
        raise ValueError(f"key {key!r} must name a Python function, got "
                         f"{type(obj).__name__} {ref!r}")
    return obj


def _number(value: object, where: str) -> float:
    """A TOML number, or the string ``"inf"`` (a limit switched off)."""
    if isinstance(value, str) and value.strip().lower() == "inf":
        return float("inf")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{where} must be a number or \"inf\", got {value!r}")
    return float(value)


def _file_parts(design: Design, data: dict[str, object], folder: Path) -> Design:
    """Apply the file's keys, in the documented order, to ``design``."""
    params = dict(data.get("params", {}))
    if isinstance(params.get("delta_max"), str):
        try:
            params["delta_max"] = rudder_limit(params["delta_max"])
        except argparse.ArgumentTypeError as exc:
            raise ValueError(f"key 'params.delta_max': {exc}") from None
    design = with_params(design, params, lambda k: f"key 'params.{k}'")
    changes: dict[str, object] = {}
    plant = data.get("plant")
    if isinstance(plant, dict):
        design = with_plant(design, plant.get("name"), plant.get("split"),
                            name_where="key 'plant.name'", split_where="key 'plant.split'")
        if "actuator_rate" in plant:
            design = with_actuator_rate(design, _number(plant["actuator_rate"],
                                                        "key 'plant.actuator_rate'"),
                                        "key 'plant.actuator_rate'")
    elif plant is not None:
        changes["plant"] = instance_of(load_object(plant, "plant", folder), PlantModel,
                                       "plant", plant)
    nominal = data.get("nominal")
    if nominal is not None:
        try:
            design = design.replace(plant=with_nominal(design.plant,
                                                       nomoto_from_table(nominal)))
        except ValueError as exc:
            raise ValueError(f"key 'nominal': {exc}") from None
    net = data.get("approximator")
    if isinstance(net, dict):
        design = with_network(design, net.get("wavelets"), net.get("gradient"),
                              wavelets_where="key 'approximator.wavelets'",
                              gradient_where="key 'approximator.gradient'",
                              inputs=net.get("inputs"),
                              inputs_where="key 'approximator.inputs'",
                              start=net.get("start"), start_where="key 'approximator.start'")
    elif net is not None:
        changes["approximator"] = instance_of(load_object(net, "approximator", folder),
                                              Approximator, "approximator", net)
    mod = data.get("modification")
    if mod is not None:
        settings = {k: v for k, v in mod.items() if k != "name"}
        design = with_modification(design, mod.get("name"), settings,
                                   name_where="key 'modification.name'",
                                   where=lambda k: f"key 'modification.{k}'")
    law = data.get("law")
    if law is not None:
        settings = {k: _number(v, f"key 'law.{k}'") for k, v in law.items() if k != "name"}
        design = with_law(design, law.get("name"), settings, name_where="key 'law.name'",
                          where=lambda k: f"key 'law.{k}'")
    if "disturbance" in data:
        ref = data["disturbance"]
        changes["disturbance"] = None if ref is False else callable_of(
            load_object(ref, "disturbance", folder), "disturbance", ref)
    if "lyapunov" in data:
        ref = data["lyapunov"]
        changes["lyapunov"] = callable_of(load_object(ref, "lyapunov", folder), "lyapunov",
                                          ref)
    if "name" in data:
        if not isinstance(data["name"], str):
            raise ValueError(f"key 'name' must be a string, got {data['name']!r}")
        changes["name"] = data["name"]
    if changes:
        try:
            design = design.replace(**changes)
        except ValueError as exc:
            raise ValueError(f"keys {', '.join(sorted(changes))}: {exc}") from None
    return design


def load_design_file(path: str | Path) -> Design:
    """The :class:`Design` a design file describes (module docstring for the format).

    Its graphs are built once here (the fingerprint), so user code that fails does so now,
    as a :class:`UserCodeError` naming the file, and not in the middle of a run.

    Raises
    ------
    ValueError
        Naming the file and the key.
    UserCodeError
        Code the file names failed.
    """
    data = read_design_file(path)
    folder = Path(path).resolve().parent
    where = f"--design {path}"
    try:
        design = paper_design()
        if "design" in data:
            ref = data["design"]
            design = instance_of(load_object(ref, "design", folder), Design, "design", ref)
        design = _file_parts(design, data, folder)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None
    except UserCodeError as exc:
        raise UserCodeError(f"{where}: {exc}") from None
    try:
        design.fingerprint()
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # the user's disturbance, network or candidate failed
        raise UserCodeError(f"{where}: building the design's graphs failed "
                            f"({_one_line(exc)})") from None
    return design


__all__ = ["KNOWN_KEYS", "MAX_DESIGN_FILE_BYTES", "OBJECT_KEYS", "TABLE_KEYS",
           "UserCodeError", "callable_of", "instance_of", "load_design_file", "load_object",
           "read_design_file"]
