"""Figures 4-7: the right data in the right panel, PNG files, no silent overwrite."""

from __future__ import annotations

from dataclasses import replace

import matplotlib.pyplot as plt
import numpy as np
import pytest

from srwnn.numeric.plots.paper import panel_figure, plot_section_iv, plot_sensitivity, plot_v3
from srwnn.numeric.simulate.run import simulate
from srwnn.symbolic.design import paper_design
from srwnn.symbolic.scenarios.catalog import paper_scenario

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def runs():
    a = simulate(paper_design(), replace(paper_scenario(False), horizon=3.0), seed=0)
    b = simulate(paper_design(), replace(paper_scenario(True), horizon=3.0), seed=0)
    return a, b


@pytest.mark.parametrize(("number", "attr"), [(5, "E1"), (6, "r"), (7, "delta")])
def test_panel_plots_the_signal(runs, number: int, attr: str) -> None:
    a, _ = runs
    fig = panel_figure(number, "a", a)
    line = fig.axes[0].get_lines()[0]
    np.testing.assert_allclose(line.get_ydata(), getattr(a, attr))
    assert f"Fig. {number}(a)" in fig.axes[0].get_title()
    plt.close(fig)


def test_fig4_has_reference_and_heading(runs) -> None:
    _, b = runs
    fig = panel_figure(4, "b", b)
    ys = [ln.get_ydata() for ln in fig.axes[0].get_lines()]
    np.testing.assert_allclose(ys[0], b.psi_d)
    np.testing.assert_allclose(ys[1], b.psi)
    assert "with external" in fig.axes[0].get_title()
    plt.close(fig)


def test_bad_panel() -> None:
    with pytest.raises(ValueError, match="number"):
        panel_figure(3, "a", None)
    with pytest.raises(ValueError, match="panel"):
        panel_figure(4, "c", None)


def test_writes_eight_panels_and_refuses_overwrite(runs, tmp_path) -> None:
    a, b = runs
    paths = plot_section_iv(a, b, tmp_path)
    assert {f"fig{n}{p}" for n in (4, 5, 6, 7) for p in "ab"} <= set(paths)
    for p in paths.values():
        assert p.read_bytes()[:8] == PNG
    with pytest.raises(FileExistsError):
        plot_section_iv(a, b, tmp_path)
    plot_section_iv(a, b, tmp_path, overwrite=True)
    v = plot_v3({"x": (a.t, a.E1**2)}, tmp_path / "v3.png")
    assert v.read_bytes()[:8] == PNG
    s = plot_sensitivity(np.array([1e-3, 1e-2]), {"m": (np.ones(2), 2 * np.ones(2),
                                                        3 * np.ones(2))},
                         "lambda1", tmp_path / "s.png", paper=0.007)
    assert s.read_bytes()[:8] == PNG
