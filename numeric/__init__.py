"""Evaluation, integration, simulation, C code generation, compilation, loading and plots."""
