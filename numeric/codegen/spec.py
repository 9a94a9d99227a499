"""What one C package is rendered from, built from a design or read back from its manifest.

A :class:`PackageSpec` holds the two CasADi Functions the C comes from (the controller step
and the closed-loop sample), what the header records of the design (:class:`SourceInfo`)
and the few numbers of the example program (seed, initial state, sample count).
:func:`render_package` turns it into every file's text. ``srwnn codegen`` builds the spec
from a design (:func:`spec_from_design`); the manifest carries the Functions as
``Function.serialize()`` text (:func:`encode_graph`), so ``srwnn check-package`` rebuilds the
same spec from the manifest alone (:func:`srwnn.numeric.codegen.manifest.spec_from_manifest`)
and regenerates the C of any design, a user's own included, without rebuilding the design.
"""

from __future__ import annotations

import base64
import binascii
import json
import zlib
from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.numeric.codegen.embedded import N_ROLL, TARGET_FILES
from srwnn.numeric.codegen.input_range import INPUT_MAX, check_input_max, range_fields
from srwnn.numeric.codegen.precision import C_TYPE, check_precision
from srwnn.numeric.codegen.sources import (
    BASENAME,
    PACKAGE_FILES,
    SourceInfo,
    controller_graphs,
    source_hash,
    source_info,
    sources_from_graphs,
    template,
)
from srwnn.numeric.simulate.rollout import LOG_FIELDS
from srwnn.numeric.simulate.run import check_samples, initial_state
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.scenarios.catalog import Scenario, as_scenario
from srwnn.symbolic.validate import require_count

#: How the manifest stores a serialized Function: zlib-compressed, then base64 (the raw
#: ``serialize()`` text is about 9x larger).
GRAPH_ENCODING = "zlib+base64"
#: Largest decompressed graph accepted from a manifest (a zip bomb stops here).
MAX_GRAPH_BYTES = 256 * 2**20
#: What ``make`` builds in the package folder (the Makefile's ``clean`` list).
HOST_PRODUCTS = ("example_main", f"lib{BASENAME}.so", f"lib{BASENAME}.a", f"{BASENAME}.o")
#: What the Cortex-M4 rules build in it.
TARGET_PRODUCTS = (f"{BASENAME}_cm4.o", f"{BASENAME}_cm4.su", "target_main.elf",
                   "target_main_host")


def encode_text(text: str) -> str:
    """``text`` compressed for the manifest (:data:`GRAPH_ENCODING`)."""
    return base64.b64encode(zlib.compress(text.encode(), 9)).decode("ascii")


def encode_graph(f: ca.Function) -> str:
    """``f.serialize()`` compressed for the manifest (:data:`GRAPH_ENCODING`)."""
    return encode_text(f.serialize())


def graph_text(encoded: object, what: str) -> str:
    """The ``serialize()`` text of an encoded graph.

    Raises
    ------
    ValueError
        Naming ``what``: not base64 of zlib data, larger than :data:`MAX_GRAPH_BYTES`, or not
        ASCII.
    """
    if not isinstance(encoded, str):
        raise ValueError(f"manifest field {what!r} must be a string, got "
                         f"{type(encoded).__name__}")
    try:
        raw = base64.b64decode(encoded.encode("ascii"), validate=True)
        inflate = zlib.decompressobj()
        text = inflate.decompress(raw, MAX_GRAPH_BYTES)
        if inflate.unconsumed_tail:
            raise ValueError(f"decompresses to more than {MAX_GRAPH_BYTES} bytes")
        return text.decode("ascii")
    except (binascii.Error, zlib.error, UnicodeError, ValueError) as exc:
        raise ValueError(f"manifest field {what!r} is not a {GRAPH_ENCODING} CasADi graph "
                         f"({exc})") from None


def decode_graph(encoded: object, what: str) -> ca.Function:
    """The Function of an encoded graph (``casadi.Function.deserialize``).

    Raises
    ------
    ValueError
        Naming ``what``, if the text is not a serialized Function.
    """
    text = graph_text(encoded, what)
    try:
        return ca.Function.deserialize(text)
    except RuntimeError as exc:
        raise ValueError(f"manifest field {what!r}: CasADi cannot deserialize it "
                         f"({str(exc).splitlines()[0][:120]})") from None


def graph_digest(step_text: str, sample_text: str) -> str:
    """SHA-256 of the ``serialize()`` texts of the step and the sample (``graph_sha256``):
    the same two-text digest as the sources' (:func:`source_hash`)."""
    return source_hash(step_text, sample_text)


@dataclass(frozen=True)
class PackageSpec:
    """Everything the files of a package are rendered from.

    Attributes
    ----------
    step, sample : casadi.Function
        The controller step and the closed-loop sample (CSE on), as generated.
    info : SourceInfo
        What the header records of the design.
    precision : {"double", "single"}
    target : {None, "cortex-m4"}
    seed : int
        Seed of the initial weights of ``example_main.c``.
    z0 : tuple of float
        ``example_main.c``'s initial closed-loop state (the weights of ``seed``).
    n_steps : int
        Samples of ``example_main.c``'s run (the scenario's horizon over T).
    input_max : float
        The input range of ``srwnn_step``.
    """

    step: ca.Function
    sample: ca.Function
    info: SourceInfo
    precision: str
    target: str | None
    seed: int
    z0: tuple[float, ...]
    n_steps: int
    input_max: float = INPUT_MAX

    @property
    def files(self) -> list[str]:
        """The names of the generated files, in the order they are written."""
        return [*PACKAGE_FILES, *(TARGET_FILES if self.target else ())]

    @property
    def graph_sha256(self) -> str:
        """:func:`graph_digest` of the two Functions."""
        return graph_digest(self.step.serialize(), self.sample.serialize())


def spec_from_design(design: Design, scenario: Scenario | None = None, *, seed: int = 0,
                     precision: str = "double", target: str | None = None,
                     input_max: float = INPUT_MAX, A0: object | None = None) -> PackageSpec:
    """The :class:`PackageSpec` of ``design`` in ``scenario`` (the paper's by default).

    ``z0`` starts from the network's draw for ``seed`` (``design.approximator.init``), or
    from ``A0`` if given (a design rebuilt from its serialized text has no draw but the
    SRWNN's: ``check-package`` then passes the weights the manifest records).

    Raises
    ------
    ValueError
        Not a Design, a scenario that is not a Scenario, a bad seed or ``input_max``, or a
        network without an initial draw and no ``A0``.
    """
    design = require_design(design)
    precision = check_precision(precision)
    scenario = as_scenario(scenario)
    n_steps = require_count("n_steps", check_samples(scenario, design.params.T))
    step, sample = controller_graphs(design, scenario)
    z0, _ = initial_state(design, scenario, int(seed), A0=A0)
    return PackageSpec(step=step, sample=sample, info=source_info(design, scenario),
                       precision=precision, target=target, seed=int(seed),
                       z0=tuple(float(v) for v in np.asarray(z0, dtype=float).ravel()),
                       n_steps=n_steps, input_max=check_input_max(input_max, precision))


def carried_design(design: Design) -> Design:
    """The design as a package's manifest carries it: ``Design.deserialize(design.serialize())``.

    The same graphs and fingerprint; the SRWNN's initial-weight draw is rebuilt from its
    options, a user network's is Python code the text does not hold (``init`` is None). The
    certificate is computed on it, so that ``srwnn check-package`` reproduces every figure
    from the manifest alone.

    Raises
    ------
    ValueError
        Not a Design, or one ``Design.deserialize`` cannot rebuild with the same fingerprint.
    """
    return Design.deserialize(require_design(design).serialize())


def _hex_array(values: tuple[float, ...], precision: str) -> str:
    # Hex floats (C99) are exact, so example_main starts from bit-identical weights (in
    # single precision: from the weights rounded to float, with the f suffix).
    if precision == "single":
        return ",\n  ".join(float(np.float32(v)).hex() + "f" for v in values)
    return ",\n  ".join(float(v).hex() for v in values)


def render_package(spec: PackageSpec) -> tuple[dict[str, str], str, dict[str, int], str]:
    """Every generated file's text (the README without its measured sections).

    Returns
    -------
    (texts, source_hash, sizes, sample_graph)
    """
    source, header, sizes, graph = sources_from_graphs(spec.step, spec.sample, spec.info,
                                                       spec.precision, spec.input_max)
    T = float(spec.info.params["T"])
    fields: dict[str, object] = {
        "Z0": _hex_array(spec.z0, spec.precision), "PRECISION": spec.precision,
        "REAL": C_TYPE[spec.precision], "N_STEPS": spec.n_steps, "T_HEX": T.hex(),
        "N_ROLL": N_ROLL, "T": repr(T), "SEED": spec.seed, "N_W": spec.info.n_wavelets,
        "BASENAME": BASENAME, "PARAMS": json.dumps(spec.info.params),
        "DESIGN": json.dumps(spec.info.design),
        "SCENARIO": json.dumps(spec.info.scenario), "LOG_FIELDS": ", ".join(LOG_FIELDS),
        "CASADI_VERSION": ca.__version__, "SAMPLE_GRAPH": graph,
        "CLEAN": " ".join((*HOST_PRODUCTS, *(TARGET_PRODUCTS if spec.target else ()))),
        **sizes, **range_fields(spec.precision, spec.input_max, spec.info.delta_max),
    }
    fields.update(_target_fields(spec.target, fields))
    texts = {
        f"{BASENAME}.c": source,
        f"{BASENAME}.h": header,
        "example_main.c": template("example_main.c.tmpl").substitute(fields),
        "Makefile": template("Makefile.tmpl").substitute(fields),
        "README.md": template("README.md.tmpl").substitute(fields),
    }
    if spec.target is not None:
        for name in TARGET_FILES:
            texts[name] = template(name + ".tmpl").substitute(fields)
    return texts, source_hash(source, header), sizes, graph


def _target_fields(target: str | None, fields: dict[str, object]) -> dict[str, object]:
    if target is None:
        return dict.fromkeys(("TARGET_HELP", "TARGET_RULES", "TARGET_PHONY"), "")
    return {
        "TARGET_HELP": "\n# Cortex-M4F: cortex-m4 (object + QEMU program), size, qemu, "
                       "target_main_host.",
        "TARGET_RULES": template("Makefile_cm4.tmpl").substitute(fields),
        "TARGET_PHONY": " cortex-m4 size qemu",
    }
