"""Every example is a notebook too: paired with its script (jupytext, percent format), in
sync with it, and executed cell by cell in a Jupyter kernel (nbclient) so it cannot rot."""

from __future__ import annotations

from pathlib import Path

import pytest

jupytext = pytest.importorskip("jupytext")
nbclient = pytest.importorskip("nbclient")
nbformat = pytest.importorskip("nbformat")

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SCRIPTS = sorted(EXAMPLES.glob("*.py"))


def _sources(nb: object) -> list[tuple[str, str]]:
    return [(c.cell_type, c.source.strip()) for c in nb.cells]


def _execute(nb: object, cwd: Path) -> object:
    client = nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": str(cwd)}})
    return client.execute()


def test_every_script_has_its_notebook() -> None:
    assert len(SCRIPTS) >= 5
    assert sorted(p.stem for p in EXAMPLES.glob("*.ipynb")) == [p.stem for p in SCRIPTS]
    assert 'formats = "ipynb,py:percent"' in (EXAMPLES / "jupytext.toml").read_text()


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_notebook_is_in_sync_with_its_script(script: Path) -> None:
    """`jupytext --sync examples/*.py` after editing a script; this fails until then."""
    paired = nbformat.read(script.with_suffix(".ipynb"), as_version=4)
    from_script = jupytext.read(script, fmt="py:percent")
    assert len(from_script.cells) > 1, "the script has no # %% cells"
    assert _sources(paired) == _sources(from_script)


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_notebook_executes(script: Path, tmp_path: Path) -> None:
    nb = nbformat.read(script.with_suffix(".ipynb"), as_version=4)
    done = _execute(nb, tmp_path)
    printed = [o.get("text", "") for c in done.cells if c.cell_type == "code"
               for o in c.outputs if o.get("output_type") == "stream"]
    assert "".join(printed).strip(), "the notebook printed nothing"
    # hypothesis keeps its cache in .hypothesis/ wherever it runs; nothing else is written
    left = [p.name for p in tmp_path.iterdir() if p.name != ".hypothesis"]
    assert not left, f"the notebook wrote into its working folder: {left}"


def test_a_failing_cell_fails_the_execution(tmp_path: Path) -> None:
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("print('ok')"),
                                         nbformat.v4.new_code_cell("assert 1 == 2, 'rot'")])
    with pytest.raises(nbclient.exceptions.CellExecutionError, match="rot"):
        _execute(nb, tmp_path)
