"""`--design FILE`, `--plant`, `srwnn design --show`: every subcommand takes the design one way."""

from __future__ import annotations

import json
import os
import sys
import textwrap
from pathlib import Path

import pytest

from srwnn import cli
from srwnn.design_file import MAX_DESIGN_FILE_BYTES
from srwnn.options import design_from_args
from srwnn.symbolic.design import paper_design

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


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
        import sys

        from srwnn.symbolic.design import Design, paper_design
        from srwnn.symbolic.plants.model import PlantModel
        from srwnn.symbolic.plants.remus_yaw import remus_yaw_plant

        plant = remus_yaw_plant("exact").replace(name="my exact yaw plant", kind="user",
                                                 options={})
        not_a_plant = 42

        def make_design() -> Design:
            return paper_design(k1=0.9).replace(name="from a callable")

        def unannotated():
            return paper_design()

        def wrong_type() -> PlantModel:
            return 42

        def boom() -> PlantModel:
            raise RuntimeError("user code failed")

        def leaves() -> Design:
            sys.exit(0)

        def disturbance(t, x):
            return 0.0 * t
    """))
    (tmp_path / f"{name}_broken.py").write_text("raise RuntimeError('broken at import')\n")
    monkeypatch.delitem(sys.modules, name, raising=False)
    yield name
    sys.modules.pop(name, None)
    sys.modules.pop(f"{name}_broken", None)


def _toml(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "design.toml"
    path.write_text(textwrap.dedent(text))
    return path


def _show(argv: list[str], capsys) -> dict:
    assert cli.main(["design", "--show", "--json", *argv]) == 0
    return _strict(capsys.readouterr().out)


def _err(argv: list[str], capsys) -> tuple[int, list[str]]:
    rc = cli.main(argv)
    return rc, capsys.readouterr().err.strip().splitlines()


def test_show_prints_the_paper_design_and_its_fingerprint(capsys) -> None:
    out = _show([], capsys)
    assert out["name"] == "paper" and out["params"]["k1"] == 0.5
    assert out["plant"]["name"] == "remus-yaw (linear)" and out["approximator"]["n_A"] == 9
    assert out["design"] == paper_design().identity()
    assert cli.main(["design", "--show"]) == 0
    text = capsys.readouterr().out
    assert "plant:" in text and f"fingerprint: {paper_design().fingerprint()}" in text


def test_options_give_the_paper_design_object() -> None:
    args = cli.build_parser().parse_args(["simulate", "--plant-split", "exact"])
    d = design_from_args(args)
    assert d.plant is paper_design("exact").plant and d.params == paper_design("exact").params
    assert d.fingerprint() == paper_design("exact").fingerprint()


def test_each_option_goes_to_its_part(capsys) -> None:
    out = _show(["--wavelets", "2", "--gradient", "recurrent", "--plant-split", "zero",
                 "--modification", "sigma", "--sigma1", "0.2", "--k2", "0.6"], capsys)
    # a changed design is not named "paper": the label says what changed
    assert out["name"] == ("paper --k2 0.6 --plant-split zero --wavelets 2 --gradient "
                           "recurrent --modification sigma --sigma1 0.2")
    want = paper_design("zero", n_wavelets=2, gradient="recurrent", modification="sigma",
                       sigma1=0.2, k2=0.6)
    assert out["design"]["fingerprint"] == want.fingerprint()
    assert out["modification"] == {"name": "sigma", "sigma1": 0.2, "sigma2": 5.0}
    assert out["approximator"]["options"] == {"n_wavelets": 2}


@pytest.mark.parametrize(("argv", "needle"), [
    (["--plant", "6dof", "--plant-split", "zero"], "--plant-split"),
    (["--plant", "sway-yaw", "--plant-split", "exact"], "--plant-split"),
    (["--sigma1", "0.2"], "--sigma1"),  # the paper's laws have no leakage
    (["--modification", "projection", "--sigma2", "1"], "--sigma2"),
    (["--modification", "sigma", "--sigma1", "1e308"], "--sigma1"),
    (["--modification", "deadzone", "--deadzone", "-1"], "--deadzone"),
    (["--plant", "submarine"], "--plant"),
    (["--wavelets", "257"], "--wavelets"),
])
def test_an_option_its_part_does_not_have_is_one_line_exit_2(argv, needle, capsys) -> None:
    rc, err = _err(["design", "--show", *argv], capsys)
    assert rc == 2 and len(err) == 1 and needle in err[0], err


def test_setting_options_come_from_the_registry() -> None:
    from srwnn.symbolic.laws.modifications import MODIFICATIONS

    text = cli.build_parser()._subparsers._group_actions[0].choices["simulate"].format_help()
    for cls in MODIFICATIONS.values():
        for setting, help_text in cls.help.items():
            assert f"--{setting.replace('_', '-')}" in text
            assert help_text.split()[0] in text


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
    assert out["name"] == "mine --k2 0.7" and out["plant"]["name"] == "my exact yaw plant"
    assert out["params"]["k1"] == 1.5 and out["params"]["k2"] == 0.7  # the option wins
    assert out["params"]["delta_max"] == pytest.approx(0.4363323129985824)
    # --plant overrides the file's plant; --plant-split on a user's plant is refused
    out = _show(["--design", str(path), "--plant", "remus-yaw"], capsys)
    assert out["plant"]["name"] == "remus-yaw (linear)"
    rc, err = _err(["design", "--show", "--design", str(path), "--plant-split", "zero"],
                   capsys)
    assert rc == 2 and "--plant-split" in err[0]


def test_tables_name_srwnns_own_parts(tmp_path, capsys) -> None:
    path = _toml(tmp_path, """
        name = "tables"
        [params]
        k1 = 0.7
        [plant]
        name = "remus-yaw"
        split = "exact"
        [approximator]
        wavelets = 2
        gradient = "recurrent"
        [modification]
        name = "e"
        sigma2 = 3.0
        [tune]
        status = "anything: loaders ignore this table"
        [tune.held_out_0]
        cost = 1.5
    """)
    want = paper_design("exact", n_wavelets=2, gradient="recurrent", modification="e",
                        sigma2=3.0, k1=0.7)
    out = _show(["--design", str(path)], capsys)
    assert out["design"] == {"fingerprint": want.fingerprint(), "name": "tables"}
    # the options apply on top: another modification replaces the file's, with its defaults
    out = _show(["--design", str(path), "--modification", "sigma"], capsys)
    assert out["modification"] == {"name": "sigma", "sigma1": 0.1, "sigma2": 5.0}
    out = _show(["--design", str(path), "--sigma1", "0.3"], capsys)
    assert out["modification"] == {"name": "e", "sigma1": 0.3, "sigma2": 3.0}


def test_a_library_plant_by_name(tmp_path, capsys) -> None:
    from srwnn.symbolic.plants.sway_yaw import sway_yaw_plant

    path = _toml(tmp_path, '[plant]\nname = "sway-yaw"\n')
    out = _show(["--design", str(path)], capsys)
    assert out["design"]["fingerprint"] == paper_design().replace(
        plant=sway_yaw_plant()).fingerprint()


def test_simulate_runs_the_file_design(tmp_path, user_module, capsys) -> None:
    from srwnn.numeric.simulate.run import simulate

    path = _toml(tmp_path, f'design = "{user_module}:make_design"\n')
    assert cli.main(["simulate", "--json", "--design", str(path)]) == 0
    out = _strict(capsys.readouterr().out)
    assert out["params"]["k1"] == 0.9
    assert out["design"] == paper_design(k1=0.9).replace(name="from a callable").identity()
    assert out["mse"] == pytest.approx(simulate(paper_design(k1=0.9)).mse, rel=1e-12)


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("k1 = = 2", "not valid TOML"),
        ("colour = 'red'", "'colour'"),
        ("[params]\nk9 = 1.0", "params.k9"),
        ("[params]\nn_wavelets = 2", "params.n_wavelets"),  # the SRWNN's: [approximator]
        ("[params]\nk1 = -1.0", "k1"),
        ("[params]\nk1 = 'fast'", "k1"),
        ("[params]\ndelta_max = 'wide'", "params.delta_max"),
        ("[params]\ndelta_max = 'infdeg'", "params.delta_max"),
        ("[plant]\nname = '6dof'\nsplit = 'zero'", "plant.split"),
        ("[plant]\nname = 'submarine'", "plant.name"),
        ("[plant]\nu1 = 2", "plant.u1"),
        ("[approximator]\nwavelets = 0", "approximator.wavelets"),
        ("[approximator]\nwavelets = 1.5", "approximator.wavelets"),
        ("[approximator]\ngradient = 'exact'", "approximator.gradient"),
        ("[modification]\nname = 'leaky'", "modification.name"),
        ("[modification]\nsigma1 = 0.1", "modification.sigma1"),
        ("[modification]\nname = 'sigma'\nweight_bound = 2", "modification.weight_bound"),
        ("modification = 'sigma'", "'modification'"),
        ("tune = 3", "'tune'"),
        ("plant = 'no_such_module_xyz:plant'", "'plant'"),
        ("plant = 'MODULE:missing'", "'plant'"),
        ("plant = 'MODULE:not_a_plant'", "'plant'"),
        ("plant = 'MODULE:wrong_type'", "'plant'"),
        ("approximator = 'MODULE:plant'", "'approximator'"),
        ("design = 'no colon'", "'design'"),
        ("design = 'MODULE:unannotated'", "'design'"),  # not called: no '-> Design'
        ("design = 'sys:exit'", "'design'"),  # a builtin: refused, never called
        ("design = 'code:interact'", "'design'"),  # would read stdin: refused uncalled
        ("plant = 'http.server:test'", "'plant'"),  # would listen on 0.0.0.0: refused
        ("disturbance = 'MODULE:not_a_plant'", "'disturbance'"),
        ("disturbance = 'sys:exit'", "'disturbance'"),
        ("params = 3", "'params'"),
        ("[approximator]\nwavelets = 2\n[plant]\nname = 'sway-yaw'\nsplit = 'exact'",
         "plant.split"),
    ],
)
def test_bad_design_file_is_one_line_exit_2_naming_the_key(tmp_path, user_module, capsys,
                                                            text, needle) -> None:
    path = _toml(tmp_path, text.replace("MODULE", user_module) + "\n")
    rc, err = _err(["simulate", "--design", str(path)], capsys)
    assert rc == 2 and len(err) == 1 and needle in err[0] and str(path) in err[0], err


@pytest.mark.parametrize(("text", "needle"), [
    ("plant = 'MODULE:boom'", "user code failed"),
    ("design = 'MODULE:leaves'", "SystemExit"),  # sys.exit(0) in user code is no "pass"
    ("plant = 'MODULE_broken:plant'", "broken at import"),
])
def test_user_code_that_fails_is_one_line_exit_1(tmp_path, user_module, capsys, text,
                                                 needle) -> None:
    path = _toml(tmp_path, text.replace("MODULE", user_module) + "\n")
    for command in (["simulate"], ["verify", "--quick"]):
        rc, err = _err([*command, "--design", str(path)], capsys)
        assert rc == 1 and len(err) == 1 and needle in err[0] and str(path) in err[0], err
        assert "Traceback" not in "\n".join(err)


def test_a_user_disturbance_function_is_accepted(tmp_path, user_module, capsys) -> None:
    path = _toml(tmp_path, f'disturbance = "{user_module}:disturbance"\n')
    out = _show(["--design", str(path)], capsys)
    assert "disturbance" in out["disturbance"]


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_a_design_file_must_be_a_small_regular_file(tmp_path, capsys) -> None:
    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * MAX_DESIGN_FILE_BYTES + "\n")
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    for path, needle in (("/dev/zero", "regular file"), (fifo, "regular file"),
                         (big, "at most"), (tmp_path, "regular file")):
        rc, err = _err(["design", "--show", "--design", str(path)], capsys)
        assert rc == 2 and len(err) == 1 and needle in err[0], err


def test_missing_design_file_is_exit_2(tmp_path, capsys) -> None:
    rc, err = _err(["codegen", "--out", str(tmp_path / "c"), "--design",
                    str(tmp_path / "absent.toml")], capsys)
    assert rc == 2 and len(err) == 1 and "--design" in err[0] and "absent.toml" in err[0]
    assert not (tmp_path / "c").exists()


def test_the_examples_design_files_load(capsys) -> None:
    # jupytext.toml configures the notebook pairing; every other TOML there is a design
    files = sorted(p for p in EXAMPLES.glob("*.toml") if p.name != "jupytext.toml")
    assert {p.name for p in files} >= {"nomoto.toml", "sway_yaw.toml"}
    for path in files:
        out = _show(["--design", str(path)], capsys)
        assert len(out["design"]["fingerprint"]) == 64
    assert _show(["--design", str(EXAMPLES / "nomoto.toml")], capsys)["plant"]["name"] == (
        "nomoto ship")


def test_design_help_cites_files_that_exist() -> None:
    from srwnn.commands import design

    root = EXAMPLES.parent
    cited = [w for w in design.DESCRIPTION.split() if w.startswith("examples/")]
    assert cited and all((root / w).exists() for w in cited), cited
    assert "trusted code" in design.DESCRIPTION


def test_plant_choices_come_from_the_library(capsys) -> None:
    rc, err = _err(["simulate", "--plant", "submarine"], capsys)
    assert rc == 2 and "remus-yaw" in err[0]


def test_design_without_show_is_exit_2(capsys) -> None:
    assert cli.main(["design"]) == 2
    assert "--show" in capsys.readouterr().err


def test_bench_takes_the_design(monkeypatch, capsys) -> None:
    from srwnn.numeric.bench import measure as benchmarking

    seen = {}

    def fake(wavelets, **kw):
        seen.update(kw, wavelets=wavelets)
        return {"step_ns": {}, "targets": {}}

    monkeypatch.setattr(benchmarking, "run_benchmarks", fake)
    assert cli.main(["bench", "--quick", "--json", "--k2", "0.6", "--wavelets", "1,2",
                     "--sections", ""]) == 0
    assert seen["design"].params.k2 == 0.6 and seen["wavelets"] == [1, 2]
    shown = _strict(capsys.readouterr().out)["design"]
    assert shown == {"fingerprint": paper_design(k2=0.6).fingerprint(), "name": "paper --k2 0.6"}
    rc, err = _err(["bench", "--quick", "--design", str(EXAMPLES / "nomoto.toml")], capsys)
    assert rc == 2 and len(err) == 1 and "SRWNN" in err[0]  # bench times the SRWNN's N_w


def test_tunes_output_loads_in_every_subcommand(tmp_path) -> None:
    """Issue 15 item 8: `srwnn simulate --design OUT/design.toml` said "unknown key 'tune'"."""
    from srwnn.numeric.tuning.files import design_toml

    tuned = paper_design("zero", n_wavelets=2, modification="sigma", sigma1=0.05,
                         k1=1.7).replace(name="tuned")
    path = tmp_path / "design.toml"
    path.write_text(design_toml(tuned, {"status": "verified", "held_out_0": {"cost": 1.0},
                                        "bounds": {"k1": [0.05, 20.0]}}))
    parser = cli.build_parser()
    required = {"codegen": ["--out", str(tmp_path / "c")], "check-package": None,
                "export-fmu": ["--out", str(tmp_path / "ctrl.fmu")]}
    for command in cli.SUBCOMMANDS:
        extra = required.get(command, [])
        if extra is None:  # check-package reads a package, not a design
            continue
        args = parser.parse_args([command, *extra, "--design", str(path)])
        assert design_from_args(args).identity() == tuned.identity(), command


def test_design_help_documents_every_table_and_key_the_loader_reads(capsys) -> None:
    """`srwnn design --help` did not name [law], [nominal] nor the SRWNN's inputs and
    start, which the loader reads (the only place a user finds the input maps)."""
    from srwnn.cli import main
    from srwnn.design_file import TABLE_KEYS

    with pytest.raises(SystemExit):
        main(["design", "--help"])
    text = capsys.readouterr().out
    for table, keys in TABLE_KEYS.items():
        if table == "identify":  # written by srwnn identify beside [nominal], ignored
            continue
        assert f"[{table}]" in text, table
        for key in keys or ():
            assert f"  {key} = " in text, (table, key)


@pytest.mark.parametrize("argv", [["--law", "command-filtered"], ["--law", "integral"]])
def test_bench_refuses_a_controller_with_states_of_its_own_in_one_line(argv, capsys) -> None:
    """It exited 1 with a C compiler error (its timing loop calls the five-input step)."""
    rc, err = _err(["bench", "--quick", *argv], capsys)
    assert rc == 2 and len(err) == 1 and "controller states of its own" in err[0], err
