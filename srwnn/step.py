"""The public controller step: a checked callable, so that no non-finite input is a command.

``srwnn.controller_step_function(design)`` returns a :class:`CheckedStep`. Calling it runs
:func:`srwnn.numeric.simulate.evaluate.controller_step`: inputs of the wrong length or with a
NaN or inf are a ``ValueError`` naming the input, and a non-finite signal of the sample a
:class:`~srwnn.numeric.simulate.evaluate.NonFiniteSignalError`. The raw CasADi Function
(:func:`srwnn.symbolic.controller.controller_step_function`) is ``.function``: for graph work
only, unchecked (its saturation turns a NaN heading into a finite rudder command).
"""

from __future__ import annotations

from importlib import import_module

import casadi as ca
import numpy as np

from srwnn.symbolic.controller import controller_step_function as step_graph
from srwnn.symbolic.design import Design, require_design


class CheckedStep:
    """One sample of the discrete controller of a design, its inputs and outputs checked.

    ``step(x, ref, A, mem, theta_u[, dmem_dA][, aux]) -> (delta, A_next, mem_next,
    theta_u_next[, dmem_dA_next][, aux_next])``: the outputs of :attr:`function` in the same
    order, as a float and NumPy arrays; ``dmem_dA`` (input and output) only in the recurrent
    gradient mode, ``aux`` only for a controller with states of its own (a law structure's,
    the previous command).

    Parameters
    ----------
    design : Design

    Attributes
    ----------
    design : Design
    function : casadi.Function
        The raw, **unchecked** step graph, for graph work (code generation, ``map``, AD).
    """

    def __init__(self, design: Design) -> None:
        self.design = require_design(design)
        self.function: ca.Function = step_graph(self.design)
        # numeric is looked up here, not at import: ``import srwnn`` loads the symbolic core
        self._evaluate = import_module("srwnn.numeric.simulate.evaluate").controller_step

    def __call__(self, x: object, ref: object, A: object, mem: object, theta_u: object,
                 dmem_dA: object | None = None, aux: object | None = None
                 ) -> tuple[object, ...]:
        """Run one checked sample.

        Raises
        ------
        ValueError
            An input of the wrong length, not numeric or not finite (naming it).
        srwnn.numeric.simulate.evaluate.NonFiniteSignalError
            A signal of the sample is not finite; no command is returned.
        """
        out = self._evaluate(self.design, x, ref, A, mem, theta_u, dmem_dA, aux)
        head: tuple[object, ...] = (out.delta, out.A_next, out.mem_next, out.theta_u_next)
        if out.dmem_dA_next is not None:
            head = (*head, np.asarray(out.dmem_dA_next))
        return head if out.aux_next is None else (*head, np.asarray(out.aux_next))

    def __repr__(self) -> str:
        return f"CheckedStep({self.design.name!r}: {self.function.name()})"


__all__ = ["CheckedStep"]
