"""Every output names its design (issue 15 item 2): the fingerprint test.

Every subcommand runs with ``--json`` on a sway-yaw ``--design FILE`` and on the user design
of examples/your_own_design.py (examples/nomoto.toml): each output's top-level ``"design"``
has the fingerprint ``srwnn design --show --json`` prints for the same options, every
``"fingerprint"`` anywhere in it is that one (tune's ``"tuned_design"``, the design it
found, excepted: that one is the written file's), and neither the paper's fingerprint nor
its name appears anywhere (a silent fallback to the paper's design would carry them).
A subcommand that does not apply to a design refuses it in one line (exit 2), saying why.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from srwnn import cli
from srwnn.numeric import diagnostics
from srwnn.symbolic.design import paper_design

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
HEX = re.compile(r"^[0-9a-f]{64}$")

#: Outputs where a fingerprint is not the given design's by design, and why.
OTHER_DESIGNS = {"tuned_design": "the design tune found (the written file's)"}

#: (subcommand, design file) pairs that refuse, with the word their one line must hold.
REFUSED = {("bench", "nomoto.toml"): "SRWNN",  # bench times the SRWNN's N_w series
           # tune's output file names srwnn's own parts (tables); it cannot state a user's
           # Python objects, so --out is refused before the search (tune without --out runs)
           ("tune", "nomoto.toml"): "cannot be written"}


@pytest.fixture(scope="module")
def sway_yaw_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("designs") / "sway.toml"
    path.write_text('name = "sway-yaw under test"\n\n[plant]\nname = "sway-yaw"\n\n'
                    "[params]\nk1 = 0.6\n")
    return path


@pytest.fixture(autouse=True)
def _small(monkeypatch: pytest.MonkeyPatch, tmp_path_factory: pytest.TempPathFactory) -> None:
    monkeypatch.setattr(diagnostics, "SWEEP_LAMBDA1", (1e-3,))  # reproduce's sweep, small
    monkeypatch.setenv("SRWNN_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "fp-cache"))


def _json(argv: list[str], capsys) -> tuple[int, object, list[str]]:
    rc = cli.main(argv)
    cap = capsys.readouterr()
    err = cap.err.strip().splitlines()
    return rc, (json.loads(cap.out) if cap.out.strip().startswith("{") else None), err


def _fingerprints(obj: object, path: str = "") -> list[tuple[str, str]]:
    """Every ``(path, fingerprint)`` in a JSON object, outside :data:`OTHER_DESIGNS`."""
    out = []
    if isinstance(obj, dict):
        for key, value in obj.items():
            if key in OTHER_DESIGNS:
                continue
            if key == "fingerprint" and isinstance(value, str) and HEX.match(value):
                out.append((path, value))
            out += _fingerprints(value, f"{path}.{key}")
    elif isinstance(obj, list):
        for i, value in enumerate(obj):
            out += _fingerprints(value, f"{path}[{i}]")
    return out


def _names_only(obj: object, design: dict, what: str) -> None:
    assert isinstance(obj, dict) and obj.get("design") == design, (what, obj and obj.get(
        "design"))
    prints = _fingerprints(obj)
    assert prints and all(fp == design["fingerprint"] for _, fp in prints), (what, prints)
    paper = paper_design()
    assert paper.fingerprint() not in json.dumps(obj), what  # no section of the paper's
    if design["name"] != paper.name:
        named = _named_paper(obj)
        assert not named, (what, named)


def _named_paper(obj: object, path: str = "") -> list[str]:
    """Paths of objects named "paper" that are not a scenario (the paper's scenario is a
    manoeuvre any design may run)."""
    out = []
    if isinstance(obj, dict):
        if obj.get("name") == "paper" and not path.rsplit(".", 1)[-1].startswith("scenario"):
            out.append(path)
        for key, value in obj.items():
            out += _named_paper(value, f"{path}.{key}")
    elif isinstance(obj, list):
        for i, value in enumerate(obj):
            out += _named_paper(value, f"{path}[{i}]")
    return out


def _commands(design: Path, out: Path) -> dict[str, list[str]]:
    d = ["--design", str(design)]
    return {
        "derive": ["derive", "--json", *d],
        "verify": ["verify", "--quick", "--json", *d],
        "simulate": ["simulate", "--json", "--horizon", "10", *d],
        "simulate --seeds": ["simulate", "--json", "--seeds", "2", "--horizon", "10",
                             "--no-progress", *d],
        "compare": ["compare", "--json", "--scenario", "gentle-sine", "--seeds", "1",
                    "--no-progress", *d],
        "tune": ["tune", "--json", "--budget", "4", "--train-seeds", "1", "--holdout-seeds",
                 "1", "--horizon", "10", "--long-horizon", "20", "--workers", "1",
                 "--no-progress", "--out", str(out / "tune"), *d],
        "bench": ["bench", "--quick", "--json", "--wavelets", "1", "--repeats", "1",
                  "--monte-carlo", "0", "--sections", "", *d],
        "codegen": ["codegen", "--json", "--no-certificate", "--out", str(out / "c"), *d],
        "reproduce": ["reproduce", "--json", "--quick", "--seeds", "2", "--sweep-seeds", "1",
                      "--compare-seeds", "1", "--out", str(out / "r"), *d],
    }


@pytest.mark.parametrize("which", ["sway-yaw", "nomoto.toml"])
def test_every_output_names_the_design_it_was_given(which, sway_yaw_file, tmp_path,
                                                    capsys) -> None:
    design_file = sway_yaw_file if which == "sway-yaw" else EXAMPLES / which
    rc, shown, _ = _json(["design", "--show", "--json", "--design", str(design_file)], capsys)
    assert rc == 0 and HEX.match(shown["design"]["fingerprint"])
    ident = shown["design"]
    assert ident["fingerprint"] != paper_design().fingerprint()
    for name, argv in _commands(design_file, tmp_path).items():
        rc, out, err = _json(argv, capsys)
        refused = REFUSED.get((name, design_file.name))
        if refused:
            assert rc == 2 and len(err) == 1 and refused in err[0], (name, err)
            if name != "tune":
                continue
            argv = [a for a in argv if a not in ("--out", str(tmp_path / "tune"))]
            rc, out, err = _json(argv, capsys)
        assert rc in (0, 1) and out is not None, (name, rc, err[-3:])  # 1: a check failed
        _names_only(out, ident, name)
        if name == "codegen":
            manifest = json.loads((tmp_path / "c" / "srwnn_manifest.json").read_text())
            _names_only(manifest, ident, "srwnn_manifest.json")
        if name == "reproduce":
            summary = json.loads((tmp_path / "r" / "summary.json").read_text())
            _names_only(summary, ident, "summary.json")
        if name == "tune" and (tmp_path / "tune").exists():  # the result loads, named
            written = next((tmp_path / "tune").glob("*design*.toml"))
            rc, found, err = _json(["design", "--show", "--json", "--design", str(written)],
                                   capsys)
            assert rc == 0, err
            assert found["design"] == out["tuned_design"]
            assert found["plant"] == shown["plant"]  # the same plant, network, modification
            assert found["approximator"] == shown["approximator"]
            rc, sim, err = _json(["simulate", "--json", "--horizon", "5", "--design",
                                  str(written)], capsys)
            assert rc == 0 and sim["design"] == found["design"], err
