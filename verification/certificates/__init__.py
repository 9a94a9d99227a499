"""Interval certificates and rigorous bounds: the V3_dot region, the ultimate-bound set,
the C step's rounding, and the certificate a C package carries."""
