"""Proofs on a plant that wraps the heading error: made on the chart |E1| < pi.

Without :func:`srwnn.verification.proofs.sympy_loop.proof_chart` the closed form of V3_dot
held on no wrapping plant (sympy cannot see atan2(sin E1, cos E1) = E1) and the saturation
exhibit picked a state 7 rad off the reference, where the wrapped error is another number.
"""

from __future__ import annotations

from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.plants.sway_yaw import sway_yaw_plant
from srwnn.verification.proofs.attribution import attribution
from srwnn.verification.proofs.cancellation import adaptation_hooks, cancellation_check
from srwnn.verification.proofs.sympy_loop import proof_chart


def _design() -> Design:
    return Design(plant=sway_yaw_plant(), name="sway-yaw")


def test_cancellation_and_closed_form_hold_on_the_chart() -> None:
    d = _design()
    assert d.plant.wrap_heading and not proof_chart(d).plant.wrap_heading
    r = cancellation_check(d.replace(beta=0.0))
    assert r.passed, r.detail
    assert "|E1| < pi" in r.detail


def test_attribution_is_established_on_a_wrapping_plant() -> None:
    terms = attribution(_design())
    assert all(t.established for t in terms), [(t.name, t.figure) for t in terms]


def test_attribution_exhibits_hold_for_large_gains() -> None:
    """A tuned design (K1 ~ 20, beta ~ 9) once failed the exhibits: E2 = beta/4 was past
    where the boundary-layer term outweighs -K2 E2^2, and at E2 = -3 the -K1 E1_dot term
    made the limit lower V3_dot; the exhibits now search a few states."""
    d = paper_design(k1=19.6, k2=0.36, lambda1=0.73, lambda2=0.93, beta=9.3)
    terms = attribution(d)
    assert all(t.established for t in terms), [(t.name, t.figure) for t in terms]


def test_a_wrong_law_still_fails_on_the_chart() -> None:
    """The chart does not make the proof lenient: a flipped eq. (25) on the wrapping plant
    leaves every A_tilde term."""
    flipped = adaptation_hooks()["flipped_sign"]
    r = cancellation_check(_design().replace(beta=0.0), adaptation=flipped)
    assert not r.passed and r.figure == 9, r.detail
