"""The robust-modifications report section on a small case (issue 9, item 5)."""

from __future__ import annotations

from pathlib import Path

import pytest

from srwnn.reproduction.robust import FIGURE_NAME, robust_section
from srwnn.symbolic.design import paper_design


def test_section_markdown_and_figure(tmp_path: Path) -> None:
    md, data = robust_section(tmp_path, paper_design(), horizon=240.0, seeds=2)
    assert md.startswith("## Robust modifications")
    for mod in ("none", "sigma", "e", "projection", "deadzone"):
        assert f"| {mod} |" in md
    assert (tmp_path / FIGURE_NAME).stat().st_size > 1000
    rows = data["rows"]
    assert rows["sigma"]["proved"] and not rows["none"]["proved"]
    assert rows["none"]["theta_slope"][0] > 0
    with pytest.raises(FileExistsError):
        robust_section(tmp_path, paper_design(), horizon=240.0, seeds=2)
