"""How every subcommand that runs a design takes it: the design options and ``--design FILE``.

The design is resolved once, into a :class:`~srwnn.symbolic.design.Design`, in three
layers, each overriding the one before:

1. the paper's design (:func:`srwnn.symbolic.design.paper_design`);
2. ``--design FILE``, a TOML file (:mod:`srwnn.design_file` for the format);
3. the command-line options, each given to the part that owns it:

   - ``--k1 --k2 --lambda1 --lambda2 --beta --period --delta-max``: the ControllerParams;
   - ``--plant NAME`` (the plant library) and ``--plant-split`` (the REMUS yaw plant only);
   - ``--wavelets``, ``--gradient``: the SRWNN approximator (refused for another network);
   - ``--modification NAME`` and one option per setting of the registry's modifications
     (``--sigma1 --sigma2 --weight-bound --theta-u-max --deadzone`` today, generated from
     :data:`srwnn.symbolic.laws.modifications.MODIFICATIONS` and each class's ``.help``): the
     design's modification. A setting the modification does not have is refused.
   - ``--law NAME`` and one option per setting of the registry's law structures
     (:data:`srwnn.symbolic.laws.structures.LAWS`: ``--filter-omega --yaw-rate-max
     --yaw-accel-max --rudder-rate`` of command-filtered backstepping, ``--integral-gain``
     of the integral law); ``--actuator-rate`` the 6-DOF plant's rudder rate limit.

Bad input raises ``ValueError`` naming the option or key, which the CLI prints as one line
with exit status 2; code of a design file that fails raises
:class:`srwnn.design_file.UserCodeError` (exit 1).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from srwnn.design_file import load_design_file
from srwnn.design_parts import (
    rudder_limit,
    with_actuator_rate,
    with_law,
    with_modification,
    with_network,
    with_params,
    with_plant,
)
from srwnn.numeric.simulate.run import check_run_memory, check_samples, simulate
from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.errors import DivergenceError, SrwnnError
from srwnn.symbolic.laws.modifications import MODIFICATIONS, setting_names
from srwnn.symbolic.laws.structures import LAWS, law_setting_names
from srwnn.symbolic.networks.approximator import SRWNN_STARTS
from srwnn.symbolic.networks.wavelet import GRADIENT_MODES, MAX_WAVELETS
from srwnn.symbolic.plants.library import PLANTS
from srwnn.symbolic.plants.remus_yaw import PLANT_SPLITS
from srwnn.symbolic.scenarios.catalog import get_scenario, paper_scenario

#: (option, ControllerParams field, help) of the numeric params options (type float).
PARAM_OPTIONS = (
    ("--k1", "k1", "backstepping gain K1 of eq. (14) (default 0.5)"),
    ("--k2", "k2", "backstepping gain K2 of eq. (24) (default 0.3)"),
    ("--lambda1", "lambda1", "network adaptation gain of eq. (25), 0 switches it off "
     "(default 0.001)"),
    ("--lambda2", "lambda2", "error-bound adaptation gain of eq. (26), 0 switches it off "
     "(default 0.01)"),
    ("--beta", "beta", "boundary-layer width of eq. (24), 0 for sign(E2) (default 0.7)"),
    ("--period", "T", "sampling period T in s, in (0, horizon] (default 0.1)"),
)

#: Default plant (the paper's).
DEFAULT_PLANT = "remus-yaw"


def out_folder(text: str) -> Path:
    """Parse an ``--out FOLDER``: any path but the empty one (``''`` is not the current folder).

    Raises
    ------
    argparse.ArgumentTypeError
        For an empty or blank path.
    """
    if not str(text).strip():
        raise argparse.ArgumentTypeError(f"must name a folder, got {text!r}")
    return Path(text)


def option_of(field: str) -> str:
    """The command-line option that sets ControllerParams ``field`` (``T`` -> ``--period``)."""
    for opt, name, _ in PARAM_OPTIONS:
        if name == field:
            return opt
    return f"--{field.replace('_', '-')}"


def setting_option(setting: str) -> str:
    """The option of a modification setting (``weight_bound`` -> ``--weight-bound``)."""
    return f"--{setting.replace('_', '-')}"


def setting_help(setting: str) -> str:
    """The registry's help of ``setting`` and the modifications that have it."""
    owners = [name for name, cls in MODIFICATIONS.items() if setting in cls().settings()]
    text = next((cls.help[setting] for cls in MODIFICATIONS.values()
                 if setting in cls.help), f"setting {setting} of the modification")
    return f"{text} [{', '.join(owners)}]"


def _dest(setting: str) -> str:
    return f"modification_{setting}"


def _law_dest(setting: str) -> str:
    return f"law_{setting}"


def law_setting_help(setting: str) -> str:
    """The registry's help of the law setting ``setting`` and the laws that have it."""
    owners = [name for name, cls in LAWS.items() if setting in cls().settings()]
    text = next((cls.help[setting] for cls in LAWS.values() if setting in cls.help),
                f"setting {setting} of the law")
    return f"{text} [{', '.join(owners)}]"


def _rate(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number of rad/s or inf, got {text!r}"
                                         ) from None


def add_design_arguments(parser: argparse.ArgumentParser, *, plant: bool = True,
                         exclude: tuple[str, ...] = ()) -> None:
    """Add the design options; any left out keeps the ``--design`` file's or the paper's value.

    Parameters
    ----------
    parser : argparse.ArgumentParser
    plant : bool
        Also add ``--plant NAME``.
    exclude : tuple of str
        Options the subcommand defines itself (``bench`` and ``tune`` have their own
        ``--wavelets LIST``).
    """
    g = parser.add_argument_group(
        "design (defaults: Section IV and Table 1; options override --design FILE)")
    g.add_argument("--design", type=Path, default=None, metavar="FILE",
                   help="TOML design file: [params], [approximator], [plant], [modification] "
                        "tables and module:attribute names of your own objects; it is "
                        "trusted code (its modules are imported): `srwnn design --help`")
    if plant:
        g.add_argument("--plant", default=None, metavar="{" + ",".join(PLANTS) + "}",
                       help=f"named plant of srwnn.symbolic.plants.library (default "
                            f"{DEFAULT_PLANT})")
    for opt, field, text in PARAM_OPTIONS:
        if opt not in exclude:
            g.add_argument(opt, dest=field, type=float, default=None, metavar="X", help=text)
    g.add_argument("--delta-max", dest="delta_max", type=rudder_limit, default=None,
                   metavar="LIMIT", help="rudder limit: 0.5 (rad, default), 0.5deg (the "
                   "paper's printed unit), at most 90deg, or inf")
    if "--wavelets" not in exclude:
        g.add_argument("--wavelets", dest="n_wavelets", type=int, default=None, metavar="N",
                       help=f"SRWNN wavelets N_w (default 1, at most {MAX_WAVELETS})")
    g.add_argument("--srwnn-start", dest="srwnn_start", choices=SRWNN_STARTS, default=None,
                   help="SRWNN initial weights: the paper's draw, or zero-output (the same "
                        "draw with the output weights a, w at 0)")
    g.add_argument("--gradient", choices=GRADIENT_MODES, default=None,
                   help="SRWNN dOmega_hat/dA_hat: the paper's truncated one or the recurrent "
                        "one")
    g.add_argument("--plant-split", dest="plant_split", choices=PLANT_SPLITS, default=None,
                   help="what the controller knows of the remus-yaw plant (default linear; "
                        "docs/paper-notes.md section 1); remus-yaw only")
    g.add_argument("--modification", choices=tuple(MODIFICATIONS), default=None,
                   help="robust term on the adaptation laws: none (the paper's, default), "
                        + ", ".join(m for m in MODIFICATIONS if m != "none")
                        + " (docs/robust-modifications.md)")
    for setting in setting_names():
        g.add_argument(setting_option(setting), dest=_dest(setting), type=float, default=None,
                       metavar="X", help=setting_help(setting))
    g.add_argument("--law", choices=tuple(LAWS), default=None,
                   help="how the command is formed: backstepping (eq. 24, default), "
                        "command-filtered (Farrell et al. 2009: magnitude- and rate-limited "
                        "filters, compensated errors drive the adaptation) or integral "
                        "(augmented error)")
    for setting in law_setting_names():
        g.add_argument(setting_option(setting), dest=_law_dest(setting), type=_rate,
                       default=None, metavar="X", help=law_setting_help(setting))
    if plant:
        g.add_argument("--actuator-rate", dest="actuator_rate", type=_rate, default=None,
                       metavar="RAD_S", help="rudder rate limit of the 6dof plant's actuator, "
                       "rad/s (default none)")


def design_from_args(args: argparse.Namespace) -> Design:
    """The validated Design the file and options describe (once, before any work).

    Raises
    ------
    ValueError
        Naming the option (``--period: T must be positive ...``) or the file's key.
    srwnn.design_file.UserCodeError
        Code the design file names failed.
    """
    path = getattr(args, "design", None)
    design = paper_design() if path is None else load_design_file(path)
    given: list[str] = []  # the options that changed it, for its name
    fields = {opt_field: getattr(args, opt_field) for _, opt_field, _ in PARAM_OPTIONS
              if getattr(args, opt_field, None) is not None}
    if getattr(args, "delta_max", None) is not None:
        fields["delta_max"] = args.delta_max
    design = with_params(design, fields, option_of)
    given += [f"{option_of(k)} {v:g}" for k, v in fields.items()]
    name, split = getattr(args, "plant", None), getattr(args, "plant_split", None)
    if name is not None or split is not None:
        design = with_plant(design, name, split, name_where="--plant",
                            split_where="--plant-split")
        given += [f"{o} {v}" for o, v in (("--plant", name), ("--plant-split", split)) if v]
    wavelets, gradient = getattr(args, "n_wavelets", None), getattr(args, "gradient", None)
    start = getattr(args, "srwnn_start", None)
    if wavelets is not None or gradient is not None or start is not None:
        design = with_network(design, wavelets, gradient, wavelets_where="--wavelets",
                              gradient_where="--gradient", start=start,
                              start_where="--srwnn-start")
        given += [f"{o} {v}" for o, v in (("--wavelets", wavelets), ("--gradient", gradient),
                                           ("--srwnn-start", start)) if v is not None]
    settings = {s: getattr(args, _dest(s)) for s in setting_names()
                if getattr(args, _dest(s), None) is not None}
    mod = getattr(args, "modification", None)
    if mod is not None or settings:
        design = with_modification(design, mod, settings, name_where="--modification",
                                   where=setting_option)
        given += ([f"--modification {mod}"] if mod else []) + [
            f"{setting_option(k)} {v:g}" for k, v in settings.items()]
    law_settings = {s: getattr(args, _law_dest(s)) for s in law_setting_names()
                    if getattr(args, _law_dest(s), None) is not None}
    law = getattr(args, "law", None)
    if law is not None or law_settings:
        design = with_law(design, law, law_settings, name_where="--law", where=setting_option)
        given += ([f"--law {law}"] if law else []) + [
            f"{setting_option(k)} {v:g}" for k, v in law_settings.items()]
    rate = getattr(args, "actuator_rate", None)
    if rate is not None:
        design = with_actuator_rate(design, rate, "--actuator-rate")
        given.append(f"--actuator-rate {rate:g}")
    # a label, not the identity (the fingerprint is): a changed design is not named "paper"
    return design.replace(name=f"{design.name} {' '.join(given)}") if given else design


def scenario_from_args(args: argparse.Namespace) -> object:
    """The catalog scenario of ``--scenario`` (with ``--no-disturbance``), the error naming
    the option: what codegen and export-fmu run the design's closed loop over."""
    try:
        return get_scenario(args.scenario, disturbance=False if args.no_disturbance else None)
    except ValueError as exc:
        raise ValueError(f"--scenario: {exc}") from None


def check_period(design: Design, scenario: object = None, option: str = "--period", *,
                 seeds: int = 0, backend: str = "casadi") -> int:
    """Refuse a period outside (0, horizon] or giving more than 10^7 samples, and, with
    ``seeds``, runs whose memory estimate is too large (:mod:`srwnn.numeric.memory`), before
    any work; return the number of samples.

    Raises
    ------
    ValueError
        Naming ``option``.
    """
    try:
        n = check_samples(paper_scenario() if scenario is None else scenario, design.params.T)
        if seeds:
            check_run_memory(design, n, seeds=seeds, backend=backend,
                             what=f"{n} samples" + (f" x {seeds} seeds" if seeds > 1 else "")
                             + (" in the CasADi VM (the c backend holds less)"
                                if backend == "casadi" else " compiled"))
    except ValueError as exc:
        raise ValueError(f"{option}: {exc}") from None
    return n


def require_finite_run(design: Design, scenario: object, seed: int, product: str) -> None:
    """Run the design's closed loop once over ``scenario`` (seed ``seed``, CasADi VM) and
    refuse the design if a signal is not finite or diverges, before anything is written.

    A C package or an FMU carries that scenario (its example, start values and closed-loop
    sample); a design whose own plant gives NaN (``r sqrt(-1 - psi^2)``) must not become one.

    Raises
    ------
    srwnn.symbolic.errors.SrwnnError
        One line naming the scenario, the seed, the first bad signal and the ``product``
        not written (exit 1).
    """
    try:
        simulate(design, scenario, seed=seed)
    except DivergenceError as exc:
        raise SrwnnError(f"the design's closed loop fails on the {scenario.name} scenario: "
                         f"{exc}; no {product} written") from None
