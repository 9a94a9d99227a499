"""Baseline controllers: backstepping without (or with other) networks, PID and ISMC."""
