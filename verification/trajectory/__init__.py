"""Checks along simulated trajectories of the design's matched case (V3, cases a-c), weight
drift, and the hypothesis strategies for property tests."""
