"""Changing a design part by part, each change given to the part that owns it.

Shared by ``--design FILE`` (:mod:`srwnn.design_file`) and the command-line options
(:mod:`srwnn.options`): the params take ControllerParams fields, the plant library a plant
name (and the REMUS yaw plant its split), the SRWNN its N_w and gradient mode, the
modification its registry name and settings. Each error names where the value came from
(an option or a file's key), in one line.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Mapping

from srwnn.symbolic.design import Design
from srwnn.symbolic.laws.modifications import as_modification
from srwnn.symbolic.laws.structures import as_law
from srwnn.symbolic.networks.approximator import srwnn_approximator
from srwnn.symbolic.networks.inputs import srwnn_on
from srwnn.symbolic.plants.library import get_plant
from srwnn.symbolic.plants.remus6dof import remus_6dof_plant
from srwnn.symbolic.plants.remus_yaw import REMUS_U0, remus_yaw_plant


def rudder_limit(text: object) -> float:
    """Parse a rudder limit: radians (``0.5``), degrees (``0.5deg``, at most 90) or ``inf``.

    Raises
    ------
    argparse.ArgumentTypeError
        Naming ``delta_max`` and the text (``infdeg`` is not a limit).
    """
    raw = str(text).strip().lower()
    try:
        if raw in ("inf", "none"):
            return math.inf
        if raw.endswith("deg"):
            deg = float(raw[:-3])
            if not math.isfinite(deg):
                raise ValueError
            return math.radians(deg)
        rad = float(raw.removesuffix("rad"))
        if not math.isfinite(rad):  # "1e400" overflows to inf: no limit is said as "inf"
            raise ValueError
        return rad
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"delta_max must be a number of rad, NUMBERdeg or inf, got {text!r}") from None


#: ControllerParams fields the strict-feedback law does not read (its gains are law.gains).
UNREAD_BY_STRICT_FEEDBACK = ("k1", "k2")


def with_params(design: Design, changes: Mapping[str, object],
                where: Callable[[str], str]) -> Design:
    """``design`` with ControllerParams ``changes``; an error names ``where(field)``.

    Raises
    ------
    ValueError
        A value out of range, or K1, K2 for a strict-feedback design (its law reads its own
        gains K_1..K_n: the change would alter the fingerprint and nothing else).
    """
    for key in changes:
        if design.law.kind == "strict-feedback" and key in UNREAD_BY_STRICT_FEEDBACK:
            raise ValueError(f"{where(key)}: the strict-feedback law does not read params."
                             f"{key}; its gains are K_1..K_n = {list(design.law.gains)} "
                             "(srwnn.backstepping_design's gains)")
    for key, value in changes.items():
        try:
            design = design.replace(params=design.params.replace(**{key: value}))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{where(key)}: {exc}") from None
    return design


def with_plant(design: Design, name: str | None, split: str | None, *, name_where: str,
               split_where: str) -> Design:
    """``design`` on the library plant ``name`` and/or the remus-yaw ``split``.

    Raises
    ------
    ValueError
        An unknown plant (``name_where``), a split for a plant that is not the REMUS yaw
        plant (``split_where``), or a plant the design's disturbance cannot act on.
    """
    plant = design.plant
    where = name_where
    try:
        if name is not None:
            if not isinstance(name, str):
                raise ValueError(f"plant must be a plant name, got {name!r}")
            plant = get_plant(name)
        if split is not None:
            where = split_where
            if plant.kind != "remus-yaw":
                raise ValueError(f"the split applies to the remus-yaw plant only, got plant "
                                 f"{plant.name!r} (kind {plant.kind!r})")
            u0 = plant.options.get("u0", REMUS_U0)
            plant = remus_yaw_plant(split) if u0 == REMUS_U0 else remus_yaw_plant(split, u0)
        return design.replace(plant=plant)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None


def with_network(design: Design, wavelets: object, gradient: object, *, wavelets_where: str,
                 gradient_where: str, inputs: object = None,
                 inputs_where: str = "inputs", start: object = None,
                 start_where: str = "start") -> Design:
    """``design`` with the SRWNN of ``wavelets`` (N_w) and ``gradient`` (``None``: kept),
    fed by the input map ``inputs`` (a name of
    :data:`srwnn.symbolic.networks.inputs.INPUT_MAPS`; ``None``: the network's own).

    Raises
    ------
    ValueError
        Naming the option, if the design's network is not the SRWNN or a value is bad.
    """
    net = design.approximator
    where = wavelets_where if wavelets is not None else gradient_where
    if net.family != "srwnn":
        raise ValueError(f"{where}: sets the SRWNN's options; the design's network is "
                         f"{net.name!r} (family {net.family!r})")
    if wavelets is not None and (isinstance(wavelets, bool) or not isinstance(wavelets, int)):
        raise ValueError(f"{wavelets_where}: n_wavelets must be an integer, got {wavelets!r}")
    if gradient is not None and not isinstance(gradient, str):
        raise ValueError(f"{gradient_where}: gradient must be a string, got {gradient!r}")
    n = net.options["n_wavelets"] if wavelets is None else wavelets
    g = net.gradient if gradient is None else gradient
    st = net.options.get("start", "paper") if start is None else start
    try:
        srwnn = srwnn_approximator(n, g, start=st)
    except ValueError as exc:
        text = str(exc)
        where = (gradient_where if "gradient" in text else start_where if "start" in text
                 else wavelets_where)
        raise ValueError(f"{where}: {exc}") from None
    if inputs is not None:
        try:
            if not isinstance(inputs, str):
                raise ValueError(f"inputs must be an input map name, got {inputs!r}")
            srwnn = srwnn_on(inputs, design.params, design.plant, n, st).replace(gradient=g)
            design.replace(approximator=srwnn).fingerprint()  # the plant must provide them
        except ValueError as exc:
            raise ValueError(f"{inputs_where}: {exc}") from None
    return design.replace(approximator=srwnn)


def _registered(part: object, factory: Callable[[str], object], name: str | None,
                settings: Mapping[str, object], name_where: str,
                where: Callable[[str], str]) -> object:
    """``part`` (or ``factory(name)``) with ``settings`` applied one by one, each error
    named where the user gave it: a modification or a law structure, both registries."""
    if name is not None:
        try:
            part = factory(name)
        except ValueError as exc:
            raise ValueError(f"{name_where}: {exc}") from None
    for key, value in settings.items():
        try:
            part = part.replace(**{key: value})
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{where(key)}: {exc}") from None
    return part


def with_modification(design: Design, name: str | None, settings: Mapping[str, object], *,
                      name_where: str, where: Callable[[str], str]) -> Design:
    """``design`` with the modification ``name`` (``None``: its own) and ``settings``.

    Raises
    ------
    ValueError
        Naming ``name_where`` for an unknown name, ``where(setting)`` for a setting the
        modification does not have or a value out of range.
    """
    return design.replace(modification=_registered(
        design.modification, as_modification, name, settings, name_where, where))


def with_law(design: Design, name: str | None, settings: Mapping[str, object], *,
             name_where: str, where: Callable[[str], str]) -> Design:
    """``design`` with the law structure ``name`` (``None``: its own) and ``settings``.

    Raises
    ------
    ValueError
        Naming ``name_where`` for an unknown name, ``where(setting)`` for a setting the law
        does not have or a value out of range.
    """
    law = _registered(design.law, as_law, name, settings, name_where, where)
    try:  # the design checks the law against the rest (a filter's step against T)
        return design.replace(law=law)
    except ValueError as exc:
        key = next((k for k in settings if k in str(exc)), None)
        raise ValueError(f"{where(key) if key else name_where}: {exc}") from None


def with_actuator_rate(design: Design, rate: object, where: str) -> Design:
    """``design`` on the 6-DOF plant with a rudder rate limit ``rate`` (rad/s, ``inf``: none).

    Raises
    ------
    ValueError
        Naming ``where``, if the design's plant is not the library's 6-DOF plant or the rate
        is not positive.
    """
    plant = design.plant
    if plant.kind != "remus-6dof":
        raise ValueError(f"{where}: the rudder rate limit is an option of the 6dof plant, got "
                         f"plant {plant.name!r} (kind {plant.kind!r})")
    try:
        return design.replace(plant=remus_6dof_plant(rudder_rate=float(rate)))
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{where}: {exc}") from None


__all__ = ["rudder_limit", "with_actuator_rate", "with_law", "with_modification",
           "with_network", "with_params", "with_plant"]
