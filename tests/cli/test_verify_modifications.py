"""`srwnn verify --modification M` on the paper's plant and on sway-yaw (issue 15 item 3):
exit 0 for each registry modification, exit 1 for a flipped modification sign, a wrong
gradient and a user network with a negated dy_dA. The times are measured by
benchmarks/bench_verify.py, never asserted here."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from srwnn.cli import main

ROOT = Path(__file__).resolve().parents[2]

FLIPPED = '''
from dataclasses import dataclass

from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.laws.modifications.sigma import SigmaModification


@dataclass(frozen=True)
class FlippedSigma(SigmaModification):
    """The sigma-modification with its leakage applied with the wrong sign."""

    def rates(self, A_dot, theta_dot, ctx):
        Am, tm = super().rates(A_dot, theta_dot, ctx)
        return 2 * A_dot - Am, 2 * theta_dot - tm


def flipped() -> Design:
    return paper_design(modification=FlippedSigma()).replace(name="flipped sigma")
'''

WRONG_GRADIENT = '''
import casadi as ca

from srwnn.symbolic.design import Design, paper_design
from srwnn.symbolic.networks.approximator import Approximator, srwnn_approximator


def wrong_gradient() -> Design:
    """The SRWNN with a dy_dA whose first entry is dropped, as the law's gradient."""
    net = srwnn_approximator(1, "truncated")
    f = net.function
    x, mem, A = (ca.SX.sym(n, f.numel_in(i)) for i, n in enumerate(("x", "mem", "A")))
    y, mem_next, dy = f(x, mem, A)
    wrong = ca.Function("wrong", [x, mem, A], [y, mem_next, ca.vertcat(0, dy[1:])])
    return paper_design().replace(
        approximator=Approximator(wrong, init=net.init, name="SRWNN, wrong dy_dA"),
        name="wrong gradient")
'''

NEGATED = f'''
import sys
sys.path.insert(0, {str(ROOT / "examples")!r})
from your_own_design import user_design
from srwnn.symbolic.design import Design


def negated() -> Design:
    return user_design(negate_gradient=True).replace(name="negated dy_dA")
'''


def _design_file(tmp_path: Path, module: str, source: str, attribute: str) -> Path:
    (tmp_path / f"{module}.py").write_text(source)
    path = tmp_path / f"{module}.toml"
    path.write_text(f'design = "{module}:{attribute}"\n')
    return path


@pytest.mark.parametrize("plant", ["remus-yaw", "sway-yaw"])
@pytest.mark.parametrize("mod", ["none", "sigma", "e", "projection", "deadzone"])
def test_verify_passes_for_every_modification(plant: str, mod: str,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["verify", "--quick", "--json", "--plant", plant, "--modification", mod]) == 0
    obj = json.loads(capsys.readouterr().out)
    names = [c["name"] for c in obj["checks"]]
    stated = [c for c in obj["checks"] if c["name"].startswith("A_tilde and theta_tilde")]
    assert stated and all(c["data"]["established_by"] == "exact proof" for c in stated)
    assert "the design's graphs are finite on its operating box" in names
    assert any(n.startswith("short turn") for n in names) is (plant == "sway-yaw")
    skipped = {s["name"]: s["reason"] for s in obj["skipped"]}
    if mod != "none":  # the paper's Theorem 1 is skipped with its reason, not failed
        assert "eqs. (25)-(26)" in skipped["V3_dot bound and Theorem 1"]


def test_a_flipped_modification_sign_exits_1(tmp_path: Path) -> None:
    """Run as a user would: a --design FILE naming a Modification subclass, in a fresh
    process."""
    path = _design_file(tmp_path, "flipmod", FLIPPED, "flipped")
    run = subprocess.run([sys.executable, "-m", "srwnn", "verify", "--quick", "--json",
                          "--design", str(path)], capture_output=True, text=True,
                         timeout=900, cwd=tmp_path)
    assert run.returncode == 1, run.stderr[-2000:]
    obj = json.loads(run.stdout)
    failed = [c["name"] for c in obj["checks"] if not c["passed"]]
    assert obj["design"]["name"] == "flipped sigma"
    assert any(n.startswith("A_tilde and theta_tilde terms = the sigma stated terms")
               for n in failed), failed


@pytest.mark.parametrize(("module", "source", "attribute", "expected"), [
    ("wronggrad", WRONG_GRADIENT, "wrong_gradient", "derived laws = eqs. (25)-(26)"),
    ("negated", NEGATED, "negated", "dy_dA vs finite differences"),
])
def test_a_wrong_gradient_exits_1(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                  module: str, source: str, attribute: str, expected: str
                                  ) -> None:
    path = _design_file(tmp_path, module, source, attribute)
    assert main(["verify", "--quick", "--json", "--design", str(path)]) == 1
    failed = [c["name"] for c in json.loads(capsys.readouterr().out)["checks"]
              if not c["passed"]]
    assert any(n.startswith(expected) or expected in n for n in failed), failed
