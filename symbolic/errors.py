"""Exception types shared by every layer.

Bad input is a ``ValueError`` naming the field and value; everything that goes wrong while a
valid design runs (divergence, a non-finite signal, a failed compile) is an
:class:`SrwnnError`, which the CLI reports in one line.
"""

from __future__ import annotations


class SrwnnError(Exception):
    """Base of the errors srwnn raises for a valid input that cannot be carried through."""


class DivergenceError(SrwnnError):
    """A simulated signal became non-finite or left its divergence bound.

    Parameters
    ----------
    signal : str
        Name of the offending signal.
    time : float
        Simulated time (s) of the first offending sample.
    value : float
        The offending value.
    """

    def __init__(self, signal: str, time: float, value: float, detail: str = "") -> None:
        self.signal, self.time, self.value = signal, float(time), float(value)
        msg = f"simulation diverged: {signal} = {self.value!r} at t = {self.time:.4g} s"
        super().__init__(msg + (f" ({detail})" if detail else ""))


class CompilationError(SrwnnError):
    """The system C compiler failed on generated code."""
