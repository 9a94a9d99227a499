"""Backstepping baselines as Designs: no network, the WNN (theta = 0), a Gaussian RBF network.

Each keeps the paper's law (eq. 24), its robust term and the Table 1 gains of the design it
is built from; only the network changes, and the adaptation laws come from the same
derivation (:func:`srwnn.symbolic.law_derivation.derive_adaptation_laws` of V3, eq. 27).

* :func:`no_network_design`: ``Omega_hat = 0`` (an approximator whose output is 0) and
  ``lambda1 = 0``; the robust term still adapts with lambda2.
* :func:`wnn_design`: the wavelet network of eqs. (6)-(8) with the self-feedback weights
  held at 0 (``u_jk = x_k``): theta is not a weight, so it is neither drawn nor adapted.
  Its initial a, m, d, w are the SRWNN's draw for the same seed with theta dropped.
* :func:`rbf_design`: ``Omega_hat = sum_j w_j exp(-1/2 sum_k ((x_k - c_jk) / s_k)^2)``,
  adaptive in the output weights ``w`` only (linear in the parameters, the classical adaptive
  RBF backstepping design), ``w(0) = 0``. Rule for the centres: a ``5 x 5`` grid over the box
  of the input map (:meth:`srwnn.symbolic.networks.inputs.InputMap.box`, the reference envelope),
  widths ``s_k`` = the grid spacing along input k. Same inputs as the SRWNN it replaces.

The three are Designs, so they run through ``srwnn.numeric.simulate.run.simulate`` and export
to C through ``srwnn.numeric.codegen.sources`` like the paper's.
"""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from srwnn.symbolic.design import Design
from srwnn.symbolic.networks.approximator import Approximator, heading_inputs
from srwnn.symbolic.networks.wavelet import (
    ParameterLayout,
    draw_initial_weights,
    srwnn_expressions,
)
from srwnn.symbolic.plants.model import N_HEADING

#: RBF centres per input axis (the grid is RBF_GRID ** 2).
RBF_GRID = 5


@functools.cache
def zero_approximator() -> Approximator:
    """A network whose output is 0: one dummy weight (the derivation needs a weight to solve
    for; its law comes out as 0), no memory."""
    x = ca.SX.sym("x", N_HEADING)
    mem = ca.SX.sym("mem", 0)
    A = ca.SX.sym("A", 1)
    f = ca.Function("zero_network", [x, mem, A], [ca.SX(0), ca.SX(0, 1), ca.SX.zeros(1)],
                    ["x", "mem", "A"], ["y", "mem_next", "dy_dA"])
    return Approximator(f, init=lambda rng: np.zeros(1), name="none (Omega_hat = 0)")


def wnn_layout(n_wavelets: int) -> tuple[ParameterLayout, np.ndarray]:
    """The SRWNN layout on 2 inputs and the mask of its non-theta entries (the WNN's A)."""
    layout = ParameterLayout(N_HEADING, n_wavelets)
    keep = np.ones(layout.size, dtype=bool)
    keep[layout.slices["theta"]] = False
    return layout, keep


@functools.cache
def wnn_approximator(n_wavelets: int = 1) -> Approximator:
    """The wavelet network of eqs. (6)-(8) with theta = 0 (no self-feedback), static."""
    layout, keep = wnn_layout(n_wavelets)
    x = ca.SX.sym("x", N_HEADING)
    mem = ca.SX.sym("mem", 0)
    A = ca.SX.sym("A", int(keep.sum()))
    full, j = [], 0
    for k in keep:  # theta entries are the constant 0
        full.append(A[j] if k else ca.SX(0))
        j += int(k)
    y, _ = srwnn_expressions(x, ca.SX.zeros(layout.n_pairs), ca.vertcat(*full), layout)
    f = ca.Function("wnn", [x, mem, A], [y, ca.SX(0, 1), ca.jacobian(y, A).T],
                    ["x", "mem", "A"], ["y", "mem_next", "dy_dA"])

    def init(rng: np.random.Generator) -> np.ndarray:
        return draw_initial_weights(layout, rng)[keep]  # the SRWNN's draw, theta dropped

    return Approximator(f, init=init, name=f"WNN (theta = 0, N_w = {n_wavelets})")


def rbf_centres(box: tuple[tuple[float, float], ...], grid: int = RBF_GRID
                ) -> tuple[np.ndarray, np.ndarray]:
    """Centres (``grid^2 x 2``) and widths (2) of the RBF rule over ``box``.

    Raises
    ------
    ValueError
        If ``box`` is not two finite intervals of positive length, or ``grid < 2``.
    """
    arr = np.asarray(box, dtype=float)
    if arr.shape != (N_HEADING, 2) or not np.all(np.isfinite(arr)) or np.any(
            arr[:, 1] <= arr[:, 0]):
        raise ValueError(f"box must be two finite intervals (lo < hi), got {box!r}")
    if isinstance(grid, bool) or not isinstance(grid, int) or grid < 2:
        raise ValueError(f"grid must be an integer >= 2, got {grid!r}")
    axes = [np.linspace(lo, hi, grid) for lo, hi in arr]
    c0, c1 = np.meshgrid(*axes, indexing="ij")
    widths = (arr[:, 1] - arr[:, 0]) / (grid - 1)
    return np.column_stack([c0.ravel(), c1.ravel()]), widths


def rbf_approximator(box: tuple[tuple[float, float], ...], inputs: object = heading_inputs,
                     grid: int = RBF_GRID, label: str = "") -> Approximator:
    """A Gaussian RBF network on the :func:`rbf_centres` of ``box``, weights ``w(0) = 0``."""
    centres, widths = rbf_centres(box, grid)
    x = ca.SX.sym("x", N_HEADING)
    mem = ca.SX.sym("mem", 0)
    w = ca.SX.sym("w", centres.shape[0])
    basis = ca.vertcat(*[
        ca.exp(-0.5 * sum(((x[k] - c[k]) / widths[k]) ** 2 for k in range(N_HEADING)))
        for c in centres])
    y = ca.dot(w, basis)
    f = ca.Function("rbf", [x, mem, w], [y, ca.SX(0, 1), ca.jacobian(y, w).T],
                    ["x", "mem", "A"], ["y", "mem_next", "dy_dA"])
    n = centres.shape[0]
    return Approximator(f, inputs=inputs, init=lambda rng: np.zeros(n),
                        name=f"Gaussian RBF ({grid}x{grid}{label})")


def no_network_design(design: Design) -> Design:
    """``design`` with ``Omega_hat = 0`` and ``lambda1 = 0`` (plain backstepping + robust term)."""
    return design.replace(approximator=zero_approximator(), lambda1=0.0,
                          name="backstepping (no network)")


def wnn_design(design: Design) -> Design:
    """``design`` with the WNN (theta = 0) of the same N_w and the same inputs."""
    n_wavelets = int(design.approximator.options.get("n_wavelets", 1))
    net = wnn_approximator(n_wavelets)
    return design.replace(approximator=net.replace(inputs=design.approximator.inputs),
                          name="WNN (theta = 0)")


def rbf_design(design: Design, box: tuple[tuple[float, float], ...],
               grid: int = RBF_GRID) -> Design:
    """``design`` with a Gaussian RBF network over ``box`` on the design's inputs."""
    return design.replace(approximator=rbf_approximator(box, design.approximator.inputs, grid),
                          name="adaptive backstepping, RBF")
