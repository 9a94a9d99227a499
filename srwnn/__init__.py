"""srwnn: design, verify and export SRWNN adaptive backstepping controllers.

The reference design is the controller of the ICROS journal paper (2007): a self-recurrent
wavelet neural network observes the unknown part of an AUV's yaw dynamics and an adaptive
backstepping law steers the vehicle.

The symbolic core is imported eagerly (CasADi only). Names whose modules need sympy,
python-flint, matplotlib, python-control or a C compiler load on first use.
"""

from importlib import import_module
from importlib.metadata import PackageNotFoundError, version

from srwnn.numeric.initial import initial_weights
from srwnn.symbolic.controller import controller_rates_function, controller_step_function
from srwnn.symbolic.errors import CompilationError, DivergenceError, SrwnnError
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plant import Plant, YawModel, remus_yaw_model, split_plant
from srwnn.symbolic.scenarios import Scenario, get_scenario, paper_scenario
from srwnn.symbolic.wavelet_network import ParameterLayout, srwnn_function

try:
    __version__ = version("srwnn")
except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
    __version__ = "0.0.0"

#: Public names loaded on first use, by the module that holds them.
_LAZY = {
    # derive and verify (issue 3)
    "vdot3_function": "srwnn.symbolic.error_dynamics",
    "vdot3_bound_function": "srwnn.symbolic.error_dynamics",
    "closed_loop": "srwnn.symbolic.error_dynamics",
    "derive_adaptation_laws": "srwnn.symbolic.law_derivation",
    "run_checks": "srwnn.verification.checks",
    "CheckResult": "srwnn.verification.checks",
    "theorem1_verdict": "srwnn.verification.proofs",
    "certify_region": "srwnn.verification.certificate",
    # simulate and reproduce (issue 4)
    "simulate": "srwnn.numeric.simulate",
    "monte_carlo": "srwnn.numeric.simulate",
    "SimulationResult": "srwnn.numeric.simulate",
    "MonteCarloResult": "srwnn.numeric.simulate",
    "controller_nlsys": "srwnn.numeric.control_systems",
    "closed_loop_nlsys": "srwnn.numeric.control_systems",
    "teacher_plant": "srwnn.symbolic.teacher",
    "TeacherPlant": "srwnn.symbolic.teacher",
    "reproduce": "srwnn.commands.reproduce",
    # the generated C controller (issue 5)
    "generate_c_package": "srwnn.numeric.codegen",
    "build_controller": "srwnn.numeric.compiled",
    "compiled_rollout": "srwnn.numeric.compiled",
    "compiled_rollout_batch": "srwnn.numeric.compiled",
}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'srwnn' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "CompilationError",
    "ControllerParams",
    "DivergenceError",
    "ParameterLayout",
    "Plant",
    "Scenario",
    "SrwnnError",
    "YawModel",
    "__version__",
    "controller_rates_function",
    "controller_step_function",
    "get_scenario",
    "initial_weights",
    "paper_scenario",
    "remus_yaw_model",
    "split_plant",
    "srwnn_function",
    *_LAZY,
]
