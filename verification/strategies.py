"""Hypothesis strategies for property tests of SRWNN backstepping designs.

For users' own tests (``hypothesis`` is a test dependency, imported only here)::

    from hypothesis import given
    from srwnn.verification.strategies import controller_params, yaw_states

    @given(controller_params(), yaw_states())
    def test_my_property(params, x): ...

Ranges are those where the design is meant to work: positive gains over a few decades,
headings within +-pi, yaw rates within what REMUS reaches, SRWNN weights as Section IV draws
them (a, m, w in [-1, 1], d bounded away from 0).
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.wavelet_network import ParameterLayout

__all__ = [
    "controller_params",
    "designs",
    "estimator_weights",
    "gains",
    "lambdas",
    "references",
    "seeds",
    "teacher_weights",
    "theta_u_estimates",
    "yaw_states",
]

_FLOAT = {"allow_nan": False, "allow_infinity": False}


def _log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(math.log10(lo), math.log10(hi), **_FLOAT).map(lambda e: 10.0**e)


def gains(lo: float = 0.05, hi: float = 5.0) -> st.SearchStrategy[tuple[float, float]]:
    """Backstepping gains ``(K1, K2)``, log-uniform in ``[lo, hi]``."""
    return st.tuples(_log_uniform(lo, hi), _log_uniform(lo, hi))


def lambdas(lo: float = 1e-4, hi: float = 1.0) -> st.SearchStrategy[tuple[float, float]]:
    """Adaptation gains ``(lambda1, lambda2)``, log-uniform in ``[lo, hi]``."""
    return st.tuples(_log_uniform(lo, hi), _log_uniform(lo, hi))


def controller_params(
    *, beta: float | None = 0.0, delta_max: float = math.inf, n_wavelets: int = 1,
    plant_split: str = "linear",
) -> st.SearchStrategy[ControllerParams]:
    """Validated :class:`ControllerParams` with drawn gains and adaptation gains.

    Parameters
    ----------
    beta : float or None
        Fixed boundary layer (default 0, the ideal case of Theorem 1); ``None`` draws it from
        ``[0.01, 2]``.
    delta_max, n_wavelets, plant_split
        Fixed fields.
    """
    beta_st = st.just(beta) if beta is not None else st.floats(0.01, 2.0, **_FLOAT)
    return st.builds(
        lambda k, lam, b: ControllerParams(
            k1=k[0], k2=k[1], lambda1=lam[0], lambda2=lam[1], beta=b, delta_max=delta_max,
            n_wavelets=n_wavelets, plant_split=plant_split),
        gains(), lambdas(), beta_st,
    )


def designs(base: object | None = None, **params_kw: object) -> st.SearchStrategy[object]:
    """Designs with drawn gains: ``base`` (a Design; the paper's by default) with the
    params of :func:`controller_params` (``params_kw`` passed on) put in.

    The plant, network, disturbance and Lyapunov candidate stay ``base``'s, so a property
    of a user's design is tested over its gains::

        @given(designs(my_design, beta=None))
        def test_my_property(design): ...
    """
    from srwnn.symbolic.design import as_design

    design = as_design(base)
    if "plant_split" not in params_kw and design.is_srwnn:
        params_kw["plant_split"] = design.params.plant_split
    if "n_wavelets" not in params_kw:
        params_kw["n_wavelets"] = design.params.n_wavelets
    return controller_params(**params_kw).map(lambda p: design.replace(
        params=p.replace(T=design.params.T, gradient=design.params.gradient)))


def yaw_states(psi: float = math.pi, r: float = 1.5) -> st.SearchStrategy[np.ndarray]:
    """States ``[psi, r]`` with ``|psi| <= psi`` rad and ``|r| <= r`` rad/s."""
    return st.tuples(st.floats(-psi, psi, **_FLOAT), st.floats(-r, r, **_FLOAT)).map(
        np.array)


def references(amplitude: float = 3.0) -> st.SearchStrategy[np.ndarray]:
    """Reference triples ``[psi_d, psi_d_dot, psi_d_ddot]``."""
    f = st.floats(-amplitude, amplitude, **_FLOAT)
    return st.tuples(f, f, f).map(np.array)


def _weights(n_wavelets: int, theta: st.SearchStrategy[float], d_min: float
             ) -> st.SearchStrategy[np.ndarray]:
    lay = ParameterLayout(2, n_wavelets)
    u = st.floats(-1.0, 1.0, **_FLOAT)
    nq = lay.n_pairs
    return st.builds(
        lambda a, m, d, th, w: lay.pack(a=a, m=m, d=d, theta=th, w=w),
        st.lists(u, min_size=2, max_size=2), st.lists(u, min_size=nq, max_size=nq),
        st.lists(st.floats(d_min, 1.0, **_FLOAT), min_size=nq, max_size=nq),
        st.lists(theta, min_size=nq, max_size=nq),
        st.lists(u, min_size=n_wavelets, max_size=n_wavelets),
    )


def teacher_weights(n_wavelets: int = 1, d_min: float = 0.2) -> st.SearchStrategy[np.ndarray]:
    """Teacher weights ``A*`` (eq. 9 order) with ``theta* = 0`` (a static network)."""
    return _weights(n_wavelets, st.just(0.0), d_min)


def estimator_weights(n_wavelets: int = 1, d_min: float = 0.2, theta: float = 0.5
                      ) -> st.SearchStrategy[np.ndarray]:
    """Estimator weights ``A_hat`` with self-feedback weights in ``[-theta, theta]``."""
    return _weights(n_wavelets, st.floats(-theta, theta, **_FLOAT), d_min)


def theta_u_estimates(hi: float = 2.0) -> st.SearchStrategy[np.ndarray]:
    """Non-negative estimates ``theta_u_hat`` (3) of the error-bound weights."""
    f = st.floats(0.0, hi, **_FLOAT)
    return st.tuples(f, f, f).map(np.array)


def seeds() -> st.SearchStrategy[int]:
    """Seeds of :func:`srwnn.numeric.initial.initial_weights`."""
    return st.integers(0, 2**31 - 1)
