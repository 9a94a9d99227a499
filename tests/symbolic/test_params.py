import math

import pytest

from srwnn.symbolic.params import FIELDS, ControllerParams


def test_defaults_are_section_iv_and_table_1():
    p = ControllerParams()
    assert (p.k1, p.k2, p.lambda1, p.lambda2) == (0.5, 0.3, 0.001, 0.01)
    assert (p.T, p.beta) == (0.1, 0.7)
    assert p.delta_max == 0.5 and p.saturated
    assert not p.replace(delta_max=math.inf).saturated


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("k1", 0.0), ("k1", -0.5), ("k2", -1.0), ("lambda1", -1e-3), ("lambda2", -0.01),
        ("T", 0.0), ("T", -0.1), ("beta", -0.1), ("delta_max", 0.0), ("delta_max", -1.0),
        ("k1", math.nan), ("k2", math.inf),
        ("beta", math.inf), ("delta_max", math.nan), ("lambda1", "0.1"), ("k1", True),
    ],
)
def test_bad_values_are_refused_naming_field_and_value(field, value):
    with pytest.raises(ValueError) as err:
        ControllerParams(**{field: value})
    msg = str(err.value)
    assert field in msg and repr(value) in msg


def test_params_are_frozen_and_replace_validates():
    p = ControllerParams()
    with pytest.raises(AttributeError):
        p.k1 = 2.0  # type: ignore[misc]
    with pytest.raises(ValueError, match="k2"):
        p.replace(k2=0)
    assert p.to_dict()["k1"] == 0.5
    assert p.replace(delta_max=math.inf).to_dict()["delta_max"] == "inf"


def test_params_hold_the_gains_only():
    """N_w, the gradient mode, the split and the modification belong to their parts."""
    assert FIELDS == ("k1", "k2", "lambda1", "lambda2", "beta", "T", "delta_max")
    for moved in ("n_wavelets", "gradient", "plant_split", "modification", "sigma1"):
        with pytest.raises(TypeError):
            ControllerParams(**{moved: 1})
        with pytest.raises(ValueError, match=moved):
            ControllerParams().replace(**{moved: 1})
