"""A checked evaluation of one controller sample: a non-finite input never becomes a command.

:func:`srwnn.symbolic.controller.controller_step_function` is a CasADi Function: it cannot
raise, and CasADi's ``fmin``/``fmax`` saturation turns a NaN into a rudder limit (before this
module, NaN in any input gave ``delta = -0.5`` with no complaint). :func:`controller_step`
wraps the same graph for Python callers: it refuses inputs of the wrong length (never
broadcasts a length-1 ``x``) or with a non-finite entry, with a ``ValueError`` naming the
input and value, and raises :class:`NonFiniteSignalError` if any signal of the sample (the
command, the unsaturated command, E1, E2, Omega_hat, delta_u_hat, the next weights, memory,
bound estimate or sensitivity) is not finite.

The C side (the generated step's status code and the binding that reads it) is
:mod:`srwnn.numeric.codegen.sources` / :mod:`srwnn.numeric.codegen.binding`.
"""

from __future__ import annotations

import collections
from typing import NamedTuple

import casadi as ca
import numpy as np

from srwnn.numeric.simulate.rollout import controller_outputs_function
from srwnn.symbolic.controller import controller_graph
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.errors import SrwnnError
from srwnn.symbolic.laws.signals import aux_names

#: Signals of :func:`controller_step` that must be finite (the step's outputs and the
#: intermediate signals of eq. 24, which a saturation could otherwise hide).
CHECKED_SIGNALS = ("delta", "delta_unsat", "E1", "E2", "Omega_hat", "delta_u_hat",
                   "A_next", "mem_next", "theta_u_next", "dmem_dA_next")


class NonFiniteSignalError(SrwnnError):
    """A controller sample produced a non-finite signal from finite inputs.

    Parameters
    ----------
    signal : str
        Name of the first offending signal (:data:`CHECKED_SIGNALS` order).
    value : float
        Its first non-finite entry.
    """

    def __init__(self, signal: str, value: float) -> None:
        self.signal, self.value = signal, float(value)
        super().__init__(f"controller step produced a non-finite {signal} = {self.value!r}; no "
                         "rudder command was issued")


class ControllerStep(NamedTuple):
    """One checked controller sample (the outputs of ``controller_step_function``)."""

    delta: float
    A_next: np.ndarray
    mem_next: np.ndarray
    theta_u_next: np.ndarray
    dmem_dA_next: np.ndarray | None
    aux_next: np.ndarray | None = None


#: Signals Functions per design (``Design.key()``); the design is kept in the value so the
#: ids in its key stay its own.
_CACHE: collections.OrderedDict = collections.OrderedDict()
_CACHE_SIZE = 32


def signals_function(design: Design) -> ca.Function:
    """Every signal of one controller sample of ``design`` as a CasADi Function (cached).

    The graph is :func:`srwnn.symbolic.controller.controller_graph`'s, the one
    ``controller_step_function`` and the rollouts evaluate
    (:func:`srwnn.numeric.simulate.rollout.controller_outputs_function`).
    """
    design = require_design(design)
    key = design.key()
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key][0]
    f = controller_outputs_function(controller_graph(design))
    _CACHE[key] = (f, design)
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return f


def checked_input(name: str, value: object, shape: tuple[int, ...]) -> np.ndarray:
    """``value`` as a float array of ``shape``; refuse a wrong length or a non-finite entry.

    A vector may come as any array with that many entries along at most one axis (a row,
    a column); a matrix must have exactly ``shape`` or be its column-major ``vec``. Nothing
    is broadcast: a scalar or a length-1 array for a longer vector is refused.

    Raises
    ------
    ValueError
        Naming ``name`` and the value.
    """
    try:
        raw = np.asarray(value)
        if raw.dtype.kind in "bc":  # True is not a heading, nor is 1j (nor its real part)
            raise TypeError
        arr = np.asarray(raw, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of numbers, got {value!r}") from None
    size = int(np.prod(shape))
    if len(shape) == 1:
        ok = arr.size == size and sum(d > 1 for d in arr.shape) <= 1
    else:
        ok = arr.shape == shape or (arr.ndim == 1 and arr.size == size)
    if not ok:
        want = f"{shape[0]} entries" if len(shape) == 1 else f"shape {shape}"
        raise ValueError(f"{name} must have {want}, got shape {arr.shape}: {value!r}")
    if not np.all(np.isfinite(arr)):
        flat = arr.reshape(-1, order="F")
        bad = float(flat[~np.isfinite(flat)][0])
        raise ValueError(f"{name} must be finite, got {bad!r} in {arr.tolist()!r}")
    return arr.reshape(shape, order="F") if len(shape) > 1 else arr.reshape(-1)


def controller_step(
    design: Design,
    x: object, ref: object, A: object, mem: object, theta_u: object,
    dmem_dA: object | None = None, aux: object | None = None,
) -> ControllerStep:
    """One sample of the discrete controller of ``design``, with its inputs and outputs checked.

    Same arithmetic as :func:`srwnn.symbolic.controller.controller_step_function`: eq. (24)
    with the current weights, then one Euler step of the adaptation laws (eqs. 25-26).

    Parameters
    ----------
    design : Design
    x : array_like
        What the law measures: the heading ``[psi, r]`` (2 entries, whatever the plant's
        state size) and the measured extras the network asks for (``[psi, r, v]`` for the
        ``(v, r)`` map) for a heading law, the state ``x[n]`` for the strict-feedback law.
    ref : array_like
        ``[psi_d, psi_d_dot, psi_d_ddot]``; ``[y_d, ..., y_d^(n)]`` for the strict-feedback
        law.
    A, mem : array_like
        Network weights (``design.approximator.n_A``) and memory (``n_mem``).
    theta_u : array_like
        The error-bound estimate (3; the law's ``n_theta``).
    dmem_dA : array_like, optional
        The memory sensitivity (``n_mem x n_A``, or its column-major vec); required in the
        recurrent gradient mode, refused otherwise.
    aux : array_like, optional
        The controller's own states (:func:`srwnn.symbolic.laws.signals.aux_names`);
        required for a controller that has them, refused otherwise.

    Returns
    -------
    ControllerStep
        ``delta`` (float), ``A_next``, ``mem_next``, ``theta_u_next`` and, recurrent,
        ``dmem_dA_next`` (``n_mem x n_A``; ``None`` otherwise).

    Raises
    ------
    ValueError
        A wrong design type, or an input of the wrong length, not numeric or not finite
        (the message names the input and value).
    NonFiniteSignalError
        A signal of the sample is not finite (an overflow inside the law); no command is
        returned.
    """
    f = signals_function(design)
    net = design.approximator
    recurrent = net.recurrent
    law = design.law
    args = [checked_input("x", x, (law.n_measured(design),)),
            checked_input("ref", ref, (law.n_ref(design),)),
            checked_input("A", A, (net.n_A,)), checked_input("mem", mem, (net.n_mem,)),
            checked_input("theta_u", theta_u, (law.n_theta(design),))]
    if recurrent:
        if dmem_dA is None:
            raise ValueError("dmem_dA must be given in the recurrent gradient mode "
                             f"({net.n_mem} x {net.n_A}; zeros at the start of a run)")
        args.append(checked_input("dmem_dA", dmem_dA, (net.n_mem, net.n_A)))
    elif dmem_dA is not None:
        raise ValueError(f"dmem_dA is only an input in the recurrent gradient mode, got "
                         f"{dmem_dA!r} with gradient = {net.gradient!r}")
    names = aux_names(design)
    if names:
        if aux is None:
            raise ValueError(f"aux must be given: the controller keeps {', '.join(names)} "
                             f"({len(names)} entries; aux_start(design, y0) at the start)")
        args.append(checked_input("aux", aux, (len(names),)))
    elif aux is not None:
        raise ValueError(f"aux is only an input of a controller with states of its own, got "
                         f"{aux!r}")
    out = dict(zip(f.name_out(), (np.asarray(v, dtype=float).reshape(-1, order="F")
                                  for v in f(*args)), strict=True))
    for name in CHECKED_SIGNALS:
        if name in out and not np.all(np.isfinite(out[name])):
            raise NonFiniteSignalError(name, out[name][~np.isfinite(out[name])][0])
    dmem_next = (out["dmem_dA_next"].reshape(net.n_mem, net.n_A, order="F")
                 if recurrent else None)
    return ControllerStep(float(out["delta"][0]), out["A_next"], out["mem_next"],
                          out["theta_u_next"], dmem_next, out.get("aux_next"))


__all__ = ["CHECKED_SIGNALS", "ControllerStep", "NonFiniteSignalError", "checked_input",
           "controller_step", "signals_function"]
