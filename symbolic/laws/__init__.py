"""Control and adaptation laws: eq. (24), the laws solved from V3, robust modifications,
Lyapunov candidates and the closed-loop error dynamics."""
