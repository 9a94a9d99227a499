"""Networks that observe Omega: the Approximator, the SRWNN of eqs. (6)-(9), input maps."""
