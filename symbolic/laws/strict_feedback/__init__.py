"""The order-n strict-feedback adaptive backstepping law (issue 18): its law object, the
virtual-control chain, the closed loop and the laws solved from V_n, the design factory."""
