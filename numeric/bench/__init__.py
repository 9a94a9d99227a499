"""The measurements of ``srwnn bench``: timers, step and rollout speed, plants, modifications."""
