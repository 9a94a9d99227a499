"""Adding a plant or a robust modification is one new module plus one registry line
(docs/architecture.md, "where to add"; issue 15 item 7).

Each test writes the new module to a temporary folder, adds the one registry line (here a
``monkeypatch.setitem`` of that very registry), and runs ``srwnn verify`` and
``srwnn simulate`` on it through the CLI, as a user's new part would run.
"""

from __future__ import annotations

import importlib
import json
import sys
import textwrap

import pytest

from srwnn.cli import main
from srwnn.symbolic.laws.modifications import MODIFICATIONS
from srwnn.symbolic.plants.library import PLANTS

TOY_MODIFICATION = '''
"""A toy robust modification: leakage on theta_u_hat only (a one-module extension)."""
from dataclasses import dataclass

import casadi as ca

from srwnn.symbolic.laws.modifications.base import Modification, RateContext


@dataclass(frozen=True)
class ThetaLeak(Modification):
    leak: float = 0.5

    name = "theta-leak"
    title = "leakage on theta_u_hat only"
    reference = "a test"
    help = {"leak": "leakage of theta_u_hat (default 0.5)"}

    def rates(self, A_dot, theta_dot, ctx: RateContext):
        return A_dot, theta_dot - ctx.lambda2 * self.setting("leak", ctx) * ctx.theta_u_hat

    def stated_change(self, A_dot, theta_dot, ctx: RateContext):
        return (ca.SX.zeros(A_dot.shape),
                -(self.setting("leak", ctx) * ctx.lambda2) * ctx.theta_u_hat)
'''

TOY_PLANT = '''
"""A toy plant: a first-order Nomoto ship with an unknown quadratic damping."""
import casadi as ca

from srwnn.symbolic.plants.model import PlantModel


def nomoto_plant(T=3.0, K=1.5, damping=2.0):
    x, u, t = ca.SX.sym("x", 2), ca.SX.sym("u"), ca.SX.sym("t")
    rhs = ca.Function("toy", [x, u, t],
                      [ca.vertcat(x[1], (K * u - x[1] - damping * x[1] * ca.fabs(x[1])) / T)])
    y = ca.SX.sym("y", 2)
    return PlantModel(rhs=rhs, heading=ca.Function("h", [x], [x]),
                      nominal_F=ca.Function("F", [y], [-y[1] / T]),
                      nominal_B=ca.Function("B", [y], [ca.SX(K / T)]),
                      x0=(0.0, 0.0), name="toy Nomoto", heading_index=(0, 1), kind="toy")
'''


def _module(tmp_path, monkeypatch, name: str, text: str) -> object:
    (tmp_path / f"{name}.py").write_text(textwrap.dedent(text))
    monkeypatch.syspath_prepend(str(tmp_path))
    sys.modules.pop(name, None)
    return importlib.import_module(name)


def _json(capsys, argv: list[str]) -> tuple[int, dict]:
    rc = main(argv)
    out = capsys.readouterr().out
    return rc, json.loads(out)


def test_a_toy_modification_is_one_module_and_one_registry_line(tmp_path, monkeypatch, capsys):
    mod = _module(tmp_path, monkeypatch, "toy_modification", TOY_MODIFICATION)
    monkeypatch.setitem(MODIFICATIONS, "theta-leak", mod.ThetaLeak)  # the registry line
    rc, sim = _json(capsys, ["simulate", "--modification", "theta-leak", "--leak", "0.2",
                             "--json"])
    assert rc == 0 and sim["design"]["fingerprint"]
    assert sim["mse"] > 0
    rc = main(["verify", "--quick", "--modification", "theta-leak"])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "theta-leak" in out or "stated" in out


def test_a_toy_plant_is_one_module_and_one_registry_line(tmp_path, monkeypatch, capsys):
    mod = _module(tmp_path, monkeypatch, "toy_plant", TOY_PLANT)
    monkeypatch.setitem(PLANTS, "toy", mod.nomoto_plant)  # the registry line
    rc, sim = _json(capsys, ["simulate", "--plant", "toy", "--json"])
    assert rc == 0
    assert sim["design"]["fingerprint"] != _json(capsys, ["design", "--show", "--json"])[1][
        "design"]["fingerprint"]
    rc = main(["verify", "--quick", "--plant", "toy"])
    out = capsys.readouterr().out
    assert rc == 0, out


@pytest.mark.parametrize("registry", [MODIFICATIONS, PLANTS])
def test_the_registries_are_plain_dicts(registry):
    assert isinstance(registry, dict) and registry
