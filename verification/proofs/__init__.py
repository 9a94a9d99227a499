"""Exact sympy proofs: the closed loop in sympy, the A_tilde cancellation, Theorem 1, the laws
solved from V3, the ultimate bounds of the robust laws, the attribution of positive V3_dot
terms, and the generated derivation."""
