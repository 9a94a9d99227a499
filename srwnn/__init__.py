"""srwnn: design, verify and export SRWNN adaptive backstepping controllers.

The reference design is the controller of the ICROS journal paper (2007): a self-recurrent
wavelet neural network observes the unknown part of an AUV's yaw dynamics and an adaptive
backstepping law steers the vehicle.

The symbolic core is imported eagerly (CasADi only). Every other public name loads its
module on first use; the few whose modules import sympy, python-flint, matplotlib or
python-control are thin forwarding functions here, so that ``from srwnn import *`` loads
none of those. ``dir(srwnn)`` lists :data:`__all__`, the public API.

The design contract: ``simulate(design, scenario, A0=...)``, ``simulate(..., backend="c")``,
``derive_adaptation_laws(design)``, ``run_checks(design)``, ``generate_c_package(design,
out_dir)``, with a :class:`Design` of a :class:`PlantModel` and an :class:`Approximator`.
"""

from collections.abc import Callable
from importlib import import_module
from importlib.metadata import PackageNotFoundError, version

from srwnn.numeric.initial import initial_weights
from srwnn.symbolic.controller import controller_rates_function, controller_step_function
from srwnn.symbolic.errors import CompilationError, DivergenceError, SrwnnError
from srwnn.symbolic.networks.wavelet import ParameterLayout, srwnn_function
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants.remus_yaw import Plant, YawModel, remus_yaw_model, split_plant
from srwnn.symbolic.scenarios.catalog import Scenario, get_scenario, paper_scenario

try:
    __version__ = version("srwnn")
except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
    __version__ = "0.0.0"

#: Public names loaded on first use, by the module that holds them.
_LAZY = {
    # the design as one object (issue 8)
    "Design": "srwnn.symbolic.design",
    "PlantModel": "srwnn.symbolic.plants.model",
    "Approximator": "srwnn.symbolic.networks.approximator",
    "paper_design": "srwnn.symbolic.design",
    "as_design": "srwnn.symbolic.design",
    "remus_yaw_plant": "srwnn.symbolic.plants.model",
    "get_plant": "srwnn.symbolic.plants.library",
    "state_layout": "srwnn.numeric.state",
    # derive and verify (issue 3)
    "vdot3_function": "srwnn.symbolic.laws.error_dynamics",
    "vdot3_bound_function": "srwnn.symbolic.laws.error_dynamics",
    "closed_loop": "srwnn.symbolic.laws.error_dynamics",
    "derive_adaptation_laws": "srwnn.symbolic.law_derivation",
    "CheckResult": "srwnn.verification.checks",
    # simulate and reproduce (issue 4)
    "simulate": "srwnn.numeric.simulate.run",
    "monte_carlo": "srwnn.numeric.simulate.run",
    "SimulationResult": "srwnn.numeric.simulate.results",
    "MonteCarloResult": "srwnn.numeric.simulate.results",
    "teacher_plant": "srwnn.symbolic.plants.matched",
    "TeacherPlant": "srwnn.symbolic.plants.matched",
    "reproduce": "srwnn.commands.reproduce",
    # the generated C controller (issue 5)
    "generate_c_package": "srwnn.numeric.codegen.package",
    "build_controller": "srwnn.numeric.codegen.load",
    "compiled_rollout": "srwnn.numeric.codegen.load",
    "compiled_rollout_batch": "srwnn.numeric.codegen.load",
    # the plant library (issue 10)
    "sway_yaw_plant": "srwnn.symbolic.plants.sway_yaw",
    "remus_6dof_plant": "srwnn.symbolic.plants.remus6dof",
    "plant_report": "srwnn.verification.plants.checks",
}


#: Public functions whose modules import sympy/flint/matplotlib/control: forwarded on call.
_FORWARDED = {
    "run_checks": "srwnn.verification.checks",
    "theorem1_verdict": "srwnn.verification.proofs.theorem1",
    "certify_region": "srwnn.verification.certificates.region",
    "controller_nlsys": "srwnn.numeric.simulate.control_systems",
    "closed_loop_nlsys": "srwnn.numeric.simulate.control_systems",
}

#: Lazy names left out of ``__all__``: resolving them imports sympy (their module does).
_NOT_STARRED = ("CheckResult",)


def _forwarder(name: str, module: str) -> Callable[..., object]:
    def forward(*args: object, **kwargs: object) -> object:
        return getattr(import_module(module), name)(*args, **kwargs)

    forward.__name__ = forward.__qualname__ = name
    forward.__module__ = __name__
    forward.__doc__ = (f"Forward to :func:`{module}.{name}` (imported on the first call; "
                       f"``help({module}.{name})`` for its parameters).")
    forward.__srwnn_target__ = f"{module}:{name}"  # type: ignore[attr-defined]
    return forward


globals().update({name: _forwarder(name, mod) for name, mod in _FORWARDED.items()})


def __getattr__(name: str) -> object:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'srwnn' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)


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
    *_FORWARDED,
    *(name for name in _LAZY if name not in _NOT_STARRED),
]
