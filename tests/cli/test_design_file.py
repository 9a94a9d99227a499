"""`--design FILE`, `--plant`, `srwnn design --show`: every subcommand takes the design one way."""

from __future__ import annotations

import json
import sys
import textwrap
from pathlib import Path

import pytest

from srwnn import cli
from srwnn.options import design_from_args


def _strict(text: str) -> object:
    def refuse(name: str) -> None:
        raise ValueError(f"non-strict JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


@pytest.fixture
def user_module(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, request) -> str:
    """A user's module beside the TOML file (a plant that is not the library's object)."""
    import hashlib

    name = "user_design_" + hashlib.sha1(request.node.nodeid.encode()).hexdigest()[:12]
    (tmp_path / f"{name}.py").write_text(textwrap.dedent("""
        from srwnn.symbolic.design import paper_design, remus_yaw_plant

        plant = remus_yaw_plant("exact").replace(name="my exact yaw plant")
        not_a_plant = 42

        def make_design():
            return paper_design(k1=0.9).replace(name="from a callable")

        def boom():
            raise RuntimeError("user code failed")
    """))
    monkeypatch.delitem(sys.modules, name, raising=False)
    yield name
    sys.modules.pop(name, None)


def _toml(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "design.toml"
    path.write_text(textwrap.dedent(text))
    return path


def _show(argv: list[str], capsys) -> dict:
    assert cli.main(["design", "--show", "--json", *argv]) == 0
    return _strict(capsys.readouterr().out)


def test_show_prints_the_paper_design(capsys) -> None:
    out = _show([], capsys)
    assert out["name"] == "paper" and out["params"]["k1"] == 0.5
    assert out["plant"]["name"] == "remus-yaw (linear)" and out["approximator"]["n_A"] == 9
    assert cli.main(["design", "--show"]) == 0
    assert "plant:" in capsys.readouterr().out


def test_options_give_the_paper_design_object() -> None:
    from srwnn.symbolic.design import paper_design

    args = cli.build_parser().parse_args(["simulate", "--plant-split", "exact"])
    d = design_from_args(args)
    assert d.plant is paper_design("exact").plant and d.params == paper_design("exact").params


def test_file_params_and_user_plant_then_options_override(tmp_path, user_module,
                                                          capsys) -> None:
    path = _toml(tmp_path, f"""
        plant = "{user_module}:plant"
        name = "mine"
        [params]
        k1 = 1.5
        k2 = 0.4
        delta_max = "25deg"
    """)
    out = _show(["--design", str(path), "--k2", "0.7"], capsys)
    assert out["name"] == "mine" and out["plant"]["name"] == "my exact yaw plant"
    assert out["params"]["k1"] == 1.5 and out["params"]["k2"] == 0.7  # the option wins
    assert out["params"]["delta_max"] == pytest.approx(0.4363323129985824)
    # --plant overrides the file's plant; --plant-split on a user's plant is refused
    out = _show(["--design", str(path), "--plant", "remus-yaw"], capsys)
    assert out["plant"]["name"] == "remus-yaw (linear)"
    assert cli.main(["design", "--show", "--design", str(path), "--plant-split", "zero"]) == 2
    assert "--plant-split" in capsys.readouterr().err


def test_simulate_runs_the_file_design(tmp_path, user_module, capsys) -> None:
    from srwnn.numeric.simulate.run import simulate
    from srwnn.symbolic.design import paper_design

    path = _toml(tmp_path, f'design = "{user_module}:make_design"\n')
    assert cli.main(["simulate", "--json", "--design", str(path)]) == 0
    out = _strict(capsys.readouterr().out)
    assert out["params"]["k1"] == 0.9
    assert out["mse"] == pytest.approx(simulate(paper_design(k1=0.9)).mse, rel=1e-12)


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("k1 = = 2", "not valid TOML"),
        ("colour = 'red'", "'colour'"),
        ("[params]\nk9 = 1.0", "params.k9"),
        ("[params]\nk1 = -1.0", "k1"),
        ("[params]\nk1 = 'fast'", "k1"),
        ("[params]\ndelta_max = 'wide'", "params.delta_max"),
        ("plant = 'no_such_module_xyz:plant'", "'plant'"),
        ("plant = 'MODULE:missing'", "'plant'"),
        ("plant = 'MODULE:not_a_plant'", "'plant'"),
        ("plant = 'MODULE:boom'", "'plant'"),
        ("approximator = 'MODULE:plant'", "'approximator'"),
        ("design = 'no colon'", "'design'"),
        ("disturbance = 'MODULE:not_a_plant'", "'disturbance'"),
        ("params = 3", "'params'"),
    ],
)
def test_bad_design_file_is_one_line_exit_2_naming_the_key(tmp_path, user_module, capsys,
                                                            text, needle) -> None:
    path = _toml(tmp_path, text.replace("MODULE", user_module) + "\n")
    assert cli.main(["simulate", "--design", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0] and str(path) in err[0], err


def test_missing_design_file_is_exit_2(tmp_path, capsys) -> None:
    assert cli.main(["codegen", "--out", str(tmp_path / "c"), "--design",
                     str(tmp_path / "absent.toml")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--design" in err[0] and "absent.toml" in err[0]
    assert not (tmp_path / "c").exists()


def test_plant_choices_come_from_the_library(capsys) -> None:
    with pytest.raises(SystemExit) as ex:
        cli.main(["simulate", "--plant", "submarine"])
    assert ex.value.code == 2
    assert "remus-yaw" in capsys.readouterr().err


def test_design_without_show_is_exit_2(capsys) -> None:
    assert cli.main(["design"]) == 2
    assert "--show" in capsys.readouterr().err


def test_bench_takes_the_design_params(tmp_path, user_module, monkeypatch, capsys) -> None:
    from srwnn.numeric.bench import measure as benchmarking

    seen = {}

    def fake(wavelets, **kw):
        seen.update(kw, wavelets=wavelets)
        return {"step_ns": {}, "targets": {}}

    monkeypatch.setattr(benchmarking, "run_benchmarks", fake)
    assert cli.main(["bench", "--quick", "--json", "--k2", "0.6", "--wavelets", "1,2"]) == 0
    assert seen["params"].k2 == 0.6 and seen["wavelets"] == [1, 2]
    _strict(capsys.readouterr().out)
    path = _toml(tmp_path, f'plant = "{user_module}:plant"\n')
    assert cli.main(["bench", "--quick", "--design", str(path)]) == 2
    assert "remus-yaw" in capsys.readouterr().err
