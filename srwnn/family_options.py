"""How ``simulate``, ``compare`` and ``tune`` take a held-out plant family and its sensor.

``--plant-family NAME --family-size N --family-seed K`` names a family of
:data:`srwnn.symbolic.plants.families.FAMILIES`; ``--sensor-noise`` (rad/s) and
``--sensor-delay`` (samples) state the measurement of its runs (the family's own by
default: 0.01 rad/s of heading-rate noise and one sample of delay). Without ``--plant`` and
``--design`` the design moves to the plant the family is drawn around (the paper's design
runs on the yaw-only plant, which no family perturbs); a design on another plant is refused.
"""

from __future__ import annotations

import argparse

from srwnn.numeric.simulate.family import family_measurement
from srwnn.numeric.simulate.measurement import Measurement
from srwnn.symbolic.design import Design
from srwnn.symbolic.plants.families import FAMILIES, PlantFamily, get_family

#: Default family size and seed of the command line.
FAMILY_SIZE = 20
FAMILY_SEED = 0


def add_family_arguments(parser: argparse.ArgumentParser, *, held_out: bool = False) -> None:
    """Add ``--plant-family --family-size --family-seed --sensor-noise --sensor-delay``."""
    what = "held-out " if held_out else ""
    g = parser.add_argument_group(f"{what}plant family (issue 17; docs/compare.md)")
    g.add_argument("--plant-family", dest="plant_family", choices=tuple(FAMILIES),
                   default=None, help=f"run on a {what}family of perturbed plants: every "
                   "hydrodynamic coefficient +-20 %%, rudder effectiveness +-30 %%, actuator "
                   "0.05-0.3 s, current up to 0.3 m/s, speed 1-2 m/s")
    g.add_argument("--family-size", dest="family_size", type=int, default=None, metavar="N",
                   help=f"members of the family (default {FAMILY_SIZE})")
    g.add_argument("--family-seed", dest="family_seed", type=int, default=None, metavar="K",
                   help=f"seed of the family's draws (default {FAMILY_SEED})")
    g.add_argument("--sensor-noise", dest="sensor_noise", type=float, default=None,
                   metavar="RAD_S", help="std of the heading-rate noise of the family's runs "
                   "(default the family's: 0.01 rad/s)")
    g.add_argument("--sensor-delay", dest="sensor_delay", type=int, default=None,
                   choices=(0, 1), help="samples of measurement delay (default the "
                   "family's: 1)")


def family_from_args(args: argparse.Namespace, design: Design
                     ) -> tuple[PlantFamily | None, Measurement | None, Design]:
    """The family, its measurement and the design to run on it (``None``s without one).

    Raises
    ------
    ValueError
        Naming the option: a family option without ``--plant-family``, a bad size, seed or
        noise, or a design on a plant the family does not perturb.
    """
    name = getattr(args, "plant_family", None)
    opts = {"--family-size": args.family_size, "--family-seed": args.family_seed,
            "--sensor-noise": args.sensor_noise, "--sensor-delay": args.sensor_delay}
    if name is None:
        given = [k for k, v in opts.items() if v is not None]
        if given:
            raise ValueError(f"{given[0]} needs --plant-family")
        return None, None, design
    try:
        family = get_family(name, FAMILY_SIZE if args.family_size is None else args.family_size,
                            FAMILY_SEED if args.family_seed is None else args.family_seed)
    except ValueError as exc:
        where = "--family-size" if "size" in str(exc) else "--family-seed"
        raise ValueError(f"{where}: {exc}") from None
    try:
        meas = family_measurement(family, args.sensor_noise, args.sensor_delay)
    except ValueError as exc:
        raise ValueError(f"--sensor-noise: {exc}") from None
    if design.plant.kind != family.nominal.kind:
        if getattr(args, "plant", None) is None and getattr(args, "design", None) is None:
            design = design.replace(plant=family.nominal,
                                    name=f"{design.name} --plant {family.nominal.name}")
        else:
            raise ValueError(f"--plant-family: {name!r} is drawn around the "
                             f"{family.nominal.name!r} plant; the design's plant is "
                             f"{design.plant.name!r}")
    return family, meas, design


__all__ = ["FAMILY_SEED", "FAMILY_SIZE", "add_family_arguments", "family_from_args"]
