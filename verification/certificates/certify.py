"""``srwnn.certify``: the sampled certificate, measured against its falsifier.

:func:`certify` proves the invariant set (:func:`srwnn.verification.certificates.sampled.
certify`) and, unless told not to, searches the compiled loop for the worst case
(:func:`srwnn.verification.certificates.falsify.falsify`) so that ``worst_observed_deg`` and
``tightness = E1_max_deg / worst_observed_deg`` are measured, not hoped for. A worst case
above the bound means the certificate is wrong: it is reported as ``violated`` (and the
tests fail on it).
"""

from __future__ import annotations

import math

from srwnn.symbolic.design import require_design
from srwnn.verification.certificates.falsify import falsify
from srwnn.verification.certificates.sampled import certify as prove
from srwnn.verification.certificates.sampled import not_covered
from srwnn.verification.certificates.sampled_claim import DEFAULT_HORIZON, SampledCertificate


def certify(design: object = None, reference_class: object = "0.2,0.05,0.02", *,
            precision: str = "double", quick: bool = False, falsify_runs: int | None = None,
            cma_budget: int | None = None, horizon: float = DEFAULT_HORIZON,
            falsify_horizon: float = 150.0, seed: int = 0) -> SampledCertificate:
    """Certify the sampled loop of ``design`` over ``reference_class`` and falsify it.

    Parameters
    ----------
    design : Design
    reference_class : "P0,P1,P2" or ReferenceClass
        ``|psi_d| <= P0`` (rad), ``|psi_d_dot| <= P1`` (rad/s), ``|psi_d_ddot| <= P2``.
    precision : {"double", "single"}
    quick : bool
        Coarse grid; 1200 Monte Carlo runs and 64 CMA-ES evaluations by default.
    falsify_runs, cma_budget : int, optional
        Monte Carlo runs (default 10^4) and CMA-ES evaluations (default 320); ``0`` runs
        skip the falsification (``worst_observed_deg`` is then null).
    horizon : float
        Horizon (s) of a weight set that needs one (projection's ball).
    falsify_horizon : float
        Length of each falsification run (s).

    Returns
    -------
    SampledCertificate
        ``to_dict()`` is the ``srwnn certify --json`` contract.
    """
    design = require_design(design)
    cert = prove(design, reference_class, precision=precision, quick=quick, horizon=horizon)
    runs = (1200 if quick else 10_000) if falsify_runs is None else falsify_runs
    budget = (64 if quick else 320) if cma_budget is None else cma_budget
    if not_covered(design):  # a loop the map is not of (the falsifier's starts are eq. 24's)
        runs = 0
    if runs > 0:
        f = falsify(design, cert.reference, runs=runs, cma_budget=budget, precision=precision,
                    horizon=falsify_horizon, seed=seed)
        cert.worst_observed_deg = math.degrees(f.worst)
        out = f.to_dict()
        out["violated"] = bool(cert.proved and f.worst > cert.E1_max)
        out["worst_run_E1"] = f.worst_run["E1"]
        out["worst_run_t"] = f.worst_run["t"]
        out["monte_carlo_envelope"] = f.envelope
        cert.falsification = out
        if not cert.proved and math.isfinite(f.worst):
            cert.reason += f" (worst observed |E1| = {math.degrees(f.worst):.3g} deg)"
    return cert
