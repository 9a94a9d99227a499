"""Hypothesis strategies for property tests of SRWNN backstepping designs.

For users' own tests (``hypothesis`` is a test dependency, imported only here)::

    from hypothesis import given
    from srwnn.verification.trajectory.strategies import controller_params, yaw_states

    @given(controller_params(), yaw_states())
    def test_my_property(params, x): ...   # paper_design(params=params)

For a design of one's own (any plant size, any network), draw around it::

    from srwnn.verification.trajectory.strategies import designs, plant_states, step_inputs

    @given(designs(my_design), plant_states(my_design), step_inputs(my_design))
    def test_my_design(design, x, inputs): ...

Ranges are those where the design is meant to work: positive gains over a few decades,
headings within +-pi, yaw rates within what REMUS reaches, SRWNN weights as Section IV draws
them (a, m, w in [-1, 1], d bounded away from 0).
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.networks.approximator import srwnn_parameter_layout
from srwnn.symbolic.networks.wavelet import ParameterLayout
from srwnn.symbolic.params import ControllerParams

__all__ = [
    "controller_params",
    "designs",
    "estimator_weights",
    "gains",
    "lambdas",
    "memories",
    "network_weights",
    "plant_states",
    "references",
    "seeds",
    "step_inputs",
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
    *, beta: float | None = 0.0, delta_max: float = math.inf,
) -> st.SearchStrategy[ControllerParams]:
    """Validated :class:`ControllerParams` with drawn gains and adaptation gains.

    For a whole design drawn around a base, see :func:`designs`.

    Parameters
    ----------
    beta : float or None
        Fixed boundary layer (default 0, the ideal case of Theorem 1); ``None`` draws it from
        ``[0.01, 2]``.
    delta_max : float
        Fixed rudder limit.
    """
    beta_st = st.just(beta) if beta is not None else st.floats(0.01, 2.0, **_FLOAT)
    return st.builds(
        lambda k, lam, b: ControllerParams(
            k1=k[0], k2=k[1], lambda1=lam[0], lambda2=lam[1], beta=b, delta_max=delta_max),
        gains(), lambdas(), beta_st,
    )


def yaw_states(psi: float = math.pi, r: float = 1.5) -> st.SearchStrategy[np.ndarray]:
    """States ``[psi, r]`` with ``|psi| <= psi`` rad and ``|r| <= r`` rad/s."""
    return st.tuples(st.floats(-psi, psi, **_FLOAT), st.floats(-r, r, **_FLOAT)).map(
        np.array)


def references(amplitude: float = 3.0) -> st.SearchStrategy[np.ndarray]:
    """Reference triples ``[psi_d, psi_d_dot, psi_d_ddot]``."""
    f = st.floats(-amplitude, amplitude, **_FLOAT)
    return st.tuples(f, f, f).map(np.array)


def _weights(lay: ParameterLayout, theta: st.SearchStrategy[float], d_min: float
             ) -> st.SearchStrategy[np.ndarray]:
    u = st.floats(-1.0, 1.0, **_FLOAT)
    nq = lay.n_pairs
    return st.builds(
        lambda a, m, d, th, w: lay.pack(a=a, m=m, d=d, theta=th, w=w),
        st.lists(u, min_size=lay.n_inputs, max_size=lay.n_inputs),
        st.lists(u, min_size=nq, max_size=nq),
        st.lists(st.floats(d_min, 1.0, **_FLOAT), min_size=nq, max_size=nq),
        st.lists(theta, min_size=nq, max_size=nq),
        st.lists(u, min_size=lay.n_wavelets, max_size=lay.n_wavelets),
    )


def teacher_weights(n_wavelets: int = 1, d_min: float = 0.2) -> st.SearchStrategy[np.ndarray]:
    """Teacher weights ``A*`` (eq. 9 order) with ``theta* = 0`` (a static network)."""
    return _weights(ParameterLayout(2, n_wavelets), st.just(0.0), d_min)


def estimator_weights(n_wavelets: int = 1, d_min: float = 0.2, theta: float = 0.5
                      ) -> st.SearchStrategy[np.ndarray]:
    """Estimator weights ``A_hat`` with self-feedback weights in ``[-theta, theta]``."""
    return _weights(ParameterLayout(2, n_wavelets), st.floats(-theta, theta, **_FLOAT), d_min)


def theta_u_estimates(hi: float = 2.0) -> st.SearchStrategy[np.ndarray]:
    """Non-negative estimates ``theta_u_hat`` (3) of the error-bound weights."""
    f = st.floats(0.0, hi, **_FLOAT)
    return st.tuples(f, f, f).map(np.array)


def seeds() -> st.SearchStrategy[int]:
    """Seeds of a network's initial-weight draw (``Approximator.init``)."""
    return st.integers(0, 2**31 - 1)


def designs(
    base: Design, *, beta: float | None = 0.0, delta_max: float | None = math.inf,
) -> st.SearchStrategy[Design]:
    """``base`` with drawn gains and adaptation gains.

    The plant, network, disturbance, Lyapunov candidate, N_w, gradient mode and period stay
    the base's; ``(K1, K2)`` come from :func:`gains`, ``(lambda1, lambda2)`` from
    :func:`lambdas`.

    Parameters
    ----------
    base : Design
    beta : float or None
        Fixed boundary layer (default 0, the ideal case of Theorem 1); ``None`` draws it
        from ``[0.01, 2]``.
    delta_max : float or None
        Fixed rudder limit (default none, the proof's unsaturated law); ``None`` keeps the
        base's.
    """
    base = require_design(base, "base")
    beta_st = st.just(beta) if beta is not None else st.floats(0.01, 2.0, **_FLOAT)
    dmax = base.params.delta_max if delta_max is None else delta_max
    return st.builds(
        lambda k, lam, b: base.replace(k1=k[0], k2=k[1], lambda1=lam[0], lambda2=lam[1],
                                       beta=b, delta_max=dmax),
        gains(), lambdas(), beta_st,
    )


def plant_states(design: Design, *, psi: float = math.pi,
                 r: float = 1.5, other: float = 1.0) -> st.SearchStrategy[np.ndarray]:
    """Plant states of ``design``'s size: heading entries within ``psi``, ``r``, others
    within ``other`` (where the plant does not say which entries are the heading, all
    within ``other``)."""
    design = require_design(design)
    idx = design.plant.heading_index or ()
    bounds = [other] * design.plant.n_states
    for i, b in zip(idx, (psi, r), strict=False):
        bounds[i] = b
    return st.tuples(*[st.floats(-b, b, **_FLOAT) for b in bounds]).map(np.array)


def network_weights(design: Design, *, d_min: float = 0.2, theta: float = 0.5,
                    bound: float = 1.0) -> st.SearchStrategy[np.ndarray]:
    """Weights ``A_hat`` of ``design``'s network.

    The SRWNN's (``approximator.family == "srwnn"``, the eq. 9 layout) as
    :func:`estimator_weights` (``d >= d_min``, self-feedback within ``theta``); another
    network's from its own initial draw (``Approximator.init``) with a drawn seed, or uniform
    in ``[-bound, bound]`` when it has none.
    """
    net = require_design(design).approximator
    if net.family == "srwnn":
        return _weights(srwnn_parameter_layout(net), st.floats(-theta, theta, **_FLOAT), d_min)
    if net.init is not None:
        return seeds().map(lambda s: net.draw(np.random.default_rng(s)))
    f = st.floats(-bound, bound, **_FLOAT)
    return st.lists(f, min_size=net.n_A, max_size=net.n_A).map(np.array)


def memories(design: Design, bound: float = 1.0) -> st.SearchStrategy[np.ndarray]:
    """Network memories of ``design``'s size (possibly 0) within ``[-bound, bound]``."""
    n = require_design(design).approximator.n_mem
    f = st.floats(-bound, bound, **_FLOAT)
    return st.lists(f, min_size=n, max_size=n).map(lambda v: np.array(v, dtype=float))


def step_inputs(design: Design, *, psi: float = math.pi,
                r: float = 1.5, sensitivity: float = 0.1
                ) -> st.SearchStrategy[tuple[np.ndarray, ...]]:
    """Arguments of ``controller_step_function(design)``: ``(x, ref, A, mem, theta_u)``.

    ``x`` is the measured heading ``[psi, r]``; in the recurrent gradient mode a sixth
    entry, ``dmem_dA`` (``n_mem x n_A``, within ``sensitivity``).
    """
    design = require_design(design)
    parts = [yaw_states(psi, r), references(), network_weights(design), memories(design),
             theta_u_estimates()]
    net = design.approximator
    if net.recurrent:
        f = st.floats(-sensitivity, sensitivity, **_FLOAT)
        parts.append(st.lists(f, min_size=net.n_mem * net.n_A, max_size=net.n_mem * net.n_A)
                     .map(lambda v: np.array(v).reshape(net.n_mem, net.n_A, order="F")))
    return st.tuples(*parts)
