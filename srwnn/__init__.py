"""srwnn: design, verify and export neural-network adaptive backstepping controllers.

The reference design is the controller of the ICROS journal paper (2007): a self-recurrent
wavelet neural network observes the unknown part of an AUV's yaw dynamics and an adaptive
backstepping law steers the vehicle.

The design is one object, :class:`Design` (params, plant, approximator, modification,
disturbance, Lyapunov candidate); :func:`paper_design` is the paper's. Every public function
that takes a design (:mod:`srwnn.public`) accepts a Design, a bare :class:`ControllerParams`
(read as ``paper_design(params=...)``) or nothing (the paper's), and turns it into a Design
once. The contract: ``simulate(design, scenario, A0=...)``, ``simulate(..., backend="c")``,
``derive_adaptation_laws(design)``, ``run_checks(design)``, ``generate_c_package(design,
out_dir)``; ``backstepping_design(StrictFeedbackPlant(f, g, ...), gains, approximators)``
builds an order-n strict-feedback design that every one of them takes (issue 18).

The symbolic core is imported eagerly (CasADi only); the other names load their module on
first use, so ``from srwnn import *`` loads neither sympy, python-flint, matplotlib nor
python-control. ``dir(srwnn)`` lists :data:`__all__`, the public API.
"""

from importlib import import_module
from importlib.metadata import PackageNotFoundError, version

from srwnn.public import (
    build_controller,
    certify,
    certify_region,
    closed_loop,
    compiled_rollout,
    compiled_rollout_batch,
    controller_nlsys,
    controller_rates_function,
    controller_step_function,
    derive_adaptation_laws,
    generate_c_package,
    matched_plant,
    monte_carlo,
    plant_report,
    reproduce,
    run_checks,
    sampled_loop_nlsys,
    simulate,
    state_layout,
    theorem1_verdict,
    vdot3_bound_function,
    vdot3_function,
)
from srwnn.step import CheckedStep
from srwnn.symbolic.design import Design, as_design, paper_design
from srwnn.symbolic.errors import CompilationError, DivergenceError, SrwnnError
from srwnn.symbolic.laws.modifications import MODIFICATIONS, Modification, as_modification
from srwnn.symbolic.laws.strict_feedback.design import backstepping_design
from srwnn.symbolic.networks.approximator import Approximator, srwnn_approximator
from srwnn.symbolic.networks.wavelet import ParameterLayout, srwnn_function
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.plants.remus_yaw import (
    Plant,
    YawModel,
    remus_split,
    remus_yaw_model,
    remus_yaw_plant,
    split_plant,
)
from srwnn.symbolic.plants.strict_feedback import StrictFeedbackPlant
from srwnn.symbolic.scenarios.catalog import Scenario, get_scenario, paper_scenario

try:
    __version__ = version("srwnn")
except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
    __version__ = "0.0.0"

#: Public names (classes and design-free functions) loaded on first use, by their module.
_LAZY = {
    "get_plant": "srwnn.symbolic.plants.library",
    "sway_yaw_plant": "srwnn.symbolic.plants.sway_yaw",
    "remus_6dof_plant": "srwnn.symbolic.plants.remus6dof",
    "SimulationResult": "srwnn.numeric.simulate.results",
    "MonteCarloResult": "srwnn.numeric.simulate.results",
    "CheckResult": "srwnn.verification.checks",
}

#: Lazy names left out of ``__all__``: resolving them imports sympy (their module does).
_NOT_STARRED = ("CheckResult",)


def __getattr__(name: str) -> object:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'srwnn' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)


__all__ = [
    "MODIFICATIONS",
    "Approximator",
    "CheckedStep",
    "CompilationError",
    "ControllerParams",
    "Design",
    "DivergenceError",
    "Modification",
    "ParameterLayout",
    "Plant",
    "PlantModel",
    "Scenario",
    "SrwnnError",
    "StrictFeedbackPlant",
    "YawModel",
    "__version__",
    "as_design",
    "as_modification",
    "backstepping_design",
    "build_controller",
    "certify",
    "certify_region",
    "closed_loop",
    "compiled_rollout",
    "compiled_rollout_batch",
    "controller_nlsys",
    "controller_rates_function",
    "controller_step_function",
    "derive_adaptation_laws",
    "generate_c_package",
    "get_scenario",
    "matched_plant",
    "monte_carlo",
    "paper_design",
    "paper_scenario",
    "plant_report",
    "remus_split",
    "remus_yaw_model",
    "remus_yaw_plant",
    "reproduce",
    "run_checks",
    "sampled_loop_nlsys",
    "simulate",
    "split_plant",
    "srwnn_approximator",
    "srwnn_function",
    "state_layout",
    "theorem1_verdict",
    "vdot3_bound_function",
    "vdot3_function",
    *(name for name in _LAZY if name not in _NOT_STARRED),
]
