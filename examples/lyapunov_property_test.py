# %%
"""A Lyapunov-decrease property test of your design, with srwnn's hypothesis strategies.

The ideal case of Theorem 1: the plant's uncertainty is a teacher network the SRWNN can
represent, beta = 0, no saturation. Then V3 must never increase along the continuous closed
loop, for every draw of gains, adaptation rates and seeds. The same check fails on a design
with a flipped adaptation sign (the last lines show it).

Run: python examples/lyapunov_property_test.py      (or collect it with pytest)
"""

from hypothesis import given, settings

from srwnn.symbolic.params import ControllerParams
from srwnn.verification.trajectory.lyapunov import (
    check_continuous_decrease,
    flipped_adaptation_graph,
)
from srwnn.verification.trajectory.strategies import controller_params, seeds


# %%
@settings(max_examples=10, deadline=None, database=None)
@given(params=controller_params(), seed=seeds())
def test_v3_never_increases(params: ControllerParams, seed: int) -> None:
    check = check_continuous_decrease(params, seed=seed % 10_000, horizon=1.0, h=2e-3)
    assert check.passed, check.detail


# %%
if __name__ == "__main__":
    test_v3_never_increases()
    print("V3 never increased on 10 random designs")
    wrong = check_continuous_decrease(ControllerParams(), horizon=1.0, h=2e-3,
                                      design=flipped_adaptation_graph)
    print(f"flipped adaptation sign: passed={wrong.passed}, "
          f"largest V3 increase {wrong.figure:.3g}")
