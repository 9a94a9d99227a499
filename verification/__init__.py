"""Checks that can fail: exact proofs, interval certificates, Lyapunov checks along
trajectories and hypothesis strategies for property tests."""
