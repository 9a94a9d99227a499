"""Checks that can fail: exact proofs, interval certificates, Lyapunov checks along
trajectories and hypothesis strategies for property tests."""

# Hypothesis strategies (issue 4): loaded on first use, so that importing
# srwnn.verification never needs hypothesis, which is only a test dependency.
_STRATEGIES = (
    "controller_params", "designs", "estimator_weights", "gains", "lambdas", "references", "seeds",
    "teacher_weights", "theta_u_estimates", "yaw_states",
    "designs", "memories", "network_weights", "plant_states", "step_inputs",
)


# Checks of issue 3, also loaded on first use (they import sympy and python-flint).
_CHECKS = {
    "CheckResult": "checks", "CheckList": "checks", "run_checks": "checks",
    "registry": "checks", "theorem1_verdict": "proofs",
    "cancellation_check": "proofs", "certify_region": "certificate",
    "AttributionTerm": "attribution", "function_to_sympy": "sympy_bridge",
}


def __getattr__(name: str) -> object:
    if name in _CHECKS:
        import importlib

        return getattr(importlib.import_module(f"srwnn.verification.{_CHECKS[name]}"), name)
    if name in _STRATEGIES:
        from srwnn.verification import strategies

        return getattr(strategies, name)
    raise AttributeError(f"module 'srwnn.verification' has no attribute {name!r}")
