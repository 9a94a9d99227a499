"""The FMI 3.0 ``modelDescription.xml`` and ``sources/buildDescription.xml`` of an FMU.

The same variable table as FMI 2.0 (:func:`srwnn.numeric.fmu.model_description.fmu_layout`),
written as FMI 3.0 ``Float64`` scalars plus the independent variable ``time`` that FMI 3.0
requires (value reference ``len(layout.variables)``). Dependencies are value references in
FMI 3.0 (indices in FMI 2.0).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from srwnn.numeric.fmu.model_description import (
    MODEL_IDENTIFIER,
    FMULayout,
    add_common,
    real_text,
    variable_attributes,
    xml_text,
)


def model_description_xml3(layout: FMULayout, *, token: str, model_name: str,
                           description: str, generation_tool: str, period: float,
                           stop_time: float, annotation: dict[str, str]) -> str:
    """``modelDescription.xml`` (FMI 3.0, co-simulation) of ``layout``.

    Parameters
    ----------
    layout : FMULayout
    token : str
        The instantiation token.
    model_name, description, generation_tool : str
    period, stop_time : float
        The default experiment's step size (the sample period) and stop time.
    annotation : dict
        Attributes of the ``<Design>`` element of the ``org.srwnn`` annotation.

    Returns
    -------
    str
    """
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "3.0", "modelName": model_name, "instantiationToken": token,
        "description": description, "generationTool": generation_tool,
        "variableNamingConvention": "flat",
    })
    ET.SubElement(root, "CoSimulation", {
        "modelIdentifier": MODEL_IDENTIFIER[layout.kind], "needsExecutionTool": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false", "canGetAndSetFMUState": "true",
        "canSerializeFMUState": "false", "providesDirectionalDerivatives": "false",
        "providesAdjointDerivatives": "false", "providesPerElementDependencies": "false",
        "canHandleVariableCommunicationStepSize": "false",
        "fixedInternalStepSize": repr(float(period)), "maxOutputDerivativeOrder": "0",
        "providesIntermediateUpdate": "false", "mightReturnEarlyFromDoStep": "false",
        "canReturnEarlyAfterIntermediateUpdate": "false", "hasEventMode": "false",
        "providesEvaluateDiscreteStates": "false",
    })
    add_common(root, layout, period=period, stop_time=stop_time)
    mv = ET.SubElement(root, "ModelVariables")
    ET.SubElement(mv, "Float64", {
        "name": "time", "valueReference": str(len(layout.variables)),
        "causality": "independent", "variability": "continuous", "unit": "s",
        "description": "simulation time: the communication point t_n"})
    for v in layout.variables:
        attrs = variable_attributes(v)
        if v.unit is not None:
            attrs["unit"] = v.unit
        if v.start is not None:
            attrs["start"] = real_text(v.start)
        ET.SubElement(mv, "Float64", attrs)
    ms = ET.SubElement(root, "ModelStructure")
    first_in, n_in = layout.blocks["IN"]
    inputs = " ".join(str(first_in + i) for i in range(n_in))  # value references
    first_out, n_out = layout.blocks["OUT"]
    for i in range(n_out):
        # delta depends on the inputs at the same communication point (direct feedthrough)
        ET.SubElement(ms, "Output", {"valueReference": str(first_out + i),
                                     "dependencies": inputs})
    for i in range(n_out):
        ET.SubElement(ms, "InitialUnknown", {"valueReference": str(first_out + i)})
    notes = ET.SubElement(root, "Annotations")  # last in FMI 3.0
    note = ET.SubElement(notes, "Annotation", {"type": "org.srwnn"})
    ET.SubElement(note, "Design", dict(annotation))
    return xml_text(root)


def build_description_xml(identifier: str, c_files: tuple[str, ...]) -> str:
    """``sources/buildDescription.xml``: how a tool compiles the source FMU (C99, libm)."""
    root = ET.Element("fmiBuildDescription", {"fmiVersion": "3.0"})
    config = ET.SubElement(root, "BuildConfiguration", {"modelIdentifier": identifier})
    files = ET.SubElement(config, "SourceFileSet", {"language": "C99"})
    for name in c_files:
        ET.SubElement(files, "SourceFile", {"name": name})
    ET.SubElement(config, "Library", {"name": "m"})
    return xml_text(root)
