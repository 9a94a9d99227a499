"""The FMU's variables and its FMI 2.0 ``modelDescription.xml``.

One table of variables (:func:`fmu_layout`) feeds both the XML and the C configuration
header (:mod:`srwnn.numeric.fmu.sources`), so a value reference cannot mean one thing to the
importing tool and another to the binary. Value references are the variables' positions,
in blocks: inputs, outputs, gains, initial weights ``A0``, initial plant state (closed loop),
then the controller's state (``A_hat``, ``mem``, ``theta_u_hat`` and, recurrent, ``dmem_dA``).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

from srwnn.numeric.simulate.rollout import LOG_FIELDS
from srwnn.numeric.state import state_layout, state_names
from srwnn.symbolic.design import Design

#: FMU kinds: the controller alone, or the sampled closed loop with the design's plant.
KINDS = ("controller", "closed-loop")

#: Model identifier (the binary's and the C prefix's name) of each kind.
MODEL_IDENTIFIER = {"controller": "srwnn_controller_fmu", "closed-loop": "srwnn_closed_loop_fmu"}

#: The controller FMU's inputs: (name, unit, description), in srwnn_step's order
#: (x = [psi, r], ref = [psi_d, psi_d_dot, psi_d_ddot]).
INPUTS = (
    ("psi", "rad", "heading psi(t_n) of the vehicle"),
    ("r", "rad/s", "yaw rate r(t_n)"),
    ("psi_d", "rad", "reference heading psi_d(t_n)"),
    ("psi_d_dot", "rad/s", "first derivative of the reference heading"),
    ("psi_d_ddot", "rad/s2", "second derivative of the reference heading"),
)

#: Compiled-in design parameters shown as (fixed) parameters: (ControllerParams field, the
#: srwnn option that changes it, unit, description).
GAINS = (
    ("k1", "--k1", "1/s", "backstepping gain K1 of eq. (14)"),
    ("k2", "--k2", "1/s", "backstepping gain K2 of eq. (24)"),
    ("lambda1", "--lambda1", None, "SRWNN adaptation gain lambda1 of eq. (25)"),
    ("lambda2", "--lambda2", None, "error-bound adaptation gain lambda2 of eq. (26)"),
    ("beta", "--beta", "rad/s", "boundary-layer width beta of eq. (24)"),
    ("delta_max", "--delta-max", "rad", "rudder limit |delta| <= delta_max"),
    ("T", "--period", "s", "sample period T: the communication step size"),
)

#: Closed-loop outputs taken from the sample's log (srwnn_sample): (LOG_FIELDS name, unit,
#: description). ``t`` is the communication point itself and is left out.
LOG_OUTPUTS = (
    ("psi_d", "rad", "reference heading psi_d(t_n)"),
    ("delta", "rad", "rudder command, held over [t_n, t_n + T]"),
    ("delta_unsat", "rad", "rudder command before the rudder limit"),
    ("E1", "rad", "heading error psi - psi_d, eq. (12)"),
    ("E2", "rad/s", "yaw-rate error r - s, s of eq. (14)"),
    ("Omega", "rad/s2", "the plant's unknown dynamics Omega of eq. (5)"),
    ("Omega_hat", "rad/s2", "the SRWNN's estimate of Omega"),
    ("delta_u_hat", None, "error-bound estimate of eq. (26)"),
    ("saturated", None, "1 if the rudder command is at its limit, else 0"),
)

#: Units the variables use, as SI base-unit exponents (FMI 2.0 BaseUnit).
UNITS = {"rad": {"rad": 1}, "rad/s": {"rad": 1, "s": -1}, "rad/s2": {"rad": 1, "s": -2},
         "s": {"s": 1}, "1/s": {"s": -1}}

#: Units of the plant-state names the closed-loop FMU shows.
_STATE_UNITS = {"psi": "rad", "r": "rad/s"}


@dataclass(frozen=True)
class Variable:
    """One FMI ScalarVariable (all are Real).

    Attributes
    ----------
    name : str
    vr : int
        Value reference (= position in ``modelDescription.xml``, 0-based).
    causality : {"input", "output", "parameter", "local"}
    variability : {"continuous", "discrete", "fixed"}
    description : str
    unit : str or None
    start : float or None
        Start value (inputs and parameters); ``None`` for a calculated variable.
    """

    name: str
    vr: int
    causality: str
    variability: str
    description: str
    unit: str | None = None
    start: float | None = None

    @property
    def initial(self) -> str | None:
        """FMI ``initial``: ``exact`` for a parameter, ``calculated`` for outputs and states."""
        if self.causality == "parameter":
            return "exact"
        if self.causality in ("output", "local"):
            return "calculated"
        return None


@dataclass(frozen=True)
class FMULayout:
    """The variables of one FMU and where each block of value references starts.

    Attributes
    ----------
    kind : {"controller", "closed-loop"}
    variables : tuple of Variable
    blocks : dict
        ``{"IN": (first vr, count), "OUT": ..., "GAIN": ..., "A0": ..., "X0": ...,
        "STATE": ...}``.
    n_plant : int
        Plant states at the head of the closed-loop state ``z`` (the C's offset of A_hat).
    log_index : tuple of int
        Closed loop: the row of ``LOG_FIELDS`` behind each log output.
    """

    kind: str
    variables: tuple[Variable, ...]
    blocks: dict[str, tuple[int, int]]
    n_plant: int
    log_index: tuple[int, ...] = field(default=())

    def by_name(self) -> dict[str, Variable]:
        """The variables by name."""
        return {v.name: v for v in self.variables}


def check_kind(kind: str) -> str:
    """Return ``kind`` or raise ``ValueError`` naming it."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    return kind


def fmu_layout(design: Design, kind: str, A0: np.ndarray, x0: np.ndarray | None = None
               ) -> FMULayout:
    """The variable table of a controller or closed-loop FMU of ``design``.

    Parameters
    ----------
    design : Design
    kind : {"controller", "closed-loop"}
    A0 : numpy.ndarray
        Start values of the initial-weight parameters (a seed's draw).
    x0 : numpy.ndarray, optional
        Start values of the closed loop's initial plant state (required for that kind).

    Returns
    -------
    FMULayout
    """
    kind = check_kind(kind)
    sl = state_layout(design)
    names = state_names(design)
    params = design.params
    A0 = np.asarray(A0, dtype=float).reshape(-1)
    if A0.size != sl.n_A:
        raise ValueError(f"A0 must have {sl.n_A} entries, got {A0.size}")
    variables: list[Variable] = []
    blocks: dict[str, tuple[int, int]] = {}

    def block(key: str, items: list[tuple]) -> None:
        blocks[key] = (len(variables), len(items))
        for name, causality, variability, description, unit, start in items:
            variables.append(Variable(name, len(variables), causality, variability,
                                      description, unit, start))

    closed = kind == "closed-loop"
    block("IN", [] if closed else [(n, "input", "continuous", d, u, 0.0)
                                   for n, u, d in INPUTS])
    log_index: tuple[int, ...] = ()
    if closed:
        if x0 is None:
            raise ValueError("x0: the closed-loop FMU needs the plant's initial state")
        x_names = names[: sl.n_x]
        outs = [(n, "output", "discrete", f"plant state {n} at t_n", _STATE_UNITS.get(n), None)
                for n in x_names]
        outs += [(n, "output", "discrete", d, u, None) for n, u, d in LOG_OUTPUTS]
        log_index = tuple(LOG_FIELDS.index(n) for n, _, _ in LOG_OUTPUTS)
        block("OUT", outs)
    else:
        block("OUT", [("delta", "output", "discrete",
                       "rudder command delta(t_n) of srwnn_step for the current inputs, "
                       "to be held over [t_n, t_n + T]", "rad", None)])
    block("GAIN", [(f, "parameter", "fixed", f"{d} (compiled into the certified step: "
                    f"change it with `srwnn export-fmu {o}`)", u, float(getattr(params, f)))
                   for f, o, u, d in GAINS])
    weights = [n.removeprefix("A_hat") for n in names[sl.slices["A"]]]
    block("A0", [(f"A0{w}", "parameter", "fixed", f"initial SRWNN weight {w.strip('[]')} "
                  "(eq. (9) order; the start value is the --seed draw)", None, float(a))
                 for w, a in zip(weights, A0, strict=True)])
    if closed:
        x0 = np.asarray(x0, dtype=float).reshape(-1)
        block("X0", [(_x0_name(n, i), "parameter", "fixed", f"initial plant state {n}",
                      _STATE_UNITS.get(n), float(v))
                     for i, (n, v) in enumerate(zip(names[: sl.n_x], x0, strict=True))])
    else:
        block("X0", [])
    block("STATE", [(n, "local", "discrete", _state_description(n), None, None)
                    for n in names[sl.n_x:]])
    return FMULayout(kind, tuple(variables), blocks, sl.n_x, log_index)


def _x0_name(name: str, i: int) -> str:
    return f"{name}_0" if name.isidentifier() else f"x0[{i}]"


def _state_description(name: str) -> str:
    if name.startswith("A_hat"):
        return f"SRWNN weight {name[6:-1]} (state, adapted by eq. (25))"
    if name.startswith("mem"):
        return "self-feedback memory phi(n-1) of eq. (7) (state)"
    if name.startswith("theta_u_hat"):
        return "error-bound weight of eq. (26) (state)"
    return "memory sensitivity d(mem)/dA of the recurrent gradient (state)"


def real_text(value: float) -> str:
    """A start value XML parses back to the same double (``INF`` for an unlimited rudder)."""
    if math.isinf(value):
        return "INF" if value > 0 else "-INF"
    return repr(float(value))


def add_common(root: ET.Element, layout: FMULayout, *, period: float, stop_time: float
               ) -> None:
    """The units, log categories and default experiment both FMI versions write alike."""
    used = sorted({v.unit for v in layout.variables if v.unit is not None} | {"s"})
    units = ET.SubElement(root, "UnitDefinitions")
    for name in used:
        unit = ET.SubElement(units, "Unit", {"name": name})
        ET.SubElement(unit, "BaseUnit", {k: str(e) for k, e in UNITS[name].items()})
    cats = ET.SubElement(root, "LogCategories")
    for name, text in (("logStatusError", "errors: a refused input, parameter or step"),
                       ("logAll", "every message, with debug logging on")):
        ET.SubElement(cats, "Category", {"name": name, "description": text})
    ET.SubElement(root, "DefaultExperiment", {"startTime": "0.0", "stopTime": repr(stop_time),
                                              "stepSize": repr(float(period))})


def variable_attributes(v: Variable) -> dict[str, str]:
    """The attributes every FMI version gives a variable (name, reference, causality...)."""
    attrs = {"name": v.name, "valueReference": str(v.vr), "description": v.description,
             "causality": v.causality, "variability": v.variability}
    if v.initial is not None:
        attrs["initial"] = v.initial
    return attrs


def xml_text(root: ET.Element) -> str:
    """The document, indented, with its XML declaration."""
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") \
        + "\n"


def model_description_xml(layout: FMULayout, *, guid: str, model_name: str, description: str,
                          generation_tool: str, period: float, stop_time: float,
                          source_files: tuple[str, ...], annotation: dict[str, str]) -> str:
    """``modelDescription.xml`` (FMI 2.0, co-simulation) of ``layout``.

    Parameters
    ----------
    layout : FMULayout
    guid : str
    model_name, description, generation_tool : str
    period : float
        The sample period: the default experiment's step size.
    stop_time : float
        The default experiment's stop time (the scenario's horizon).
    source_files : tuple of str
        The ``.c`` files under ``sources/`` a tool compiles (a source FMU).
    annotation : dict
        Attributes of the ``<Design>`` element of the srwnn tool annotation (fingerprint,
        name, the metadata file).

    Returns
    -------
    str
    """
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": model_name, "guid": guid,
        "description": description, "generationTool": generation_tool,
        "variableNamingConvention": "flat", "numberOfEventIndicators": "0",
    })
    cs = ET.SubElement(root, "CoSimulation", {
        "modelIdentifier": MODEL_IDENTIFIER[layout.kind], "needsExecutionTool": "false",
        "canHandleVariableCommunicationStepSize": "false", "canInterpolateInputs": "false",
        "maxOutputDerivativeOrder": "0", "canRunAsynchronuously": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false",
        "canNotUseMemoryManagementFunctions": "false", "canGetAndSetFMUstate": "true",
        "canSerializeFMUstate": "false", "providesDirectionalDerivative": "false",
    })
    files = ET.SubElement(cs, "SourceFiles")
    for name in source_files:
        ET.SubElement(files, "File", {"name": name})
    add_common(root, layout, period=period, stop_time=stop_time)
    vendor = ET.SubElement(root, "VendorAnnotations")
    tool = ET.SubElement(vendor, "Tool", {"name": "srwnn"})
    ET.SubElement(tool, "Design", dict(annotation))
    mv = ET.SubElement(root, "ModelVariables")
    for v in layout.variables:
        sv = ET.SubElement(mv, "ScalarVariable", variable_attributes(v))
        real: dict[str, str] = {}
        if v.unit is not None:
            real["unit"] = v.unit
        if v.start is not None:
            real["start"] = real_text(v.start)
        ET.SubElement(sv, "Real", real)
    ms = ET.SubElement(root, "ModelStructure")
    first_in, n_in = layout.blocks["IN"]
    inputs = " ".join(str(first_in + i + 1) for i in range(n_in))  # 1-based indices
    outs = ET.SubElement(ms, "Outputs")
    init = ET.SubElement(ms, "InitialUnknowns")
    first_out, n_out = layout.blocks["OUT"]
    for i in range(n_out):
        index = str(first_out + i + 1)
        # delta depends on the inputs at the same communication point (direct feedthrough);
        # the closed loop's outputs depend on no input at all.
        ET.SubElement(outs, "Unknown", {"index": index, "dependencies": inputs})
        ET.SubElement(init, "Unknown", {"index": index})
    return xml_text(root)
