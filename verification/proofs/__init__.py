"""Exact sympy proofs: V3_dot and Theorem 1, the ultimate bounds of the robust laws, the
attribution of positive V3_dot terms, and the generated derivation."""
