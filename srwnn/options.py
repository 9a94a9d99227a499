"""How every subcommand that runs a design takes it: options, ``--design FILE``, ``--plant``.

The design is resolved in three layers, each overriding the one before:

1. the paper's design (:func:`srwnn.symbolic.design.paper_design`);
2. ``--design FILE``, a TOML file::

       design = "mymod:my_design"     # optional: a Design, or a zero-arg callable giving one
       plant = "mymod:plant"          # optional: a PlantModel (or a zero-arg callable)
       approximator = "mymod:net"     # optional: an Approximator (or a zero-arg callable)
       disturbance = "mymod:d"        # optional: a callable (t, x) -> d; false for none
       lyapunov = "mymod:v"           # optional: the Lyapunov candidate
       name = "my design"             # optional
       [params]                       # optional: ControllerParams fields
       k1 = 1.0
       delta_max = "25deg"

   ``module:attribute`` modules are imported with the TOML file's folder on ``sys.path``;
3. the command-line options (``--k1`` ... ``--plant``).

Bad input (an unreadable or malformed file, an unknown key, a module or attribute that is
not there, an object of the wrong type, a value out of range) raises ``ValueError`` naming
the option or key, which the CLI prints as one line with exit status 2.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import inspect
import math
import sys
from collections.abc import Iterator
from pathlib import Path

from srwnn.symbolic.params import (
    GRADIENT_MODES,
    MODIFICATIONS,
    PLANT_SPLITS,
    ControllerParams,
)

#: (option, ControllerParams field, help) of the numeric design options (type float).
_NUMERIC = (
    ("--k1", "k1", "backstepping gain K1 of eq. (14) (default 0.5)"),
    ("--k2", "k2", "backstepping gain K2 of eq. (24) (default 0.3)"),
    ("--lambda1", "lambda1", "SRWNN adaptation gain of eq. (25), 0 switches it off "
     "(default 0.001)"),
    ("--lambda2", "lambda2", "error-bound adaptation gain of eq. (26), 0 switches it off "
     "(default 0.01)"),
    ("--beta", "beta", "boundary-layer width of eq. (24), 0 for sign(E2) (default 0.7)"),
    ("--period", "T", "sampling period T in s, in (0, horizon] (default 0.1)"),
    # robust modifications (issue 9; symbolic/laws/modifications.py)
    ("--sigma1", "sigma1", "leakage of A_hat in the sigma/e modification (default 0.1)"),
    ("--sigma2", "sigma2", "leakage of theta_u_hat in the sigma/e modification (default 5)"),
    ("--weight-bound", "weight_bound", "projection radius M_A on A_hat, d_jk kept in "
     "[0.05, M_A] (default 3)"),
    ("--theta-u-max", "theta_u_max", "projection box |theta_u_hat_i| <= X (default 2)"),
    ("--deadzone", "deadzone", "dead-zone width e0 on |E2| in rad/s (default 0.01)"),
)

#: (option, ControllerParams field, argparse keywords) of the other design options.
_OTHER: tuple[tuple[str, str, dict[str, object]], ...] = (
    ("--wavelets", "n_wavelets", {"type": int, "metavar": "N",
                                  "help": "number of SRWNN wavelets N_w (default 1, at most "
                                          "256)"}),
    ("--gradient", "gradient", {"choices": GRADIENT_MODES,
                                "help": "dOmega_hat/dA_hat: the paper's truncated one or the "
                                        "recurrent one"}),
    ("--delta-max", "delta_max", {"metavar": "LIMIT", "type": "rudder_limit",
                                  "help": "rudder limit: 0.5 (rad, default), 0.5deg (the "
                                          "paper's printed unit), at most 90deg, or inf"}),
    ("--plant-split", "plant_split", {"choices": PLANT_SPLITS,
                                      "help": "what the controller knows of the remus-yaw "
                                              "plant (default linear; docs/paper-notes.md "
                                              "section 1)"}),
    ("--modification", "modification", {"choices": MODIFICATIONS,
                                        "help": "robust term added to the adaptation laws: "
                                                "none (the paper's, default), sigma, e, "
                                                "projection, deadzone "
                                                "(docs/robust-modifications.md)"}),
)

#: Keys of a ``--design`` TOML file naming Python objects, and what each must be.
OBJECT_KEYS = ("design", "plant", "approximator", "disturbance", "lyapunov")

#: Default of ``--plant``.
DEFAULT_PLANT = "remus-yaw"


def rudder_limit(text: str) -> float:
    """Parse ``--delta-max``: radians (``0.5``), degrees (``0.5deg``) or ``inf``."""
    raw = str(text).strip().lower()
    try:
        if raw in ("inf", "none"):
            return math.inf
        if raw.endswith("deg"):
            return math.radians(float(raw[:-3]))
        return float(raw.removesuffix("rad"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"delta_max must be a number of rad, NUMBERdeg or inf, got {text!r}"
        ) from None


def option_of(field: str) -> str:
    """The command-line option that sets ControllerParams ``field`` (``T`` -> ``--period``)."""
    for opt, name, *_ in (*_NUMERIC, *_OTHER):
        if name == field:
            return opt
    return f"--{field.replace('_', '-')}"


def _plant_names() -> tuple[str, ...]:
    from srwnn.symbolic.plants.library import PLANTS

    return tuple(PLANTS)


def add_design_arguments(parser: argparse.ArgumentParser, *, plant: bool = True,
                         exclude: tuple[str, ...] = ()) -> None:
    """Add the design options; any left out keeps the ``--design`` file's or the paper's value.

    Parameters
    ----------
    parser : argparse.ArgumentParser
    plant : bool
        Also add ``--plant NAME``.
    exclude : tuple of str
        Options the subcommand defines itself (``bench`` has its own ``--wavelets LIST``).
    """
    g = parser.add_argument_group(
        "design (defaults: Section IV and Table 1; options override --design FILE)")
    g.add_argument("--design", type=Path, default=None, metavar="FILE",
                   help="TOML file: a [params] table and module:attribute names of a "
                        "design, plant, approximator, disturbance or lyapunov "
                        "(`srwnn design --help`)")
    if plant:
        g.add_argument("--plant", choices=_plant_names(), default=None,
                       help=f"named plant of srwnn.symbolic.plants.library (default "
                            f"{DEFAULT_PLANT})")
    for opt, field, text in _NUMERIC:
        if opt not in exclude:
            g.add_argument(opt, dest=field, type=float, default=None, metavar="X", help=text)
    for opt, field, kw in _OTHER:
        if opt in exclude:
            continue
        kw = dict(kw)
        if kw.get("type") == "rudder_limit":
            kw["type"] = rudder_limit
        g.add_argument(opt, dest=field, default=None, **kw)


def _cli_fields(args: argparse.Namespace) -> dict[str, object]:
    names = [field for _, field, _ in _NUMERIC] + [field for _, field, _ in _OTHER]
    return {k: getattr(args, k) for k in names if getattr(args, k, None) is not None}


def _named(what: str, exc: ValueError) -> ValueError:
    return ValueError(f"{what}: {exc}")


def params_from_args(args: argparse.Namespace) -> ControllerParams:
    """The validated :class:`ControllerParams` the design (file and options) describes."""
    return design_from_args(args).params


@contextlib.contextmanager
def _on_path(folder: Path) -> Iterator[None]:
    sys.path.insert(0, str(folder))
    try:
        yield
    finally:
        with contextlib.suppress(ValueError):
            sys.path.remove(str(folder))


def load_object(ref: object, key: str, folder: Path) -> object:
    """Import ``module:attribute`` named by TOML key ``key`` (the file's folder on the path).

    Raises
    ------
    ValueError
        Naming ``key``: not a ``module:attribute`` string, a module that fails to import, or
        a missing attribute.
    """
    if not isinstance(ref, str) or ref.count(":") != 1 or not all(ref.split(":")):
        raise ValueError(f"key {key!r} must be a 'module:attribute' string, got {ref!r}")
    mod_name, attr = ref.split(":")
    with _on_path(folder):
        try:
            module = importlib.import_module(mod_name)
        except Exception as exc:  # a user's module may fail in any way: report it in one line
            raise ValueError(f"key {key!r}: cannot import module {mod_name!r} "
                             f"({type(exc).__name__}: {exc})") from None
    obj = module
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise ValueError(f"key {key!r}: module {mod_name!r} has no attribute {attr!r}")
        obj = getattr(obj, part)
    return obj


def _instance(obj: object, cls: type, key: str) -> object:
    """``obj`` if it is a ``cls``, else the result of calling it with no arguments."""
    if not isinstance(obj, cls) and callable(obj) and not isinstance(obj, type):
        try:
            obj = obj()
        except Exception as exc:
            raise ValueError(f"key {key!r}: calling it raised {type(exc).__name__}: "
                             f"{exc}") from None
    if not isinstance(obj, cls):
        raise ValueError(f"key {key!r} must name a {cls.__name__} (or a zero-argument "
                         f"callable returning one), got {type(obj).__name__}")
    return obj


def read_design_file(path: Path) -> dict[str, object]:
    """The TOML table of ``path``, checked for unknown keys.

    Raises
    ------
    ValueError
        Unreadable file, malformed TOML or an unknown key (named).
    """
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - Python 3.10
        import tomli as tomllib
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"--design {path}: cannot read it ({exc})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"--design {path}: not valid TOML ({exc})") from None
    known = {*OBJECT_KEYS, "params", "name"}
    for key in data:
        if key not in known:
            raise ValueError(f"--design {path}: unknown key {key!r} (known: "
                             f"{', '.join(sorted(known))})")
    if "params" in data and not isinstance(data["params"], dict):
        raise ValueError(f"--design {path}: key 'params' must be a table")
    fields = set(ControllerParams.__dataclass_fields__)
    for key in data.get("params", {}):
        if key not in fields:
            raise ValueError(f"--design {path}: unknown key 'params.{key}' (ControllerParams "
                             f"fields: {', '.join(sorted(fields))})")
    return data


def _file_design(path: Path) -> tuple[object, bool]:
    """The Design a ``--design`` file describes, and whether its plant is the user's."""
    from srwnn.symbolic.design import Design, paper_design
    from srwnn.symbolic.networks.approximator import Approximator
    from srwnn.symbolic.plants.model import PlantModel

    data = read_design_file(path)
    folder = Path(path).resolve().parent
    where = f"--design {path}"
    user_plant = False
    try:
        if "design" in data:
            design = _instance(load_object(data["design"], "design", folder), Design, "design")
            user_plant = not _is_remus(design.plant)
        else:
            design = paper_design()
        params = dict(data.get("params", {}))
        if isinstance(params.get("delta_max"), str):
            try:
                params["delta_max"] = rudder_limit(params["delta_max"])
            except argparse.ArgumentTypeError as exc:
                raise ValueError(f"key 'params.delta_max': {exc}") from None
        if params:
            try:
                design = design.replace(params=design.params.replace(**params))
            except (TypeError, ValueError) as exc:
                raise ValueError(f"[params]: {exc}") from None
        changes: dict[str, object] = {}
        if "plant" in data:
            changes["plant"] = _instance(load_object(data["plant"], "plant", folder),
                                         PlantModel, "plant")
            user_plant = True
        if "approximator" in data:
            changes["approximator"] = _instance(
                load_object(data["approximator"], "approximator", folder), Approximator,
                "approximator")
        if "disturbance" in data:
            ref = data["disturbance"]
            if ref is False:
                changes["disturbance"] = None
            else:
                d = load_object(ref, "disturbance", folder)
                if not callable(d):
                    raise ValueError(f"key 'disturbance' must name a callable (t, x) -> d, "
                                     f"got {type(d).__name__}")
                changes["disturbance"] = d
        if "lyapunov" in data:
            v = load_object(data["lyapunov"], "lyapunov", folder)
            if not callable(v):
                raise ValueError(f"key 'lyapunov' must name a callable, got "
                                 f"{type(v).__name__}")
            changes["lyapunov"] = v
        if "name" in data:
            if not isinstance(data["name"], str):
                raise ValueError(f"key 'name' must be a string, got {data['name']!r}")
            changes["name"] = data["name"]
        if changes:
            try:
                design = design.replace(**changes)
            except ValueError as exc:
                raise ValueError(f"keys {', '.join(sorted(changes))}: {exc}") from None
    except ValueError as exc:
        raise _named(where, exc) from None
    return design, user_plant


def _is_remus(plant: object) -> bool:
    from srwnn.numeric.diagnostics import is_remus_plant
    from srwnn.symbolic.design import Design

    return is_remus_plant(Design(plant=plant, disturbance=None))


def _library_plant(name: str, params: ControllerParams) -> object:
    """The named plant; the remus-yaw family is split as ``params.plant_split`` says."""
    from srwnn.symbolic.plants.library import PLANTS, get_plant
    from srwnn.symbolic.plants.model import remus_yaw_plant

    factory = PLANTS.get(name)
    if factory is remus_yaw_plant:  # the very object paper_design() holds (cached by args)
        return remus_yaw_plant(params.plant_split)
    try:
        accepts_split = factory is not None and "plant_split" in inspect.signature(
            factory).parameters
    except (TypeError, ValueError):  # pragma: no cover - builtins without a signature
        accepts_split = False
    try:
        if accepts_split:
            return get_plant(name, plant_split=params.plant_split)
        return get_plant(name)
    except ValueError as exc:
        raise _named("--plant", exc) from None


def design_from_args(args: argparse.Namespace) -> object:
    """The validated :class:`~srwnn.symbolic.design.Design` the file and options describe.

    Raises
    ------
    ValueError
        Naming the option (``--period: T must be positive ...``) or the file's key.
    """
    from srwnn.symbolic.design import paper_design

    path = getattr(args, "design", None)
    if path is not None:
        design, user_plant = _file_design(path)
    else:
        design, user_plant = paper_design(), False
    fields = _cli_fields(args)
    for field, value in fields.items():
        try:
            params = design.params.replace(**{field: value})
        except ValueError as exc:
            raise _named(option_of(field), exc) from None
        design = design.replace(params=params)
    plant_name = getattr(args, "plant", None)
    if plant_name is not None:
        design = design.replace(plant=_library_plant(plant_name, design.params))
    elif not user_plant:
        # The paper's plant follows the (possibly changed) split; a user's plant is kept.
        design = design.replace(plant=_library_plant(DEFAULT_PLANT, design.params))
    elif "plant_split" in fields:
        raise ValueError("--plant-split: applies to the remus-yaw plant only; the --design "
                         "file names its own plant")
    return design


def check_period(design: object, scenario: object = None, option: str = "--period") -> None:
    """Refuse a period outside (0, horizon] or giving more than 10^7 samples, before any work.

    Raises
    ------
    ValueError
        Naming ``option``.
    """
    from srwnn.numeric.simulate.run import check_samples
    from srwnn.symbolic.scenarios.catalog import paper_scenario

    try:
        check_samples(paper_scenario() if scenario is None else scenario, design.params.T)
    except ValueError as exc:
        raise ValueError(f"{option}: {exc}") from None
