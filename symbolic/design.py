"""The design as one object: params, plant, approximator, disturbance, Lyapunov candidate.

Every consumer (controller graph, closed loop, derivation, checks, simulation, codegen, the
report) takes a :class:`Design`. ``paper_design()`` is the paper's: the REMUS 100 yaw plant
split as ``plant_split`` says, the SRWNN observing Omega from ``(psi, r)``, the disturbance
``d_r = r sin(5 t)`` and V3 of eq. (27). A bare :class:`ControllerParams` still works
wherever a design is taken; :func:`as_design` reads it as ``paper_design`` with those params.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from srwnn.symbolic.lyapunov import v3
from srwnn.symbolic.params import PLANT_SPLITS, ControllerParams

#: What the controller measures: heading psi (rad) and yaw rate r (rad/s).
N_HEADING = 2

#: Number of entries of the bounding regressor Lambda_u = [1, |psi|, |r|] (eq. 23).
N_THETA_U = 3


def _require_function(name: str, f: object, n_in: int, n_out: int) -> ca.Function:
    if not isinstance(f, ca.Function):
        raise ValueError(f"{name} must be a casadi.Function, got {type(f).__name__}")
    if f.n_in() != n_in or f.n_out() != n_out:
        raise ValueError(
            f"{name} must have {n_in} input(s) and {n_out} output(s), got "
            f"{f.n_in()} and {f.n_out()}"
        )
    if f.has_free():
        raise ValueError(f"{name} has free variables {f.get_free()!r}")
    return f


def _finite_vector(name: str, value: object, size: int | None = None) -> tuple[float, ...]:
    try:
        arr = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a vector of numbers, got {value!r}") from None
    if size is not None and arr.size != size:
        raise ValueError(f"{name} must have {size} entries, got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()!r}")
    return tuple(float(v) for v in arr)


@dataclass(frozen=True, eq=False)
class PlantModel:
    """An actual plant to simulate and the nominal yaw model the control law uses.

    Parameters
    ----------
    rhs : casadi.Function
        ``(x[n], delta, t) -> x_dot[n]``: the plant, for any state size ``n``.
    heading : casadi.Function
        ``x[n] -> [psi, r]``: what the controller measures.
    nominal_F, nominal_B : casadi.Function
        ``[psi, r] -> scalar``: the known drift F_bar and rudder gain B_bar of eq. (5) that
        eq. (24) uses (``r_dot = F_bar + B_bar delta + Omega``).
    x0 : sequence of float
        Initial state (length ``n``).
    name : str
        Label for reports.
    disturbance_input : sequence of float, optional
        Where a yaw-acceleration disturbance ``d`` enters ``x_dot`` (``x_dot += g d``);
        by default the yaw-rate row of ``heading`` when it is a plain selection of ``x``.
    heading_index : tuple of int, optional
        Entries of ``x`` holding ``psi`` and ``r``, where a scenario's initial heading and
        yaw rate are written; ``None``: the scenario's values are not written (``x0`` is
        used as it is).
    wrap_heading : bool
        Whether heading errors are wrapped to (-pi, pi] for this plant (the paper's plant
        keeps the unwrapped error).

    Raises
    ------
    ValueError
        Naming the field, if a Function has the wrong signature or sizes, or ``x0`` is not
        ``n`` finite numbers.
    """

    rhs: ca.Function
    heading: ca.Function
    nominal_F: ca.Function
    nominal_B: ca.Function
    x0: tuple[float, ...]
    name: str = "plant"
    disturbance_input: tuple[float, ...] | None = None
    heading_index: tuple[int, int] | None = None
    wrap_heading: bool = False

    def __post_init__(self) -> None:
        rhs = _require_function("rhs", self.rhs, 3, 1)
        n = rhs.numel_in(0)
        if rhs.numel_in(1) != 1 or rhs.numel_in(2) != 1:
            raise ValueError(
                f"rhs inputs delta and t must be scalars, got {rhs.numel_in(1)} and "
                f"{rhs.numel_in(2)} entries"
            )
        if rhs.numel_out(0) != n:
            raise ValueError(f"rhs must return {n} entries (the state size), got "
                             f"{rhs.numel_out(0)}")
        hd = _require_function("heading", self.heading, 1, 1)
        if hd.numel_in(0) != n or hd.numel_out(0) != N_HEADING:
            raise ValueError(
                f"heading must map the {n}-state to [psi, r], got {hd.numel_in(0)} -> "
                f"{hd.numel_out(0)}"
            )
        for name in ("nominal_F", "nominal_B"):
            f = _require_function(name, getattr(self, name), 1, 1)
            if f.numel_in(0) != N_HEADING or f.numel_out(0) != 1:
                raise ValueError(
                    f"{name} must map [psi, r] to a scalar, got {f.numel_in(0)} -> "
                    f"{f.numel_out(0)}"
                )
        object.__setattr__(self, "x0", _finite_vector("x0", self.x0, n))
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")
        if self.disturbance_input is not None:
            object.__setattr__(self, "disturbance_input",
                               _finite_vector("disturbance_input", self.disturbance_input, n))
        if self.heading_index is not None:
            idx = tuple(self.heading_index)
            if len(idx) != 2 or not all(
                    isinstance(i, (int, np.integer)) and 0 <= i < n for i in idx):
                raise ValueError(f"heading_index must be two indices into the {n}-state, "
                                 f"got {self.heading_index!r}")
            object.__setattr__(self, "heading_index", tuple(int(i) for i in idx))

    @property
    def n_states(self) -> int:
        """Length ``n`` of the plant state."""
        return self.rhs.numel_in(0)

    def disturbance_gain(self) -> np.ndarray:
        """The column ``g`` with which a yaw-acceleration disturbance enters ``x_dot``.

        Raises
        ------
        ValueError
            If none was given and ``heading``'s yaw rate is not one entry of ``x``.
        """
        if self.disturbance_input is not None:
            return np.asarray(self.disturbance_input)
        x = ca.SX.sym("x", self.n_states)
        J = ca.jacobian(self.heading(x)[1], x)
        g = None if ca.depends_on(J, x) else np.asarray(ca.evalf(J)).reshape(-1)
        if g is None or np.count_nonzero(g) != 1 or g[np.flatnonzero(g)[0]] != 1.0:
            raise ValueError(
                f"disturbance_input must be given for plant {self.name!r}: its yaw rate is "
                "not one entry of the state"
            )
        return g

    def initial_state(self, psi0: float | None = None, r0: float | None = None) -> np.ndarray:
        """``x0`` with a scenario's initial heading and yaw rate written where they sit."""
        x = np.array(self.x0, dtype=float)
        if self.heading_index is not None:
            if psi0 is not None:
                x[self.heading_index[0]] = psi0
            if r0 is not None:
                x[self.heading_index[1]] = r0
        return x

    def replace(self, **changes: object) -> PlantModel:
        """Return a copy with ``changes`` applied (and validated)."""
        return dataclasses.replace(self, **changes)


def yaw_plant_model(actual: object, nominal: object, *, name: str = "remus-yaw",
                    x0: Sequence[float] = (0.0, 0.0)) -> PlantModel:
    """A :class:`PlantModel` of the yaw-only model ``x = [psi, r]`` (eqs. 2-3).

    Parameters
    ----------
    actual, nominal : YawModel
        The simulated model and the one the control law knows (F_bar, B_bar).
    """
    x = ca.SX.sym("x", N_HEADING)
    delta = ca.SX.sym("delta")
    t = ca.SX.sym("t")
    r = x[1]
    rhs = ca.Function("rhs", [x, delta, t], [ca.vertcat(r, actual.F(r) + actual.b * delta)],
                      ["x", "delta", "t"], ["x_dot"])
    heading = ca.Function("heading", [x], [x], ["x"], ["heading"])
    y = ca.SX.sym("y", N_HEADING)
    nominal_F = ca.Function("nominal_F", [y], [nominal.F(y[1])], ["heading"], ["F_bar"])
    nominal_B = ca.Function("nominal_B", [y], [ca.SX(nominal.b)], ["heading"], ["B_bar"])
    return PlantModel(rhs=rhs, heading=heading, nominal_F=nominal_F, nominal_B=nominal_B,
                      x0=tuple(x0), name=name, disturbance_input=(0.0, 1.0),
                      heading_index=(0, 1))


@functools.cache
def remus_yaw_plant(plant_split: str = "linear", u0: float | None = None) -> PlantModel:
    """The REMUS 100 yaw-only plant (eq. 3 from Prestero's coefficients) as a PlantModel.

    Parameters
    ----------
    plant_split : {"linear", "exact", "zero"}
        What the controller knows as F_bar, B_bar (:func:`srwnn.symbolic.plant.split_plant`).
    u0 : float, optional
        Surge speed (m/s); REMUS 100's cruise speed 1.54 by default.
    """
    from srwnn.symbolic.plant import remus_yaw_model, split_plant

    if plant_split not in PLANT_SPLITS:
        raise ValueError(f"plant_split must be one of {PLANT_SPLITS}, got {plant_split!r}")
    split = split_plant(plant_split, None if u0 is None else remus_yaw_model(u0))
    return yaw_plant_model(split.actual, split.nominal, name=f"remus-yaw ({plant_split})",
                           x0=(2.0, 0.0))


class PaperDisturbance:
    """The paper's yaw disturbance ``d_r = r sin(5 t)`` (Section IV), on any plant.

    ``r`` is the yaw rate the plant's ``heading`` reports. :meth:`stages` gives the sines of
    a sample's RK4 stage times by rotation (one ``sin``, one ``cos``), which made the compiled
    paper rollout 20 % faster than calling ``sin`` per stage.
    """

    omega: float = 5.0

    def __call__(self, t: object, x: object, heading: ca.Function | None = None) -> object:
        r = x[1] if heading is None else heading(x)[1]
        return r * ca.sin(self.omega * t)

    def stages(self, t0: ca.SX, step: float, n: int,
               heading: ca.Function | None = None) -> list[Callable[[ca.SX], ca.SX]]:
        """``x -> d`` at ``t0 + j step``, ``j = 0..n``, from rotated sines."""
        w = self.omega
        s, c = ca.sin(w * t0), ca.cos(w * t0)
        ds, dc = math.sin(w * step), math.cos(w * step)
        sines = [s]
        for _ in range(n):
            s, c = s * dc + c * ds, c * dc - s * ds
            sines.append(s)

        def make(sj: ca.SX) -> Callable[[ca.SX], ca.SX]:
            return lambda x: (x[1] if heading is None else heading(x)[1]) * sj

        return [make(sj) for sj in sines]

    def __repr__(self) -> str:
        return "PaperDisturbance(r sin(5 t))"


#: The paper's disturbance, one shared instance (designs compare it by identity).
PAPER_DISTURBANCE = PaperDisturbance()


def disturbance_stages(disturbance: object, heading: ca.Function, t0: ca.SX, step: float,
                       n: int) -> list[Callable[[ca.SX], ca.SX]]:
    """``x -> d`` at the times ``t0 + j step`` (``j = 0..n``) of a fixed-step integrator.

    Uses the disturbance's own ``stages`` where it has one, else calls it at each time.
    """
    if hasattr(disturbance, "stages"):
        return disturbance.stages(t0, step, n, heading)
    return [functools.partial(_call_disturbance, disturbance, t0 + j * step, heading=heading)
            for j in range(n + 1)]


def _call_disturbance(disturbance: object, t: object, x: object,
                      heading: ca.Function | None = None) -> object:
    if isinstance(disturbance, PaperDisturbance):
        return disturbance(t, x, heading)
    return disturbance(t, x)


def evaluate_disturbance(disturbance: object, t: object, x: object,
                         heading: ca.Function) -> object:
    """``d(t, x)``, 0 for ``None``."""
    if disturbance is None:
        return 0
    return _call_disturbance(disturbance, t, x, heading=heading)


def heading_inputs(heading: ca.SX, ref: ca.SX) -> ca.SX:
    """The paper's network inputs ``x = (x1, x2) = (psi, r)`` (Section III)."""
    return heading


@dataclass(frozen=True, eq=False)
class Approximator:
    """A network observing Omega and the signals that feed it.

    Parameters
    ----------
    function : casadi.Function
        ``(x, mem, A) -> (y, mem_next, dy_dA)``; ``y`` scalar, ``dy_dA`` the gradient of
        ``y`` in ``A`` (the laws use CasADi's own Jacobian; the network's ``dy_dA`` is
        checked against it).
    inputs : callable
        ``(heading [psi, r], ref [psi_d, psi_d_dot, psi_d_ddot]) -> network input``; the
        paper's ``(psi, r)`` by default.
    init : callable, optional
        ``numpy.random.Generator -> A0``: the initial-weight draw; without one a run needs
        ``A0``.
    name : str
    """

    function: ca.Function
    inputs: Callable[[ca.SX, ca.SX], ca.SX] = heading_inputs
    init: Callable[[np.random.Generator], np.ndarray] | None = None
    name: str = "network"

    def __post_init__(self) -> None:
        f = _require_function("approximator", self.function, 3, 3)
        n_x, n_mem, n_A = (f.numel_in(i) for i in range(3))
        if f.numel_out(0) != 1:
            raise ValueError(f"approximator output y must be scalar, got {f.numel_out(0)}")
        if f.numel_out(1) != n_mem:
            raise ValueError(f"approximator output mem_next must have {n_mem} entries, got "
                             f"{f.numel_out(1)}")
        if f.numel_out(2) != n_A:
            raise ValueError(
                f"approximator output dy_dA must have {n_A} entries, got {f.numel_out(2)}")
        if not callable(self.inputs):
            raise ValueError(f"inputs must be callable, got {self.inputs!r}")
        probe = self.inputs(ca.SX.sym("heading", N_HEADING), ca.SX.sym("ref", 3))
        if ca.SX(probe).numel() != n_x:
            raise ValueError(f"inputs must give the network's {n_x} inputs, got "
                             f"{ca.SX(probe).numel()}")

    @property
    def n_inputs(self) -> int:
        """Number of network inputs."""
        return self.function.numel_in(0)

    @property
    def n_mem(self) -> int:
        """Length of the network memory (0 for a static network is allowed)."""
        return self.function.numel_in(1)

    @property
    def n_A(self) -> int:
        """Number of adapted weights."""
        return self.function.numel_in(2)

    def replace(self, **changes: object) -> Approximator:
        """Return a copy with ``changes`` applied (and validated)."""
        return dataclasses.replace(self, **changes)


@functools.cache
def srwnn_approximator(n_wavelets: int = 1, n_inputs: int = N_HEADING) -> Approximator:
    """The SRWNN of eqs. (6)-(9) on ``(psi, r)`` as an :class:`Approximator`."""
    from srwnn.symbolic.wavelet_network import ParameterLayout, srwnn_function

    layout = ParameterLayout(n_inputs, n_wavelets)

    def init(rng: np.random.Generator) -> np.ndarray:
        from srwnn.symbolic.wavelet_network import draw_initial_weights

        return draw_initial_weights(layout, rng)

    return Approximator(srwnn_function(n_inputs, n_wavelets), init=init,
                        name=f"SRWNN (N_w = {n_wavelets})")


@dataclass(frozen=True, eq=False)
class Design:
    """Everything a consumer needs to derive, check, simulate and export one controller.

    Parameters
    ----------
    params : ControllerParams
        Gains, T, beta, rudder limit, N_w, gradient mode.
    plant : PlantModel
        The actual plant and the nominal ``F_bar``, ``B_bar`` of the control law.
    approximator : Approximator, optional
        The network observing Omega; ``None``: the SRWNN of ``params.n_wavelets`` on
        ``(psi, r)``.
    disturbance : callable or None
        ``(t, x) -> d``, a yaw acceleration (rad/s^2) added to the plant along
        ``plant.disturbance_gain()``; ``None`` for none.
    lyapunov : callable
        ``(E1, E2, A_tilde, theta_u_tilde, lambda1=, lambda2=) -> V``; V3 of eq. (27).
    name : str
        Label for reports.
    """

    params: ControllerParams = field(default_factory=ControllerParams)
    plant: PlantModel = field(default_factory=remus_yaw_plant)
    approximator: Approximator | None = None
    disturbance: Callable[..., object] | None = PAPER_DISTURBANCE
    lyapunov: Callable[..., ca.SX] = v3
    name: str = "design"

    def __post_init__(self) -> None:
        if not isinstance(self.params, ControllerParams):
            raise ValueError(f"params must be a ControllerParams, got {self.params!r}")
        if not isinstance(self.plant, PlantModel):
            raise ValueError(f"plant must be a PlantModel, got {type(self.plant).__name__}")
        if self.approximator is not None and not isinstance(self.approximator, Approximator):
            raise ValueError(
                f"approximator must be an Approximator or None, got {self.approximator!r}")
        if self.disturbance is not None:
            if not callable(self.disturbance):
                raise ValueError(f"disturbance must be callable or None, got "
                                 f"{self.disturbance!r}")
            self.plant.disturbance_gain()  # refuses a plant it cannot act on
        if not callable(self.lyapunov):
            raise ValueError(f"lyapunov must be callable, got {self.lyapunov!r}")

    @property
    def network(self) -> Approximator:
        """The approximator in use (the SRWNN of ``params`` when none was given)."""
        if self.approximator is not None:
            return self.approximator
        return srwnn_approximator(self.params.n_wavelets)

    @property
    def is_srwnn(self) -> bool:
        """Whether the network is the paper's SRWNN (no user approximator)."""
        return self.approximator is None

    def replace(self, **changes: object) -> Design:
        """Return a copy with ``changes`` applied (and validated).

        ``params`` fields may be given directly (``design.replace(k1=2.0)``).
        """
        own = {f.name for f in dataclasses.fields(self)}
        param_changes = {k: changes.pop(k) for k in list(changes) if k not in own}
        if param_changes:
            changes["params"] = changes.get("params", self.params).replace(**param_changes)
        return dataclasses.replace(self, **changes)

    def key(self) -> tuple:
        """A hashable identity of the design's content (for caches)."""
        return (self.params, id(self.plant), id(self.approximator), id(self.disturbance),
                id(self.lyapunov))

    def describe(self) -> dict[str, object]:
        """JSON-friendly description (``srwnn design --show``)."""
        return {
            "name": self.name,
            "params": self.params.to_dict(),
            "plant": {"name": self.plant.name, "n_states": self.plant.n_states,
                      "x0": list(self.plant.x0), "wrap_heading": self.plant.wrap_heading},
            "approximator": {"name": self.network.name, "n_inputs": self.network.n_inputs,
                             "n_mem": self.network.n_mem, "n_A": self.network.n_A,
                             "inputs": getattr(self.network.inputs, "__name__",
                                               repr(self.network.inputs))},
            "disturbance": None if self.disturbance is None else repr(self.disturbance),
            "lyapunov": getattr(self.lyapunov, "__name__", repr(self.lyapunov)),
        }


def as_plant_model(plant: object) -> PlantModel:
    """A :class:`PlantModel` from one, or from an object with ``plant_model()`` (the teacher)."""
    if isinstance(plant, PlantModel):
        return plant
    if hasattr(plant, "plant_model"):
        return plant.plant_model()
    raise ValueError(f"plant must be a PlantModel, got {type(plant).__name__}")


def is_recurrent(design: Design) -> bool:
    """Whether the design carries the memory sensitivity ``dmem_dA`` (RTRL gradient)."""
    return design.params.gradient == "recurrent" and design.network.n_mem > 0


def paper_design(plant_split: str | None = None, params: ControllerParams | None = None,
                 **param_changes: object) -> Design:
    """The paper's design: REMUS 100 yaw plant, SRWNN on (psi, r), ``r sin(5 t)``, V3.

    Parameters
    ----------
    plant_split : {"linear", "exact", "zero"}, optional
        What the controller knows of the plant; ``params.plant_split`` by default.
    params : ControllerParams, optional
        Section IV / Table 1 by default; ``param_changes`` are applied on top.
    """
    params = ControllerParams() if params is None else params
    if not isinstance(params, ControllerParams):
        raise ValueError(f"params must be a ControllerParams, got {params!r}")
    if plant_split is not None:
        param_changes["plant_split"] = plant_split
    if param_changes:
        params = params.replace(**param_changes)
    return Design(params=params, plant=remus_yaw_plant(params.plant_split), name="paper")


def as_design(design: object = None) -> Design:
    """A :class:`Design` from a Design, a bare ControllerParams (the paper's) or None.

    Raises
    ------
    ValueError
        For anything else, naming the type.
    """
    if design is None:
        return paper_design()
    if isinstance(design, Design):
        return design
    if isinstance(design, ControllerParams):
        return paper_design(params=design)
    raise ValueError(f"design must be a Design or ControllerParams, got {design!r}")
