"""FMI co-simulation FMUs of a design: the controller, or the sampled closed loop.

``model_description`` holds the variable table and ``modelDescription.xml``; ``sources`` the
FMI 2.0 wrapper around the generated controller (numeric/codegen) and its configuration;
``build`` compiles the linux64 binary and writes the archive, with the design's
fingerprint in its metadata.
The names load their module on first use, so importing one module of the room does not
import the others.
"""

from srwnn.symbolic.lazy import lazy_exports

#: Public name -> the module of this room that holds it.
_PUBLIC = {
    "FMUExport": "srwnn.numeric.fmu.build",
    "export_fmu": "srwnn.numeric.fmu.build",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, _PUBLIC)
