# %%
"""A Lyapunov-decrease property test of your design, with srwnn's hypothesis strategies.

The ideal case of Theorem 1: the plant's uncertainty is a teacher network the design's own
network can represent, beta = 0, no saturation. Then V3 must never increase along the
continuous closed loop, for every draw of gains, adaptation rates and seeds. The same check
fails on a design with a flipped adaptation sign (the last lines show it).

Replace ``paper_design()`` by your own Design to test it the same way.

Run: python examples/lyapunov_property_test.py      (or collect it with pytest)
"""

from hypothesis import given, settings

from srwnn.symbolic.design import Design, paper_design
from srwnn.verification.trajectory.lyapunov import (
    check_continuous_decrease,
    flipped_adaptation_graph,
)
from srwnn.verification.trajectory.strategies import designs, seeds

BASE = paper_design()


# %%
@settings(max_examples=10, deadline=None, database=None)
@given(design=designs(BASE), seed=seeds())
def test_v3_never_increases(design: Design, seed: int) -> None:
    check = check_continuous_decrease(design, seed=seed % 10_000, horizon=1.0, h=2e-3)
    assert check.passed, check.detail


# %%
if __name__ == "__main__":
    test_v3_never_increases()
    print("V3 never increased on 10 random designs")
    wrong = check_continuous_decrease(BASE.replace(beta=0.0, delta_max=float("inf")),
                                      horizon=1.0, h=2e-3,
                                      controller=flipped_adaptation_graph)
    print(f"flipped adaptation sign: passed={wrong.passed}, "
          f"largest V3 increase {wrong.figure:.3g}")
    assert not wrong.passed
