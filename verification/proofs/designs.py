"""How the proofs name a design and its weights, and which variants of it they cover.

The paper's SRWNN (``approximator.family == "srwnn"``) has the eq. (9) layout, so its weights
have the paper's names (``a_1``, ``m_11``, ...) and the proofs also cover N_w in {1, 2} and
both gradient modes (:func:`srwnn_variants`); any other network is proved as it is, with its
weights named ``A[i]``. This module is the one place the proofs ask which family a network
is.
"""

from __future__ import annotations

from srwnn.symbolic.design import Design
from srwnn.symbolic.networks.approximator import (
    heading_inputs,
    srwnn_approximator,
    srwnn_parameter_layout,
)

#: Wavelet counts and gradient modes the SRWNN proofs cover.
PROOF_WAVELETS = (1, 2)
PROOF_GRADIENTS = ("truncated", "recurrent")


def is_paper_srwnn(design: Design) -> bool:
    """The SRWNN of eqs. (6)-(9) (the one network with the eq. (9) layout)."""
    return design.approximator.family == "srwnn"


def design_label(design: Design) -> str:
    """How a design is named in the proofs' results (the paper's wording for its design)."""
    net, plant = design.approximator, design.plant
    if is_paper_srwnn(design) and plant.kind == "remus-yaw":
        return (f"N_w = {srwnn_parameter_layout(net).n_wavelets}, {net.gradient} gradient, "
                f"{plant.options['split']} split{_map_suffix(net)}")
    chart = (" (on |E1| < pi, where the wrapped heading error is E1)"
             if plant.wrap_heading else "")
    mode = f", {net.gradient} gradient" if is_paper_srwnn(design) else ""
    return f"{net.name}{mode} on {plant.name}{chart}"


def _map_suffix(net: object) -> str:
    """``", inputs (r, delta_prev)"`` of an SRWNN fed another input map, else ``""``."""
    if net.inputs is heading_inputs:
        return ""
    own = srwnn_approximator(srwnn_parameter_layout(net).n_wavelets).name
    return net.name[len(own):] if net.name.startswith(own) else f" ({net.name})"


def weight_names(design: Design) -> list[str]:
    """Names of the entries of A: eq. (9)'s for the SRWNN, ``A[i]`` for another network."""
    net = design.approximator
    if is_paper_srwnn(design):
        return srwnn_parameter_layout(net).names()
    return [f"A[{i}]" for i in range(net.n_A)]


def srwnn_variant(design: Design, n_wavelets: int, gradient: str) -> Design:
    """``design`` with the SRWNN of ``n_wavelets`` and ``gradient`` (its input map kept)."""
    net = design.approximator
    variant = srwnn_approximator(n_wavelets, gradient, net.n_inputs)
    if net.inputs is not heading_inputs:
        # the map's part of the name goes along: a result names the network it proved
        variant = variant.replace(inputs=net.inputs, name=variant.name + _map_suffix(net))
    return design.replace(approximator=variant)


def srwnn_variants(design: Design, wavelets: tuple[int, ...] = PROOF_WAVELETS,
                   gradients: tuple[str, ...] = PROOF_GRADIENTS) -> list[Design]:
    """The SRWNN at every (N_w, gradient) of ``wavelets x gradients``; another network: the
    design itself."""
    if not is_paper_srwnn(design):
        return [design]
    return [srwnn_variant(design, nw, grad) for nw in wavelets for grad in gradients]


__all__ = ["PROOF_GRADIENTS", "PROOF_WAVELETS", "design_label", "is_paper_srwnn",
           "srwnn_variant", "srwnn_variants", "weight_names"]
