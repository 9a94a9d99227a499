"""Independent oracles of the network gradient (sympy, finite differences)."""
