"""The C controller: code generation (sources), the package and its files, single
precision, compilation, loading, and the Cortex-M4 target.

This room's package is also a contract path (issue 8): ``from srwnn.numeric.codegen import
generate_c_package`` works.
The names load their module on first use, so importing one module of the room does not
import the others (and no import cycle runs through this file).
"""

from srwnn.symbolic.lazy import lazy_exports

#: Public name -> the module of this room that holds it.
_PUBLIC = {
    "generate_c_package": "srwnn.numeric.codegen.package",
    "generate_sources": "srwnn.numeric.codegen.sources",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, _PUBLIC)
