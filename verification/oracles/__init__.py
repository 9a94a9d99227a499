"""Independent oracles: the network gradient (sympy, finite differences), the sampled update
(one Euler step) and the robust modifications' typed operators."""
