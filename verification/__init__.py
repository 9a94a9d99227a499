"""Checks that can fail: exact proofs, interval certificates, Lyapunov checks along
trajectories and hypothesis strategies for property tests.

The registry of checks and their one result type are :mod:`srwnn.verification.checks`;
the rooms are ``proofs/``, ``certificates/``, ``trajectory/``, ``oracles/`` and ``plants/``
(docs/architecture.md).
"""
