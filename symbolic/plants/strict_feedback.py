"""A plant in strict-feedback form of any order n (issue 18).

    x_i' = f_i(x_1..x_i) + g_i(x_1..x_i) x_(i+1),   i < n,
    x_n' = f_n(x) + g_n(x) u,                        y = x_1.

:class:`StrictFeedbackPlant` takes ``f`` and ``g`` as lists of n callables of the whole
state (a CasADi SX vector) returning SX scalars, and ``nominal_f``, what the control law may
use (the unknown part ``f_i - nominal_f_i`` is what an approximator learns; ``g`` is known).
The lower-triangular dependence is checked by AD when the plant is built: a ``ValueError``
names the step i whose f_i, g_i or nominal f_i reads a later state.

The plant exposes what the sampled loop needs of any plant (``rhs``, ``heading``,
``disturbance_gain``, ``initial_state``, ``x0``): ``heading`` is ``[x_1, x_2]``, the output
and the next state, which the runs log as ``psi`` and ``r``. The strict-feedback law
(:mod:`srwnn.symbolic.laws.strict_feedback`) is the law that takes it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import casadi as ca
import numpy as np

from srwnn.symbolic.validate import finite_vector

#: Highest order accepted: the exact virtual-control derivatives grow without bound with n
#: (docs/strict-feedback.md measures them to 6); 12 is far past any plant in the issue.
MAX_ORDER = 12

#: What a strict-feedback plant's parts are: callables of the whole state.
StateCallable = Callable[[ca.SX], ca.SX]


@dataclass(frozen=True)
class Body:
    """The plant that runs, when the strict-feedback form is a model of a bigger one.

    Parameters
    ----------
    rhs : casadi.Function
        ``(x_full, u, t) -> x_full_dot``: what is simulated (e.g. the 6-DOF REMUS with the
        stern plane as ``u``).
    chain : casadi.Function
        ``x_full -> x[n]``: the strict-feedback state the controller measures.
    x0 : sequence of float
        The full initial state.
    name : str
    """

    rhs: ca.Function
    chain: ca.Function
    x0: tuple[float, ...]
    name: str = "body"

    def __post_init__(self) -> None:
        for key in ("rhs", "chain"):
            if not isinstance(getattr(self, key), ca.Function):
                raise ValueError(f"body.{key} must be a casadi.Function, got "
                                 f"{getattr(self, key)!r}")
        n = self.rhs.numel_in(0)
        if self.rhs.n_in() != 3 or self.rhs.numel_out(0) != n or self.chain.numel_in(0) != n:
            raise ValueError(f"body: rhs must map (x[{n}], u, t) to x_dot[{n}] and chain "
                             f"take x[{n}]")
        object.__setattr__(self, "x0", finite_vector("body.x0", self.x0, n))


def _scalar(name: str, i: int, fn: object, x: ca.SX) -> ca.SX:
    """``fn(x)`` as a scalar SX, or ``ValueError`` naming ``name[i]`` (1-based)."""
    if not callable(fn):
        raise ValueError(f"{name}[{i}] (step {i}) must be callable, got {fn!r}")
    try:
        out = ca.SX(fn(x))
    except Exception as exc:  # a user's callable may fail in any way: name it
        raise ValueError(f"{name}[{i}] (step {i}) must map the state SX vector to an SX "
                         f"scalar; calling it raised {type(exc).__name__}: {exc}") from None
    if out.numel() != 1:
        raise ValueError(f"{name}[{i}] (step {i}) must return a scalar, got "
                         f"{out.shape[0]}x{out.shape[1]}")
    return out


def _lower_triangular(name: str, i: int, expr: ca.SX, x: ca.SX) -> None:
    """Refuse an ``expr`` of step ``i`` (1-based) that reads ``x_(i+1)..x_n`` (by AD)."""
    later = x[i:]
    if later.numel() and ca.depends_on(expr, later):
        J = ca.jacobian(expr, later)
        cols = [i + 1 + k for k in range(later.numel()) if J[:, k].nnz() > 0]
        raise ValueError(f"{name}[{i}] (step {i}) must depend on x_1..x_{i} only "
                         f"(strict-feedback form), but it reads x_{cols[0] if cols else i + 1}")


@dataclass(frozen=True, eq=False, init=False)
class StrictFeedbackPlant:
    """An n-th order strict-feedback plant (module docstring for the form).

    Parameters
    ----------
    f, g : sequence of callable
        n callables each, ``x (SX, size n) -> SX scalar``; f_i and g_i may read x_1..x_i.
    nominal_f : sequence of callable, optional
        What the law may use of f (default: ``f``, fully known).
    x0 : sequence of float, optional
        Initial state (zeros by default): every run starts here.
    u_max : float, optional
        The actuator limit |u| <= u_max the plant saturates at; ``None`` for none.
    name : str
        Label for reports.
    disturbance_input : sequence of float, optional
        Where a disturbance ``d(t, x)`` enters ``x_dot`` (default: the last row, with u).

    Raises
    ------
    ValueError
        Naming the field (and the step i, 1-based): fewer than 2 or more than
        :data:`MAX_ORDER` steps, lists of different lengths, a callable that fails or is
        not scalar, a dependence on a later state, ``g_i(x0) = 0``, a bad ``x0`` or
        ``u_max``.
    """

    f_function: ca.Function
    g_function: ca.Function
    nominal_f_function: ca.Function
    rhs: ca.Function
    chain: ca.Function
    body: Body | None
    heading: ca.Function
    x0: tuple[float, ...]
    u_max: float
    name: str = "strict-feedback"
    disturbance_input: tuple[float, ...] | None = None
    heading_index: None = None
    wrap_heading: bool = False
    kind: str = "strict-feedback"
    options: Mapping[str, object] = field(default_factory=dict)

    def __init__(self, f: Sequence[StateCallable], g: Sequence[StateCallable],
                 nominal_f: Sequence[StateCallable] | None = None,
                 x0: Sequence[float] | None = None, u_max: float | None = None, *,
                 name: str = "strict-feedback",
                 disturbance_input: Sequence[float] | None = None,
                 body: Body | None = None) -> None:
        parts = {"f": f, "g": g, "nominal_f": f if nominal_f is None else nominal_f}
        for key, val in parts.items():
            if isinstance(val, (str, bytes)) or not isinstance(val, Sequence):
                raise ValueError(f"{key} must be a list of callables, got {val!r}")
        n = len(parts["f"])
        if n < 2 or n > MAX_ORDER:
            raise ValueError(f"f must have between 2 and {MAX_ORDER} entries (the order n), "
                             f"got {n}")
        for key in ("g", "nominal_f"):
            if len(parts[key]) != n:
                raise ValueError(f"{key} must have {n} entries (one per step, as f), got "
                                 f"{len(parts[key])}")
        x = ca.SX.sym("x", n)
        exprs: dict[str, list[ca.SX]] = {}
        for key, fns in parts.items():
            exprs[key] = []
            for i, fn in enumerate(fns, start=1):
                e = _scalar(key, i, fn, x)
                if not ca.symvar(e) or all(ca.depends_on(x, s) for s in ca.symvar(e)):
                    _lower_triangular(key, i, e, x)
                else:
                    raise ValueError(f"{key}[{i}] (step {i}) uses a symbol other than the "
                                     "state x")
                exprs[key].append(e)
        if body is not None and not isinstance(body, Body):
            raise ValueError(f"body must be a Body or None, got {body!r}")
        if body is not None and body.chain.numel_out(0) != n:
            raise ValueError(f"body.chain must give the {n} chain states, got "
                             f"{body.chain.numel_out(0)}")
        if body is not None and x0 is not None:
            raise ValueError("x0: a plant with a body starts at body.x0")
        x0 = np.zeros(n) if x0 is None else x0
        x0 = finite_vector("x0", x0, n)
        chain_x0 = x0 if body is None else np.asarray(body.chain(ca.DM(body.x0))).ravel()
        g0 = ca.Function("g0", [x], [ca.vertcat(*exprs["g"])])(ca.DM(chain_x0))
        for i, val in enumerate(np.asarray(g0, dtype=float).reshape(-1), start=1):
            if not math.isfinite(val) or val == 0.0:
                raise ValueError(f"g[{i}] (step {i}) must be nonzero (the step's input gain) "
                                 f"at x0, got {val!r}")
        if u_max is None:
            limit = math.inf
        else:
            if isinstance(u_max, bool) or not isinstance(u_max, (int, float, np.floating)):
                raise ValueError(f"u_max must be a positive number or None, got {u_max!r}")
            limit = float(u_max)
            if math.isnan(limit) or limit <= 0:
                raise ValueError(f"u_max must be positive, got {u_max!r}")
        if not isinstance(name, str) or not name:
            raise ValueError(f"name must be a non-empty string, got {name!r}")
        n_full = n if body is None else body.rhs.numel_in(0)
        gd = (None if disturbance_input is None
              else finite_vector("disturbance_input", disturbance_input, n_full))
        u, t = ca.SX.sym("u"), ca.SX.sym("t")
        u_in = u if math.isinf(limit) else ca.fmin(ca.fmax(u, -limit), limit)
        nxt = [x[i + 1] for i in range(n - 1)] + [u_in]
        xdot = ca.vertcat(*[exprs["f"][i] + exprs["g"][i] * nxt[i] for i in range(n)])
        rhs = ca.Function("rhs", [x, u, t], [xdot], ["x", "delta", "t"], ["x_dot"])
        chain = ca.Function("chain", [x], [x], ["x"], ["chain"])
        if body is not None:
            rhs, chain, x0 = body.rhs, body.chain, body.x0
        xf = ca.SX.sym("x", rhs.numel_in(0))
        xc = chain(xf)
        fields = {
            "f_function": ca.Function("f", [x], [ca.vertcat(*exprs["f"])], ["x"], ["f"]),
            "g_function": ca.Function("g", [x], [ca.vertcat(*exprs["g"])], ["x"], ["g"]),
            "nominal_f_function": ca.Function("nominal_f", [x],
                                              [ca.vertcat(*exprs["nominal_f"])], ["x"],
                                              ["nominal_f"]),
            "rhs": rhs, "chain": chain, "body": body,
            "heading": ca.Function("heading", [xf], [ca.vertcat(xc[0], xc[1])], ["x"],
                                   ["heading"]),
            "x0": x0, "u_max": limit, "name": name, "disturbance_input": gd,
            "heading_index": None, "wrap_heading": False, "kind": "strict-feedback",
            "options": MappingProxyType({"order": n, "u_max": limit if math.isfinite(limit)
                                         else "inf", "known": nominal_f is None,
                                         "body": None if body is None else body.name}),
        }
        for key, val in fields.items():
            object.__setattr__(self, key, val)

    @property
    def order(self) -> int:
        """The order n (the number of steps)."""
        return self.f_function.numel_in(0)

    @property
    def n_states(self) -> int:
        """Length of the simulated state: ``n``, or the body's."""
        return self.rhs.numel_in(0)

    def chain_only(self) -> StrictFeedbackPlant:
        """The strict-feedback form itself, without the body (the chain's own rhs)."""
        n = self.order
        f, g, nf = self.f_function, self.g_function, self.nominal_f_function
        x0 = np.asarray(self.chain(ca.DM(self.x0))).ravel()
        return StrictFeedbackPlant([lambda x, i=i: f(x)[i] for i in range(n)],
                                   [lambda x, i=i: g(x)[i] for i in range(n)],
                                   [lambda x, i=i: nf(x)[i] for i in range(n)], x0=x0,
                                   u_max=None if math.isinf(self.u_max) else self.u_max,
                                   name=f"{self.name} (chain)")

    def f(self, x: ca.SX) -> ca.SX:
        """``[f_1(x), ..., f_n(x)]``."""
        return self.f_function(x)

    def g(self, x: ca.SX) -> ca.SX:
        """``[g_1(x), ..., g_n(x)]``."""
        return self.g_function(x)

    def nominal_f(self, x: ca.SX) -> ca.SX:
        """``[nominal_f_1(x), ..., nominal_f_n(x)]``: what the law uses of f."""
        return self.nominal_f_function(x)

    def disturbance_gain(self) -> np.ndarray:
        """The column with which a disturbance ``d(t, x)`` enters ``x_dot`` (default e_n)."""
        if self.disturbance_input is not None:
            return np.asarray(self.disturbance_input)
        if self.body is not None:
            raise ValueError(f"disturbance_input must be given for plant {self.name!r}: it "
                             "runs a body")
        g = np.zeros(self.order)
        g[-1] = 1.0
        return g

    def initial_state(self, psi0: float | None = None, r0: float | None = None) -> np.ndarray:
        """``x0``: a run of a strict-feedback plant starts at the plant's x0 (a scenario's
        psi0, r0 are a heading plant's and are not written)."""
        return np.array(self.x0, dtype=float)

    def describe(self) -> dict[str, object]:
        """JSON-friendly description."""
        return {"name": self.name, "kind": self.kind, "n_states": self.n_states,
                "x0": list(self.x0), "wrap_heading": False,
                "options": dict(self.options)}

    def graphs(self) -> dict[str, ca.Function]:
        """The plant's CasADi Functions (for the design's fingerprint)."""
        return {"rhs": self.rhs, "f": self.f_function, "g": self.g_function,
                "nominal_f": self.nominal_f_function, "chain": self.chain}





def chain_plant(order: int, *, uncertainty: float = 0.5, x0: Sequence[float] | None = None,
                u_max: float | None = None) -> StrictFeedbackPlant:
    """A nonlinear strict-feedback chain of any order (the issue-18 benchmark chain).

    ``f_1 = -0.5 sin(x_1)``, ``f_i = -0.5 sin(x_i) + 0.2 x_(i-1) x_i`` (i >= 2),
    ``g_i = 1`` (i < n), ``g_n = 2 + cos(x_1)``; the law knows all of it but the term
    ``uncertainty * x_1^2`` of ``f_n`` (what a step-n network learns). Every f_i reads the
    states up to its own, so each virtual control's derivative carries the earlier ones'.

    Raises
    ------
    ValueError
        For an order outside 2..MAX_ORDER, naming it.
    """
    if isinstance(order, bool) or not isinstance(order, int) or not 2 <= order <= MAX_ORDER:
        raise ValueError(f"order must be an integer in 2..{MAX_ORDER}, got {order!r}")

    def known(i: int) -> StateCallable:
        if i == 0:
            return lambda x: -0.5 * ca.sin(x[0])
        return lambda x: -0.5 * ca.sin(x[i]) + 0.2 * x[i - 1] * x[i]

    nominal = [known(i) for i in range(order)]
    f = nominal[:-1] + [lambda x: nominal[-1](x) + uncertainty * x[0] ** 2]
    g = [(lambda x: 1.0) for _ in range(order - 1)] + [lambda x: 2.0 + ca.cos(x[0])]
    return StrictFeedbackPlant(f, g, nominal_f=nominal, x0=x0, u_max=u_max,
                               name=f"chain (n = {order})")

__all__ = ["MAX_ORDER", "Body", "StateCallable", "StrictFeedbackPlant", "chain_plant"]
