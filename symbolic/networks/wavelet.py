"""The self-recurrent wavelet neural network (SRWNN) of eqs. (6)-(9), as CasADi graphs.

The network has ``N_i`` inputs and ``N_w`` wavelets, each wavelet a product of ``N_i`` mother
wavelets ``phi(z) = -z exp(-z^2/2)`` with a self-feedback loop:

    u_jk = x_k + theta_jk * phi_jk(n-1)                  eq. (7)
    z_jk = (u_jk - m_jk) / d_jk,  Phi_j = prod_k phi(z_jk)  eq. (6)
    y    = sum_j w_j Phi_j + sum_k a_k x_k               eq. (8)

The memory ``mem`` holds the previous wavelet outputs ``phi_jk(n-1)`` (``N_w * N_i`` values,
j-major, k-minor, zero at start). The parameter vector ``A`` is ordered exactly as eq. (9):
``a_1..a_Ni``, then ``m_11..m_1Ni, m_21..`` (j-major, k-minor), then ``d`` and ``theta`` in
the same way, then ``w_1..w_Nw``.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from srwnn.symbolic.validate import require_count

#: How dOmega_hat/dA_hat is formed: the paper's truncated gradient (memory held), or the
#: recurrent one (real-time recurrent learning, the memory's sensitivity carried).
GRADIENT_MODES = ("truncated", "recurrent")

#: Largest number of wavelets a design may have: the generated C grows linearly and the
#: compile at N_w = 64 takes about 4 s; past this a typo (``--wavelets 100000``) would hang.
MAX_WAVELETS = 256


@dataclass(frozen=True)
class ParameterLayout:
    """Where each named group of the SRWNN parameter vector ``A`` sits (eq. 9).

    Parameters
    ----------
    n_inputs : int
        Number of inputs N_i >= 1.
    n_wavelets : int
        Number of wavelets N_w >= 1.
    """

    n_inputs: int
    n_wavelets: int

    def __post_init__(self) -> None:
        require_count("n_inputs", self.n_inputs)
        require_count("n_wavelets", self.n_wavelets)

    @property
    def n_pairs(self) -> int:
        """Number of (wavelet, input) pairs ``N_w * N_i``: the length of m, d, theta, mem."""
        return self.n_inputs * self.n_wavelets

    @property
    def size(self) -> int:
        """Length of ``A``: ``3 N_w N_i + N_w + N_i``."""
        return 3 * self.n_pairs + self.n_wavelets + self.n_inputs

    @property
    def slices(self) -> dict[str, slice]:
        """The slice of ``A`` holding each group, in the order of eq. (9)."""
        ni, nq = self.n_inputs, self.n_pairs
        return {
            "a": slice(0, ni),
            "m": slice(ni, ni + nq),
            "d": slice(ni + nq, ni + 2 * nq),
            "theta": slice(ni + 2 * nq, ni + 3 * nq),
            "w": slice(ni + 3 * nq, self.size),
        }

    def names(self) -> list[str]:
        """Human-readable name of each entry of ``A`` (``a_1``, ``m_11``, ..., ``w_Nw``)."""
        out = [f"a_{k + 1}" for k in range(self.n_inputs)]
        for group in ("m", "d", "theta"):
            out += [
                f"{group}_{j + 1}{k + 1}"
                for j in range(self.n_wavelets)
                for k in range(self.n_inputs)
            ]
        out += [f"w_{j + 1}" for j in range(self.n_wavelets)]
        return out

    def unpack(self, A: object) -> dict[str, object]:
        """Split ``A`` into its named views.

        Parameters
        ----------
        A : casadi.SX, casadi.MX or array_like
            Vector of length :attr:`size`.

        Returns
        -------
        dict
            ``a`` (N_i), ``w`` (N_w) as vectors; ``m``, ``d``, ``theta`` as
            ``(N_w, N_i)`` matrices (rows are wavelets) for NumPy input, or as j-major
            vectors for CasADi input.

        Raises
        ------
        ValueError
            If ``A`` has the wrong length.
        """
        if isinstance(A, (ca.SX, ca.MX, ca.DM)):
            if A.numel() != self.size:
                raise ValueError(f"A must have length {self.size}, got {A.numel()}")
            return {key: A[sl] for key, sl in self.slices.items()}
        arr = np.asarray(A, dtype=float).reshape(-1)
        if arr.size != self.size:
            raise ValueError(f"A must have length {self.size}, got {arr.size}")
        shape = (self.n_wavelets, self.n_inputs)
        out: dict[str, object] = {}
        for key, sl in self.slices.items():
            view = arr[sl].copy()
            out[key] = view.reshape(shape) if key in ("m", "d", "theta") else view
        return out

    def pack(self, *, a: object, m: object, d: object, theta: object, w: object) -> np.ndarray:
        """Assemble ``A`` from its named groups (the inverse of :meth:`unpack`).

        Raises
        ------
        ValueError
            If a group has the wrong number of entries; the message names the group.
        """
        parts = {"a": a, "m": m, "d": d, "theta": theta, "w": w}
        out = np.empty(self.size)
        for key, sl in self.slices.items():
            val = np.asarray(parts[key], dtype=float).reshape(-1)
            expected = sl.stop - sl.start
            if val.size != expected:
                raise ValueError(f"{key} must have {expected} entries, got {val.size}")
            out[sl] = val
        return out


#: Lower end of the dilation draw: ``d_jk ~ U[D_MIN, 1]``. Section IV only says ``d_jk > 0``;
#: keeping d away from 0 avoids a near-singular first wavelet (docs/paper-notes.md).
D_MIN = 0.1


def draw_initial_weights(
    layout: ParameterLayout, rng: np.random.Generator | int | None = None, d_min: float = D_MIN
) -> np.ndarray:
    """Draw an initial parameter vector ``A`` (eq. 9 order).

    ``a``, ``m``, ``w`` are uniform in [-1, 1]; ``d`` is uniform in [d_min, 1] (the paper's
    "but d_jk > 0"); ``theta`` is 0 ("no feedback units initially").

    Parameters
    ----------
    layout : ParameterLayout
    rng : numpy.random.Generator or int, optional
        Generator or seed; ``numpy.random.default_rng(rng)`` is used for an int or None.
    d_min : float
        Lower bound of the dilation draw, in (0, 1).

    Returns
    -------
    numpy.ndarray
        Vector of length ``layout.size``.
    """
    if not 0.0 < d_min < 1.0:
        raise ValueError(f"d_min must lie in (0, 1), got {d_min!r}")
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    nq = layout.n_pairs
    return layout.pack(
        a=gen.uniform(-1.0, 1.0, layout.n_inputs),
        m=gen.uniform(-1.0, 1.0, nq),
        d=gen.uniform(d_min, 1.0, nq),
        theta=np.zeros(nq),
        w=gen.uniform(-1.0, 1.0, layout.n_wavelets),
    )


def mother_wavelet(z: object) -> object:
    """First derivative of a Gaussian, ``phi(z) = -z exp(-z^2/2)`` (Section II.2)."""
    return -z * ca.exp(-(z**2) / 2)


def srwnn_expressions(
    x: ca.SX, mem: ca.SX, A: ca.SX, layout: ParameterLayout
) -> tuple[ca.SX, ca.SX]:
    """Build the SRWNN output and next memory, eqs. (6)-(8).

    Parameters
    ----------
    x : casadi.SX
        Inputs, length N_i.
    mem : casadi.SX
        Previous wavelet outputs ``phi_jk(n-1)``, length N_w N_i, j-major.
    A : casadi.SX
        Parameters in the order of eq. (9).
    layout : ParameterLayout

    Returns
    -------
    y : casadi.SX
        Network output (scalar), eq. (8).
    mem_next : casadi.SX
        This step's wavelet outputs ``phi(z_jk)``, to be fed back at the next step.
    """
    p = layout.unpack(A)
    ni, nw = layout.n_inputs, layout.n_wavelets
    y = ca.dot(p["a"], x)
    phis = []
    for j in range(nw):
        Phi_j = 1
        for k in range(ni):
            q = j * ni + k
            u_jk = x[k] + p["theta"][q] * mem[q]  # eq. (7)
            z_jk = (u_jk - p["m"][q]) / p["d"][q]  # eq. (6)
            phi_jk = mother_wavelet(z_jk)
            phis.append(phi_jk)
            Phi_j = Phi_j * phi_jk
        y = y + p["w"][j] * Phi_j  # eq. (8)
    return y, ca.vertcat(*phis)


def srwnn_function(
    n_inputs: int, n_wavelets: int, gradient: str = "truncated"
) -> ca.Function:
    """Return the SRWNN of eqs. (6)-(9) with its parameter gradient as a CasADi Function.

    Parameters
    ----------
    n_inputs : int
        Number of inputs N_i >= 1.
    n_wavelets : int
        Number of wavelets N_w >= 1.
    gradient : {"truncated", "recurrent"}
        ``"truncated"``: ``dy_dA`` is the partial derivative with the memory held constant,
        the paper's gradient, exact within one sample. ``"recurrent"``: the total derivative
        through the self-feedback loop (real-time recurrent learning); the sensitivity of the
        memory to ``A`` is carried as extra state.

    Returns
    -------
    casadi.Function
        ``"truncated"``: ``(x, mem, A) -> (y, mem_next, dy_dA)``.

        ``"recurrent"``: ``(x, mem, A, dmem_dA) -> (y, mem_next, dy_dA, dmem_next_dA)``,
        where ``dmem_dA`` is the ``(N_w N_i, n_A)`` Jacobian of the memory with respect to
        ``A`` (zero at start, like the memory) and ``dmem_next_dA`` its value for the next
        step. Then ``dy_dA = dy/dA + dy/dmem @ dmem_dA``.

        ``x`` has N_i rows, ``mem`` N_w N_i, ``A`` and ``dy_dA`` n_A = 3 N_w N_i + N_w + N_i
        (``dy_dA`` is a column).

    Raises
    ------
    ValueError
        If a size is < 1 or the gradient mode is unknown.
    """
    layout = ParameterLayout(n_inputs, n_wavelets)
    if gradient not in GRADIENT_MODES:
        raise ValueError(f"gradient must be one of {GRADIENT_MODES}, got {gradient!r}")
    x = ca.SX.sym("x", n_inputs)
    mem = ca.SX.sym("mem", layout.n_pairs)
    A = ca.SX.sym("A", layout.size)
    y, mem_next = srwnn_expressions(x, mem, A, layout)
    if gradient == "truncated":
        dy_dA = ca.jacobian(y, A).T
        return ca.Function(
            "srwnn", [x, mem, A], [y, mem_next, dy_dA],
            ["x", "mem", "A"], ["y", "mem_next", "dy_dA"],
        )
    S = ca.SX.sym("dmem_dA", layout.n_pairs, layout.size)
    dy_dA, S_next = recurrent_sensitivity(y, mem_next, mem, A, S)
    return ca.Function(
        "srwnn_recurrent", [x, mem, A, S], [y, mem_next, dy_dA, S_next],
        ["x", "mem", "A", "dmem_dA"], ["y", "mem_next", "dy_dA", "dmem_next_dA"],
    )


def recurrent_sensitivity(
    y: ca.SX, mem_next: ca.SX, mem: ca.SX, A: ca.SX, S: ca.SX
) -> tuple[ca.SX, ca.SX]:
    """Chain the memory sensitivity ``S = dmem/dA`` through one step (RTRL).

    Returns
    -------
    dy_dA : casadi.SX
        Total derivative of ``y`` (column), ``dy/dA + dy/dmem S``.
    S_next : casadi.SX
        ``dmem_next/dA + dmem_next/dmem S``.
    """
    dy_dA = (ca.jacobian(y, A) + ca.mtimes(ca.jacobian(y, mem), S)).T
    S_next = ca.jacobian(mem_next, A) + ca.mtimes(ca.jacobian(mem_next, mem), S)
    return dy_dA, S_next
