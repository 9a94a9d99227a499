"""What the rounding analysis may assume about values, read off the step graph's structure.

:func:`range_hints` finds proved ranges of instruction results (the wavelet memory, eq. 24's
boundary layer) and the wavelet products whose error
:func:`srwnn.verification.certificates.rounding_affine.wavelet_error` bounds by the mean value
theorem instead of interval magnitudes. Each pattern is checked on the graph itself (the
chain of the exponent is rebuilt and compared with the mother wavelet), so a graph that does
not match gets no hint.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from srwnn.symbolic.design import Design
from srwnn.symbolic.networks.wavelet import mother_wavelet
from srwnn.verification.certificates import affine as aa
from srwnn.verification.certificates.weight_sets import srwnn_wavelets, wavelet_maxima


def range_hints(design: Design, f: ca.Function
                 ) -> tuple[dict[int, tuple[float, float]], dict[int, tuple[int, int]]]:
    """Proved ranges of instruction results, read off the graph's structure.

    - the SRWNN's ``mem_next`` entries are values of the mother wavelet, within ``[-phi_max,
      phi_max]`` (:func:`weight_sets.wavelet_maxima`): the instruction that writes each
      (and, through a negation, the product under it);
    - a quotient ``a / (|a| + c)`` with a constant ``c >= 0`` (eq. 24's boundary layer
      ``E2 / (|E2| + beta)``) lies in ``[-1, 1]``.

    Also returns the wavelet products: ``{instruction of z exp(-z^2/2): (operand q holding
    z, number of rounding ops from z to the exponent)}``
    (:func:`srwnn.verification.certificates.rounding_affine.wavelet_error`).
    """
    ops = aa.instruction_ops(f)
    writer: dict[int, int] = {}
    operands: dict[int, tuple[int, ...]] = {}
    hints: dict[int, tuple[float, float]] = {}
    chains: dict[int, tuple[int, int]] = {}
    nw = srwnn_wavelets(design)
    phi = wavelet_maxima(512)["phi"] if nw is not None else None
    out_index = f.name_out().index("mem_next") if "mem_next" in f.name_out() else -1
    for j, op in enumerate(ops):
        o, i = f.instruction_output(j), f.instruction_input(j)
        if op == "output":
            if phi is not None and o[0] == out_index and i[0] in writer:
                w = writer[i[0]]
                hints[w] = (-phi, phi)
                if ops[w] == "neg" and operands.get(w, (-1,))[0] >= 0:
                    m = operands[w][0]
                    hints[m] = (-phi, phi)
                    chain = wavelet_chain(f, ops, operands, m)
                    if chain is not None:
                        chains[m] = chain
            continue
        if op not in ("input", "const"):
            n_in = 2 if op in aa.BINARY_OPS else 1
            operands[j] = tuple(writer.get(i[q], -1) for q in range(n_in))
        if op == "div" and is_boundary_layer(f, ops, operands, operands[j]):
            hints[j] = (-1.0, 1.0)
        writer[o[0]] = j
    return {k: v for k, v in hints.items() if k >= 0}, chains


def wavelet_chain(f: ca.Function, ops: list[str], operands: dict[int, tuple[int, ...]],
                   m: int) -> tuple[int, int] | None:
    """``(q, n)`` if instruction ``m`` is ``z * exp(g(z))`` with ``g`` a chain of ``sq``,
    ``neg``, ``twice`` and products/quotients by constants from the operand ``q`` = z (``n``
    of them round), else ``None``."""
    if ops[m] != "mul" or m not in operands:
        return None
    for q in (0, 1):
        z, e = operands[m][q], operands[m][1 - q]
        if z < 0 or e < 0 or ops[e] != "exp":
            continue
        node, rounding, steps = operands[e][0], 0, []
        while node >= 0 and node != z:
            op = ops[node]
            if op in ("neg", "twice", "sq"):
                steps.append((op, None))
                rounding += op == "sq"
                node = operands[node][0]
            elif op in ("mul", "div"):
                x, y = operands[node]
                if y >= 0 and ops[y] == "const":
                    steps.append((op, f.instruction_constant(y)))
                    node = x
                elif op == "mul" and x >= 0 and ops[x] == "const":
                    steps.append((op, f.instruction_constant(x)))
                    node = y
                else:
                    return None
                rounding += 1
            else:
                return None
        if node == z and rounding > 0 and is_mother_wavelet(steps):
            return q, rounding
    return None


def is_mother_wavelet(steps: list[tuple[str, float | None]]) -> bool:
    """Whether ``z exp(chain(z))`` is ``-phi(z)`` of the mother wavelet (at 41 points)."""
    z = ca.SX.sym("z")
    g = z
    for op, c in reversed(steps):
        g = {"neg": lambda v, c: -v, "twice": lambda v, c: 2 * v, "sq": lambda v, c: v * v,
             "mul": lambda v, c: v * c, "div": lambda v, c: v / c}[op](g, c)
    f = ca.Function("chain", [z], [z * ca.exp(g) + mother_wavelet(z)])
    pts = np.linspace(-8, 8, 41)
    return bool(np.all(np.abs(np.asarray(f.map(41)(pts[None, :]))) < 1e-14))


def is_boundary_layer(f: ca.Function, ops: list[str], operands: dict[int, tuple[int, ...]],
                       num_den: tuple[int, ...]) -> bool:
    """Whether ``num / den`` is ``a / (|a| + c)`` with ``c`` a constant ``>= 0``."""
    num, den = num_den
    if den < 0 or ops[den] != "add":
        return False
    for x, y in (operands[den], operands[den][::-1]):
        if (x >= 0 and y >= 0 and ops[x] == "fabs" and operands[x][0] == num
                and ops[y] == "const" and f.instruction_constant(y) >= 0):
            return True
    return False
