"""Pure CasADi graph builders: the SRWNN, the plant, the reference, the control and
adaptation laws, the controller, the Lyapunov functions and the named scenarios."""
