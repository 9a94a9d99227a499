"""Run an exported FMU with FMPy: the controller FMU in a loop with the plant, or the loop FMU.

FMI 2.0 and FMI 3.0 alike (:class:`Slave` hides the difference: ``setReal`` against
``setFloat64``, the callbacks).

FMPy (a test dependency, ``pip install 'srwnn[test]'``) is the importing tool here, as
Simulink, Dymola or OpenModelica would be elsewhere. :func:`cosimulate_controller` drives the
controller FMU with ``fmpy.simulate_fmu``; after each communication step its callback
integrates the design's plant over the period with the command held, by the same RK4 graph
the package's sampled loop uses (:func:`srwnn.numeric.simulate.rollout.rk4_hold`, with the
design's disturbance), sets the next sample's inputs (the plant's heading and the scenario's
reference triple) and reads the next command. :func:`cosimulate_closed_loop` simulates the
closed-loop FMU on its own. Both return the trajectories on the sample grid, to compare with
:func:`srwnn.numeric.simulate.run.simulate`.
"""

from __future__ import annotations

import shutil
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from srwnn.numeric.fmu.model_description import INPUTS
from srwnn.numeric.simulate.rollout import active_disturbance, rk4_hold
from srwnn.numeric.simulate.run import check_samples, initial_state
from srwnn.numeric.state import state_layout
from srwnn.symbolic.design import Design
from srwnn.symbolic.scenarios.catalog import Scenario, paper_scenario
from srwnn.symbolic.scenarios.reference import reference_triple


@dataclass(frozen=True)
class CoSimulation:
    """Trajectories of an FMU run on the sample grid ``t_n = n T``, ``n < n_steps``.

    Attributes
    ----------
    t, psi, r, delta : numpy.ndarray
        Time, heading and yaw rate read at ``t_n``, the command held over ``[t_n, t_n+T]``.
    states : numpy.ndarray
        ``(n_steps + 1) x n_states``: the FMU's state variables (``A_hat``, ``mem``,
        ``theta_u_hat``) at ``t_0 .. t_N``.
    state_names : tuple of str
    log : dict
        Closed loop: every output of the FMU by name (``E1``, ``psi_d``, ...), per sample.
    """

    t: np.ndarray
    psi: np.ndarray
    r: np.ndarray
    delta: np.ndarray
    states: np.ndarray
    state_names: tuple[str, ...]
    log: dict[str, np.ndarray]


def _fmpy() -> object:
    try:
        import fmpy
        import fmpy.fmi2  # noqa: F401 - the slave classes
        import fmpy.fmi3  # noqa: F401
        import fmpy.simulation  # noqa: F401
    except ImportError as exc:  # pragma: no cover - fmpy is a test dependency
        raise ImportError("running an FMU needs FMPy: pip install 'srwnn[test]' (or fmpy)"
                          ) from exc
    return fmpy


def _state_names(md: object) -> tuple[str, ...]:
    return tuple(v.name for v in md.modelVariables if v.causality == "local")


class Slave:
    """An FMPy co-simulation instance of an extracted FMU, FMI 2.0 or 3.0.

    Parameters
    ----------
    md : fmpy.model_description.ModelDescription
    folder : str
        The extracted FMU.
    logger : callable, optional
        ``logger(status, message)`` for every message the FMU logs.
    """

    def __init__(self, md: object, folder: str,
                 logger: Callable[[int, str], None] | None = None) -> None:
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave

        self.md = md
        self.fmi3 = md.fmiVersion.startswith("3")
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        cls = FMU3Slave if self.fmi3 else FMU2Slave
        self.fmu = cls(guid=md.guid, unzipDirectory=folder, instanceName="srwnn",
                       modelIdentifier=md.coSimulation.modelIdentifier)
        if self.fmi3:
            def log3(env: object, status: int, category: bytes, message: bytes) -> None:
                if logger is not None:
                    logger(int(status), message.decode("utf-8", "replace"))

            self.fmu.instantiate(logMessage=log3)
        else:
            self.fmu.instantiate(callbacks=callbacks(logger))

    def start(self, t0: float = 0.0) -> Slave:
        """Set up the experiment at ``t0`` and pass initialization mode; return ``self``."""
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=t0)
        else:
            self.fmu.setupExperiment(startTime=t0)
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        return self

    def set(self, names: list[str], values: list[float]) -> None:
        """Set real variables by name."""
        vrs = [self.vr[n] for n in names]
        (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)(vrs, list(values))

    def get(self, names: list[str]) -> list[float]:
        """Read real variables by name."""
        vrs = [self.vr[n] for n in names]
        return list((self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal)(vrs))

    def step(self, t: float, h: float) -> None:
        """One ``doStep`` at ``t`` of size ``h``."""
        self.fmu.doStep(t, h)


def plant_period_function(design: Design, scenario: Scenario) -> ca.Function:
    """``(x, delta, t) -> x(t + T)``: the design's plant over one period with the command held.

    The RK4 of the package's sampled loop (``scenario.substeps`` steps, the design's
    disturbance where the scenario has one).
    """
    x = ca.SX.sym("x", design.plant.n_states)
    delta = ca.SX.sym("delta")
    t = ca.SX.sym("t")
    x_next = rk4_hold(design.plant, x, delta, t, design.params.T, scenario.substeps,
                      active_disturbance(design, scenario))
    return ca.Function("plant_period", [x, delta, t], [x_next], ["x", "delta", "t"], ["x_next"])


def reference_function(scenario: Scenario) -> ca.Function:
    """``t -> [psi_d, psi_d_dot, psi_d_ddot]`` of the scenario (the graph the loop uses)."""
    t = ca.SX.sym("t")
    return ca.Function("reference", [t], [reference_triple(t, scenario.heading)], ["t"],
                       ["ref"])


def cosimulate_controller(path: str | Path, design: Design, scenario: Scenario | None = None,
                          *, seed: int = 0,
                          logger: Callable[[int, str], None] | None = None) -> CoSimulation:
    """``fmpy.simulate_fmu`` of the controller FMU at ``path``, in a loop with the plant.

    Parameters
    ----------
    path : str or pathlib.Path
        A controller FMU of ``design`` (``export_fmu(design, path, kind="controller")``).
    design : Design
        The design whose plant closes the loop (the one the FMU was exported from).
    scenario : Scenario, optional
        The paper scenario by default: reference, disturbance, horizon, initial heading.
    seed : int
        The plant starts as ``simulate(seed=seed)`` does; the FMU's weights start at its
        ``A0`` start values (the seed it was exported with).
    logger : callable, optional
        ``logger(status, message)`` for every message the FMU logs.

    Returns
    -------
    CoSimulation

    Raises
    ------
    fmpy.fmi1.FMICallException
        An FMU call returned an error status (its message went to ``logger``).
    """
    fmpy = _fmpy()
    from fmpy.model_description import read_model_description

    if not isinstance(design, Design):
        raise ValueError(f"design must be a srwnn Design, got {type(design).__name__}")
    scenario = paper_scenario() if scenario is None else scenario
    T = design.params.T
    n_steps = check_samples(scenario, T)
    z0, _ = initial_state(design, scenario, seed)
    x = z0[state_layout(design).slices["x"]]
    plant = plant_period_function(design, scenario)
    reference = reference_function(scenario)
    md = read_model_description(str(path), validate=True)
    inputs = [name for name, _, _ in INPUTS]
    tmp = tempfile.mkdtemp(prefix="srwnn-fmpy-")
    try:
        fmpy.extract(str(path), tmp)
        slave = Slave(md, tmp, logger)
        rows = {"t": [], "psi": [], "r": [], "delta": []}

        def read(t: float, x: np.ndarray) -> None:
            y = design.plant.heading(x)
            psi, r = float(y[0]), float(y[1])
            slave.set(inputs, [psi, r, *np.asarray(reference(t)).ravel().tolist()])
            rows["t"].append(t)
            rows["psi"].append(psi)
            rows["r"].append(r)
            rows["delta"].append(slave.get(["delta"])[0])

        state = {"x": x, "n": 0}

        def step_finished(time: float, recorder: object) -> bool:
            # The FMU has committed sample n; the plant moves over [t_n, t_n + T] under the
            # command of t_n, and the next sample's inputs are set at t_{n+1} = (n + 1) T.
            n = state["n"]
            state["x"] = np.asarray(plant(state["x"], rows["delta"][n], n * T)).ravel()
            state["n"] = n + 1
            if n + 1 < n_steps:
                read((n + 1) * T, state["x"])
            return True

        slave.start(0.0)
        read(0.0, x)
        res = fmpy.simulate_fmu(
            str(path), start_time=0.0, stop_time=n_steps * T, output_interval=T,
            output=list(_state_names(md)), fmu_instance=slave.fmu, initialize=False,
            model_description=md, step_finished=step_finished)
        slave.fmu.freeInstance()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    names = _state_names(md)
    states = np.column_stack([res[n] for n in names])
    return CoSimulation(np.asarray(rows["t"]), np.asarray(rows["psi"]), np.asarray(rows["r"]),
                        np.asarray(rows["delta"]), states, names, {})


def cosimulate_closed_loop(path: str | Path, horizon: float | None = None, *,
                           logger: Callable[[int, str], None] | None = None) -> CoSimulation:
    """``fmpy.simulate_fmu`` of a closed-loop FMU over ``horizon`` (its default experiment's).

    Returns
    -------
    CoSimulation
        ``log`` holds every output per sample ``t_0 .. t_{N-1}``.
    """
    fmpy = _fmpy()
    from fmpy.model_description import read_model_description

    md = read_model_description(str(path), validate=True)
    T = float(md.defaultExperiment.stepSize)
    stop = float(md.defaultExperiment.stopTime if horizon is None else horizon)
    n_steps = int(round(stop / T))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    names = _state_names(md)
    tmp = tempfile.mkdtemp(prefix="srwnn-fmpy-")
    try:
        fmpy.extract(str(path), tmp)
        slave = Slave(md, tmp, logger)
        res = fmpy.simulate_fmu(str(path), start_time=0.0, stop_time=n_steps * T,
                                output_interval=T, output=outputs + list(names),
                                fmu_instance=slave.fmu, model_description=md)
        slave.fmu.freeInstance()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    # The recorder reads the outputs at t_0 .. t_N; a sample's log belongs to its t_n < t_N.
    log = {n: np.asarray(res[n][:n_steps], dtype=float) for n in outputs}
    return CoSimulation(np.asarray(res["time"][:n_steps]), log.get("psi"), log.get("r"),
                        log["delta"], np.column_stack([res[n] for n in names]), names, log)


def callbacks(logger: Callable[[int, str], None] | None) -> object:
    """FMI 2.0 callbacks whose logger (formatted by FMPy's native proxy) calls ``logger``."""
    from ctypes import byref

    from fmpy import calloc, free
    from fmpy.fmi2 import (
        fmi2CallbackAllocateMemoryTYPE,
        fmi2CallbackFreeMemoryTYPE,
        fmi2CallbackFunctions,
        fmi2CallbackLoggerTYPE,
    )
    from fmpy.logging import addLoggerProxy

    def log(env: object, name: bytes, status: int, category: bytes, message: bytes) -> None:
        if logger is not None:
            logger(int(status), message.decode("utf-8", "replace"))

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(log)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(cb))
    return cb
