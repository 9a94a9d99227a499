"""Fit Nomoto's model to manoeuvre data by least squares, and the model's own figures.

The model (:class:`srwnn.symbolic.plants.nominal.NomotoModel`) is
``T r_dot + r + n(r) = K delta + c`` with the nonlinear term ``n(r) = n3 r^3`` (Norrbin's,
``nonlinear="cubic"``), ``n2 r|r|`` (the cross-flow drag, ``"quadratic"``) or none, fitted as
``r_dot = a r + d g(r) + b delta + e`` (linear in its parameters; ``T = -1/a``, ``K = b T``,
``n = -d T``, ``c = e T``):

1. **equation error** (the start): ``r_dot`` by central differences of the logged ``r``
   (``numpy.gradient``), the four parameters by linear least squares;
2. **prediction error** (the fit): ``scipy.optimize.least_squares`` on the error of the
   model's ``window``-sample-ahead prediction of ``r`` from each window's first logged
   value, the logged rudder held over each sample (RK4). Restarting every window (multiple
   shooting) keeps a directionally unstable model (``T < 0``: REMUS is, docs/plants.md)
   from running away from the data, which a single simulation over the record would.

Reported: K, T, n3, c, the residual RMS of the prediction and of the equation error (rad/s),
and the share of ``r``'s variance explained (R^2). Beside them, the **model's own figures**
(:func:`linear_nomoto`): the first-order Nomoto equivalent of the plant's linearisation at its
start state, ``K = G(0)`` and ``T = -G'(0)/G(0)`` of its rudder-to-yaw-rate transfer
function (the first-moment match, ``T = T1 + T2 - T3`` for Nomoto's second-order model),
and the nominal model the design is told (:func:`nominal_nomoto`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import casadi as ca
import numpy as np
from scipy.optimize import least_squares

from srwnn.numeric.identify.data import IdentData
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.nominal import NomotoModel
from srwnn.symbolic.validate import require_count

#: The yaw-rate terms the fit may use.
NONLINEAR_TERMS = ("cubic", "quadratic", "none")

#: Samples per prediction window by default (2 s at T = 0.1 s).
WINDOW = 20


@dataclass(frozen=True)
class NomotoFit:
    """A fitted Nomoto model and its residuals (module docstring).

    ``model`` is ``None`` when the fit's rudder gain ``K / T`` is not positive (not a
    nominal model the law can use; ``reason`` says so).
    """

    K: float
    T: float
    n3: float
    bias: float
    n2: float
    residual_rms: float
    equation_error_rms: float
    r_rms: float
    r2: float
    n_samples: int
    window: int
    nonlinear: str
    source: str
    evaluations: int
    reason: str = ""

    @property
    def model(self) -> NomotoModel | None:
        """The fit as a nominal model, or ``None`` (see ``reason``)."""
        try:
            return NomotoModel(K=self.K, T=self.T, n3=self.n3, bias=self.bias, n2=self.n2)
        except ValueError:
            return None

    def to_dict(self) -> dict[str, object]:
        """JSON-friendly."""
        return asdict(self)


def _figures(theta: np.ndarray) -> tuple[float, float, float, float]:
    a, d, b, e = (float(v) for v in theta)
    T = math.inf if a == 0 else -1.0 / a
    return b * T, T, -d * T, e * T


def _term(r: np.ndarray, nonlinear: str) -> np.ndarray:
    """``g(r)``: ``r^3``, ``r|r|`` or 0."""
    if nonlinear == "cubic":
        return r**3
    if nonlinear == "quadratic":
        return r * np.abs(r)
    return np.zeros_like(r)


def _predict(theta: np.ndarray, data: IdentData, window: int, substeps: int,
             nonlinear: str = "cubic") -> np.ndarray:
    """The windowed predictions of ``r`` (windows x window), each from its logged start."""
    a, d, b, e = theta
    n = data.t.size
    starts = np.arange(0, n - window, window)
    r = data.r[starts].copy()
    out = np.empty((starts.size, window))
    for k in range(window):
        idx = starts + k
        dt = (data.t[idx + 1] - data.t[idx]) / substeps
        u = b * data.delta[idx] + e
        for _ in range(substeps):  # RK4, the rudder held over the sample

            def f(v: np.ndarray, u: np.ndarray = u) -> np.ndarray:
                return a * v + d * _term(v, nonlinear) + u

            k1 = f(r)
            k2 = f(r + dt / 2 * k1)
            k3 = f(r + dt / 2 * k2)
            k4 = f(r + dt * k3)
            r = r + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out[:, k] = r
    return out


def fit_nomoto(data: IdentData, *, nonlinear: str = "cubic", window: int = WINDOW,
               substeps: int = 4) -> NomotoFit:
    """Fit the model to ``data`` (module docstring).

    Raises
    ------
    ValueError
        Naming ``nonlinear`` or ``window`` (which must leave at least one window).
    """
    if nonlinear not in NONLINEAR_TERMS:
        raise ValueError(f"nonlinear must be one of {NONLINEAR_TERMS}, got {nonlinear!r}")
    window = require_count("window", window)
    substeps = require_count("substeps", substeps)
    n = data.t.size
    if n - window < 1:
        raise ValueError(f"window must be below the sample count {n}, got {window}")
    r_dot = np.gradient(data.r, data.t)
    X = np.column_stack([data.r, _term(data.r, nonlinear), data.delta, np.ones(n)])
    theta0, *_ = np.linalg.lstsq(X, r_dot, rcond=None)
    if nonlinear == "none":
        theta0[1] = 0.0
    eq_rms = float(np.sqrt(np.mean((X @ theta0 - r_dot) ** 2)))
    starts = np.arange(0, n - window, window)
    target = np.stack([data.r[s + 1:s + window + 1] for s in starts])
    free = [0, 2, 3] if nonlinear == "none" else [0, 1, 2, 3]

    def residual(p: np.ndarray) -> np.ndarray:
        theta = np.zeros(4)
        theta[free] = p
        with np.errstate(over="ignore", invalid="ignore"):
            err = (_predict(theta, data, window, substeps, nonlinear) - target).ravel()
        return np.where(np.isfinite(err), err, 1e3)

    sol = least_squares(residual, theta0[free], x_scale="jac", method="trf")
    theta = np.zeros(4)
    theta[free] = sol.x
    res = residual(sol.x)
    K, T, n_term, c = _figures(theta)
    var = float(np.var(data.r))
    fit = NomotoFit(K=K, T=T, n3=n_term if nonlinear == "cubic" else 0.0, bias=c,
                    n2=n_term if nonlinear == "quadratic" else 0.0,
                    residual_rms=float(np.sqrt(np.mean(res**2))),
                    equation_error_rms=eq_rms, r_rms=float(np.sqrt(np.mean(data.r**2))),
                    r2=1.0 - float(np.mean(res**2)) / var if var > 0 else math.nan,
                    n_samples=n, window=window, nonlinear=nonlinear, source=data.source,
                    evaluations=int(sol.nfev))
    if fit.model is None:
        return NomotoFit(**{**fit.to_dict(), "reason": (
            f"K / T = {K / T if T else math.inf:.4g} is not a positive rudder gain: not a "
            "nominal model the law can use")})
    return fit


def _influence(A: np.ndarray, target: int) -> list[int]:
    """The states ``target``'s rate depends on, transitively (the subsystem of ``r``)."""
    keep, todo = {target}, [target]
    while todo:
        i = todo.pop()
        for j in np.flatnonzero(np.abs(A[i]) > 0):
            if int(j) not in keep:
                keep.add(int(j))
                todo.append(int(j))
    return sorted(keep)


def linear_nomoto(plant: PlantModel) -> dict[str, float]:
    """The plant's own first-order Nomoto figures (module docstring) at its start state.

    The linearisation (CasADi Jacobians) is taken at ``plant.x0`` with the rudder at the
    state's actuator angle (``delta_act`` where the plant has one, else 0), restricted to the
    states the yaw rate depends on (the heading and positions, which nothing depends on,
    drop out).
    """
    x = ca.SX.sym("x", plant.n_states)
    d = ca.SX.sym("d")
    f = plant.rhs(x, d, 0.0)
    r = plant.heading(x)[1]
    jac = ca.Function("lin", [x, d], [ca.jacobian(f, x), ca.jacobian(f, d), ca.jacobian(r, x)])
    x0 = np.asarray(plant.x0, dtype=float)
    d0 = float(x0[plant.state_index("delta_act")]) if "delta_act" in plant.state_names else 0.0
    A, B, C = (np.asarray(v, dtype=float) for v in jac(x0, d0))
    i_r = int(np.flatnonzero(np.abs(C.reshape(-1)) > 0)[0])
    keep = _influence(A, i_r)
    A, B, C = A[np.ix_(keep, keep)], B[keep].reshape(-1), C.reshape(-1)[keep]
    g0 = float(-C @ np.linalg.solve(A, B))
    g1 = float(-C @ np.linalg.solve(A, np.linalg.solve(A, B)))
    eig = np.linalg.eigvals(A)
    return {"K": g0, "T": -g1 / g0, "unstable_poles": int(np.sum(eig.real > 1e-9)),
            "states": len(keep), "rudder_at": d0}


def nominal_nomoto(plant: PlantModel) -> dict[str, float]:
    """The nominal model the design is told, as Nomoto figures (linearised at ``r = 0``)."""
    y = ca.SX.sym("y", 2)
    a = float(ca.evalf(ca.substitute(ca.jacobian(plant.nominal_F(y), y)[1], y,
                                     ca.DM.zeros(2))))
    B = float(plant.nominal_B(ca.DM.zeros(2)))
    T = math.inf if a == 0 else -1.0 / a
    return {"K": B * T if math.isfinite(T) else math.inf, "T": T, "B_bar": B}


__all__ = ["NONLINEAR_TERMS", "WINDOW", "NomotoFit", "fit_nomoto", "linear_nomoto",
           "nominal_nomoto"]
