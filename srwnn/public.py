"""The public edge: every public function of srwnn that takes a design.

Each accepts a :class:`~srwnn.symbolic.design.Design`, a bare
:class:`~srwnn.symbolic.params.ControllerParams` (read as ``paper_design(params=...)``) or
nothing (the paper's design), turns it into a Design once (:func:`as_design`), and calls
the function of the subpackage with that Design; below this edge everything takes a Design.

The symbolic functions are imported here (CasADi only). Those of :mod:`srwnn.numeric` and
:mod:`srwnn.verification` are looked up on the first call (:func:`_target`), so that
``import srwnn`` and ``from srwnn import *`` load neither sympy, python-flint, matplotlib nor
python-control.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from importlib import import_module
from pathlib import Path

import casadi as ca

from srwnn.step import CheckedStep
from srwnn.symbolic import controller as symbolic_controller
from srwnn.symbolic import law_derivation
from srwnn.symbolic.design import Design, as_design
from srwnn.symbolic.laws import closed_loop as closed_laws
from srwnn.symbolic.laws import error_dynamics
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plants import matched
from srwnn.symbolic.plants.model import PlantModel
from srwnn.symbolic.scenarios.reference import paper_reference

#: What a public function takes as its design.
DesignLike = Design | ControllerParams | None


def _target(module: str, name: str) -> Callable[..., object]:
    """The function ``name`` of ``module``, imported on the first call (a heavy module)."""
    return getattr(import_module(module), name)


def _folded(design: DesignLike, approximator: object = None, lyapunov: object = None
            ) -> Design:
    """``as_design(design)`` with an ``approximator=`` / ``lyapunov=`` given at the edge."""
    design = as_design(design)
    changes = {k: v for k, v in (("approximator", approximator), ("lyapunov", lyapunov))
               if v is not None}
    return design.replace(**changes) if changes else design


# ---- symbolic -------------------------------------------------------------------------

def controller_step_function(design: DesignLike = None) -> CheckedStep:
    """One sample of the discrete controller of ``design``, as a checked callable.

    ``step(x, ref, A, mem, theta_u[, dmem_dA]) -> (delta, A_next, mem_next,
    theta_u_next[, dmem_dA_next])`` (NumPy arrays, ``delta`` a float): eq. (24) with the
    current weights, then one Euler step of the adaptation laws (eqs. 25-26) over ``T``.
    A NaN or inf in any input, or an input of the wrong length, raises ``ValueError``
    naming it; a non-finite signal of the sample raises
    :class:`srwnn.numeric.simulate.evaluate.NonFiniteSignalError`. No non-finite input
    becomes a rudder command.

    ``step.function`` is the raw CasADi Function
    (:func:`srwnn.symbolic.controller.controller_step_function`), for graph work
    (code generation, ``map``, AD): it is **unchecked** (CasADi's saturation turns a NaN
    heading into a finite rudder command).
    """
    return CheckedStep(as_design(design))


def controller_rates_function(design: DesignLike = None) -> ca.Function:
    """The continuous-time controller of ``design``
    (:func:`srwnn.symbolic.controller.controller_rates_function`; an unchecked Function)."""
    return symbolic_controller.controller_rates_function(as_design(design))


def derive_adaptation_laws(design: DesignLike = None, *, approximator: object = None,
                           lyapunov: object = None,
                           gains: Mapping[str, object] | None = None) -> object:
    """Derive the adaptation laws of ``design`` from its Lyapunov candidate
    (:func:`srwnn.symbolic.law_derivation.derive_adaptation_laws`).

    ``approximator`` (an Approximator or a bare ``(x, mem, A) -> (y, mem_next, dy_dA)``
    Function) and ``lyapunov`` replace the design's own.
    """
    return law_derivation.derive_adaptation_laws(_folded(design, approximator, lyapunov),
                                              gains=gains)


def closed_loop(design: DesignLike = None, *, approximator: object = None,
                lyapunov: object = None, **options: object) -> object:
    """The continuous closed loop of ``design`` and V1, V2, V3 with their rates
    (:func:`srwnn.symbolic.laws.closed_loop.closed_loop`; ``options``: ``gains``,
    ``adaptation``, ``saturated``, ``held_delta``)."""
    return closed_laws.closed_loop(_folded(design, approximator, lyapunov), **options)


def vdot3_function(design: DesignLike = None, *, approximator: object = None) -> ca.Function:
    """V3 (eq. 27) and V3_dot along the closed loop of ``design``
    (:func:`srwnn.symbolic.laws.closed_loop.vdot3_function`)."""
    return closed_laws.vdot3_function(_folded(design, approximator))


def vdot3_bound_function(design: DesignLike = None, *,
                         gains: Mapping[str, object] | None = None) -> ca.Function:
    """The proved upper bound of V3_dot at the design's gains
    (:func:`srwnn.symbolic.laws.error_dynamics.vdot3_bound_function`)."""
    return error_dynamics.vdot3_bound_function(as_design(design), gains=gains)


def matched_plant(design: DesignLike, A_star: object,
                  heading: Callable[[ca.SX], ca.SX] = paper_reference) -> PlantModel:
    """The matched-case plant of ``design``: its nominal model plus its own network with
    weights ``A_star`` (:func:`srwnn.symbolic.plants.matched.matched_plant`;
    :func:`srwnn.symbolic.plants.matched.teacher_weights` draws ``A_star`` from a seed)."""
    return matched.matched_plant(as_design(design), A_star, heading)


# ---- numeric and verification (imported on the first call) -----------------------------

def simulate(design: DesignLike = None, scenario: object = None, **options: object) -> object:
    """Simulate the sampled closed loop of ``design`` over the scenario
    (:func:`srwnn.numeric.simulate.run.simulate`; ``options``: ``seed``, ``A0``,
    ``backend``)."""
    return _target("srwnn.numeric.simulate.run", "simulate")(as_design(design), scenario,
                                                             **options)


def monte_carlo(design: DesignLike = None, scenario: object = None, seeds: object = 100,
                **options: object) -> object:
    """The closed loop of ``design`` for many seeds of the initial weights
    (:func:`srwnn.numeric.simulate.run.monte_carlo`; ``options``: ``backend``, ``progress``,
    ``skip_diverged``)."""
    return _target("srwnn.numeric.simulate.run", "monte_carlo")(as_design(design), scenario,
                                                                seeds, **options)


def state_layout(design: DesignLike = None) -> object:
    """The closed-loop state layout of ``design`` (:func:`srwnn.numeric.state.state_layout`)."""
    return _target("srwnn.numeric.state", "state_layout")(as_design(design))


def generate_c_package(design: DesignLike, out: str | Path, scenario: object = None,
                       **options: object) -> object:
    """Write the C package of ``design`` into ``out``
    (:func:`srwnn.numeric.codegen.package.generate_c_package`; ``options``: ``seed``,
    ``force``, ``precision``, ``target``, ``certificate``)."""
    return _target("srwnn.numeric.codegen.package", "generate_c_package")(
        as_design(design), out, scenario, **options)


def build_controller(design: DesignLike = None, scenario: object = None,
                     **options: object) -> object:
    """Generate, compile (cached) and load the C controller of ``design``
    (:func:`srwnn.numeric.codegen.load.build_controller`)."""
    return _target("srwnn.numeric.codegen.load", "build_controller")(as_design(design),
                                                                     scenario, **options)


def compiled_rollout(design: DesignLike, scenario: object, n_steps: int) -> object:
    """The compiled rollout of ``design`` (:func:`srwnn.numeric.codegen.load.compiled_rollout`)."""
    return _target("srwnn.numeric.codegen.load", "compiled_rollout")(as_design(design),
                                                                     scenario, n_steps)


def compiled_rollout_batch(design: DesignLike, scenario: object, n_steps: int) -> object:
    """Batched compiled rollouts of ``design``
    (:func:`srwnn.numeric.codegen.load.compiled_rollout_batch`)."""
    return _target("srwnn.numeric.codegen.load", "compiled_rollout_batch")(
        as_design(design), scenario, n_steps)


def controller_nlsys(design: DesignLike = None) -> object:
    """The discrete controller of ``design`` as a ``control.nlsys``
    (:func:`srwnn.numeric.simulate.control_systems.controller_nlsys`)."""
    return _target("srwnn.numeric.simulate.control_systems", "controller_nlsys")(
        as_design(design))


def sampled_loop_nlsys(design: DesignLike = None, scenario: object = None) -> object:
    """The sampled plant loop of ``design`` as a ``control.nlsys``
    (:func:`srwnn.numeric.simulate.control_systems.sampled_loop_nlsys`)."""
    return _target("srwnn.numeric.simulate.control_systems", "sampled_loop_nlsys")(
        as_design(design), scenario)


def run_checks(design: DesignLike = None, **options: object) -> object:
    """Every check that applies to ``design`` (:func:`srwnn.verification.checks.run_checks`;
    ``options``: ``quick``, ``trajectory``)."""
    return _target("srwnn.verification.checks", "run_checks")(as_design(design), **options)


def theorem1_verdict(design: DesignLike = None) -> dict[str, object]:
    """What Theorem 1 gives for ``design``, as proved by sympy
    (:func:`srwnn.verification.proofs.theorem1.theorem1_verdict`)."""
    return _target("srwnn.verification.proofs.theorem1", "theorem1_verdict")(as_design(design))


def certify_region(design: DesignLike = None, *args: object, **options: object) -> object:
    """The interval certificate of the V3_dot bound of ``design``
    (:func:`srwnn.verification.certificates.region.certify_region`)."""
    return _target("srwnn.verification.certificates.region", "certify_region")(
        as_design(design), *args, **options)


def certify(design: DesignLike = None, reference_class: object = "0.2,0.05,0.02",
            **options: object) -> object:
    """The certificate of the sampled, saturated loop of ``design`` as generated, measured
    against its falsifier (:func:`srwnn.verification.certificates.certify.certify`;
    ``options``: ``precision``, ``quick``, ``falsify_runs``, ``cma_budget``, ``horizon``)."""
    return _target("srwnn.verification.certificates.certify", "certify")(
        as_design(design), reference_class, **options)


def plant_report(plant: str, coefficients: Mapping[str, float] | None = None
                 ) -> dict[str, object]:
    """Every check and figure of the library plant ``plant``
    (:func:`srwnn.verification.plants.checks.plant_report`)."""
    return _target("srwnn.verification.plants.checks", "plant_report")(plant, coefficients)


def reproduce(out: str | Path, design: DesignLike = None, **options: object
              ) -> dict[str, object]:
    """Reproduce Section IV for ``design`` into ``out``
    (:func:`srwnn.reproduction.run.reproduce`; ``options``: ``seeds``, ``sweep_seeds``,
    ``quick``, ``compare_seeds``, ``force``, ``progress``, ``log``)."""
    return _target("srwnn.reproduction.run", "reproduce")(out, as_design(design), **options)


#: Every function above, by name, with the function of the subpackage it calls.
TARGETS: dict[str, str] = {
    "controller_step_function": "srwnn.symbolic.controller",
    "controller_rates_function": "srwnn.symbolic.controller",
    "derive_adaptation_laws": "srwnn.symbolic.law_derivation",
    "closed_loop": "srwnn.symbolic.laws.closed_loop",
    "vdot3_function": "srwnn.symbolic.laws.closed_loop",
    "vdot3_bound_function": "srwnn.symbolic.laws.error_dynamics",
    "matched_plant": "srwnn.symbolic.plants.matched",
    "simulate": "srwnn.numeric.simulate.run",
    "monte_carlo": "srwnn.numeric.simulate.run",
    "state_layout": "srwnn.numeric.state",
    "generate_c_package": "srwnn.numeric.codegen.package",
    "build_controller": "srwnn.numeric.codegen.load",
    "compiled_rollout": "srwnn.numeric.codegen.load",
    "compiled_rollout_batch": "srwnn.numeric.codegen.load",
    "controller_nlsys": "srwnn.numeric.simulate.control_systems",
    "sampled_loop_nlsys": "srwnn.numeric.simulate.control_systems",
    "run_checks": "srwnn.verification.checks",
    "theorem1_verdict": "srwnn.verification.proofs.theorem1",
    "certify_region": "srwnn.verification.certificates.region",
    "certify": "srwnn.verification.certificates.certify",
    "plant_report": "srwnn.verification.plants.checks",
    "reproduce": "srwnn.reproduction.run",
}

__all__ = ["TARGETS", *TARGETS]
