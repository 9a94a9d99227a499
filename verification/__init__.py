"""Checks that can fail: exact proofs, interval certificates, oracles, Lyapunov checks along
trajectories and hypothesis strategies for property tests.

The one result type is :mod:`srwnn.verification.result` (``CheckResult``); the registry that
declares which checks apply to a design, in terms of its parts, is
:mod:`srwnn.verification.checks`. The rooms: ``proofs/`` (sympy), ``certificates/`` (interval
arithmetic, the C package's certificate), ``oracles/`` (independent computations the graphs
must meet), ``trajectory/`` (the matched case along runs, drift, strategies) and ``plants/``
(docs/architecture.md).
"""
