"""The SRWNN's zero-output start: the paper's draw with the output weights at 0."""

import numpy as np
import pytest

from srwnn.cli import main
from srwnn.design_file import load_design_file
from srwnn.numeric.tuning.files import write_design
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.networks.approximator import srwnn_approximator, srwnn_parameter_layout


def test_zero_output_start_is_the_paper_draw_without_output_weights(tmp_path):
    paper, zero = srwnn_approximator(2), srwnn_approximator(2, start="zero-output")
    sl = srwnn_parameter_layout(zero).slices
    a, b = paper.init(np.random.default_rng(5)), zero.init(np.random.default_rng(5))
    assert np.all(b[sl["a"]] == 0) and np.all(b[sl["w"]] == 0)
    for k in ("m", "d", "theta"):
        assert np.array_equal(a[sl[k]], b[sl[k]])
    y, _, _ = zero.function(np.array([0.3, -0.1]), np.zeros(zero.n_mem), b)
    assert float(y) == 0.0
    assert "start" not in paper.describe()["options"]
    d = paper_design().replace(approximator=zero)
    assert d.fingerprint() != paper_design(n_wavelets=2).fingerprint()
    write_design(tmp_path / "d.toml", d, {})
    assert load_design_file(tmp_path / "d.toml").fingerprint() == d.fingerprint()
    with pytest.raises(ValueError, match="start"):
        srwnn_approximator(1, start="nowhere")


def test_cli_option(capsys):
    assert main(["design", "--show", "--json", "--srwnn-start", "zero-output"]) == 0
    assert "zero-output" in capsys.readouterr().out
