"""Checks along simulated trajectories: V3 of the matched case, weight drift, and the
hypothesis strategies for property tests."""
