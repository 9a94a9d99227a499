"""The held-out-plant study of issue 17 (docs/compare.md, docs/tuning.md): exact CLI steps.

For each plant (the 6-DOF REMUS 100 and the sway-yaw model) and its family of perturbed
plants, every step is one ``srwnn`` command (printed on stderr as it runs, so it can be
repeated by hand):

1. ``srwnn identify --plant P --manoeuvre zigzag``: Nomoto's K, T and Norrbin's cubic term
   from the rudder zigzag, against the plant's own linear figures;
2. a candidate design file: the identified nominal model, the SRWNN with the zero-output
   start on the inputs ``(r, delta_prev)``, the 15 deg rudder limit, Table 1's gains;
3. ``srwnn tune`` of that candidate on a *training* family (seed 1) with heading-rate noise
   and one sample of delay, the robust objective (median and worst decile) and a trade-off
   front over rudder-travel weights (``--pareto``), judged on the *held-out* family (seed 0)
   it never saw;
4. ``srwnn compare --plant-family`` of the tuned design, of the untuned candidate and of
   the paper's Table 1 design (the plant's own nominal model), every controller, the four
   manoeuvres, the held-out family.

Prints one JSON object (the paths written, each step's exit status and wall time, the goal
verdicts); everything else is in OUT.

usage: python benchmarks/issue17_study.py OUT [--plants 6dof,sway-yaw] [--budget N]
       [--family-size N] [--seeds N] [--quick]
"""

import argparse
import contextlib
import io
import json
import sys
import time
from pathlib import Path

from srwnn.cli import main as srwnn
from srwnn.numeric.files import json_text

FAMILIES = {"6dof": "remus-6dof-perturbed", "sway-yaw": "sway-yaw-perturbed"}
MANOEUVRES = "zigzag,steps,sweep,turn"


def step(argv: list[str], log: list[dict]) -> dict | None:
    """Run one srwnn command (its --json output parsed), record it."""
    print("srwnn " + " ".join(argv), file=sys.stderr, flush=True)
    buf = io.StringIO()
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(buf):
        rc = srwnn(argv)
    wall = time.perf_counter() - t0
    log.append({"argv": ["srwnn", *argv], "exit_status": rc, "wall_s": wall})
    print(f"  exit {rc} in {wall:.0f} s", file=sys.stderr, flush=True)
    text = buf.getvalue().strip()
    return json.loads(text) if text.startswith("{") else None


def candidate_toml(ident: dict, plant: str) -> str:
    """The candidate design file: the identified nominal, zero-output SRWNN on (r, delta_prev)."""
    fit = ident["fit"]
    return "\n".join([
        "# issue 17 study: the identified nominal model, the SRWNN with zero-output start",
        f'name = "{plant} identified, SRWNN (r, delta_prev)"',
        "", "[params]", 'delta_max = "15deg"',
        "", "[plant]", f'name = "{plant}"',
        "", "[nominal]", 'model = "nomoto"', f"K = {fit['K']!r}", f"T = {fit['T']!r}",
        f"n2 = {fit['n2']!r}", f"n3 = {fit['n3']!r}", f"bias = {fit['bias']!r}",
        "", "[approximator]", "wavelets = 1", 'gradient = "truncated"', 'start = "zero-output"',
        'inputs = "r-delta_prev"', ""])


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("out", type=Path)
    p.add_argument("--plants", default="6dof,sway-yaw")
    p.add_argument("--budget", type=int, default=48, help="evaluations per tv weight")
    p.add_argument("--family-size", type=int, default=20)
    p.add_argument("--train-family-size", type=int, default=8)
    p.add_argument("--seeds", type=int, default=3, help="weight seeds per held-out member")
    p.add_argument("--pareto", default="0.03,0.1,0.3")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--quick", action="store_true", help="tiny sizes: check the pipeline")
    a = p.parse_args()
    if a.quick:
        a.budget, a.family_size, a.train_family_size, a.seeds = 4, 3, 2, 1
    log: list[dict] = []
    report: dict[str, object] = {"steps": log, "plants": {}}
    for plant in [s.strip() for s in a.plants.split(",") if s.strip()]:
        fam = FAMILIES[plant]
        root = a.out / plant
        root.mkdir(parents=True, exist_ok=True)
        famargs = ["--plant-family", fam, "--family-size", str(a.family_size),
                   "--family-seed", "0"]
        ident = step(["identify", "--plant", plant, "--manoeuvre", "zigzag", "--out",
                      str(root / "identify"), "--force", "--json"], log)
        quad = step(["identify", "--plant", plant, "--manoeuvre", "zigzag", "--nonlinear",
                     "quadratic", "--json"], log)
        cand = root / "candidate.toml"
        cand.write_text(candidate_toml(ident, plant))
        tune = step(["tune", "--design", str(cand), "--scenarios", "zigzag,steps", *famargs,
                     "--train-family-size", str(a.train_family_size), "--train-family-seed",
                     "1", "--train-seeds", "2", "--holdout-seeds", "8", "--family-seeds",
                     str(a.seeds), "--family-scenarios", MANOEUVRES, "--decile-weight", "0.5",
                     "--pareto", a.pareto, "--budget", str(a.budget), "--workers",
                     str(a.workers), "--baseline-nominal", "plant", "--out",
                     str(root / "tune"), "--force", "--json", "--no-progress"], log)
        tuned_file = root / "tune" / "design.toml"
        if not tuned_file.is_file():
            tuned_file = root / "tune" / "rejected-design.toml"
        compares = {}
        for label, design in (("tuned", ["--design", str(tuned_file)]),
                              ("identified", ["--design", str(cand)]),
                              ("paper", ["--plant", plant, "--delta-max", "15deg"])):
            compares[label] = step(["compare", *design, *famargs, "--scenario", MANOEUVRES,
                                    "--seeds", str(a.seeds), "--baseline-nominal", "plant",
                                    "--out", str(root / f"compare-{label}"), "--force",
                                    "--json", "--no-progress"], log)
        report["plants"][plant] = {
            "identify": {"cubic": ident and ident["fit"], "quadratic": quad and quad["fit"],
                         "model_figures": ident and ident["model_figures"],
                         "nominal_before": ident and ident["nominal_before"],
                         "omega_rms": ident and ident["omega_rms"]},
            "tune": tune and {"status": tune["status"], "gains": tune["gains"],
                              "held_out_family": tune.get("held_out_family") and {
                                  "goal": tune["held_out_family"]["goal"],
                                  "training_vs_held_out":
                                      tune["held_out_family"]["training_vs_held_out"]},
                              "pareto_front": (tune.get("pareto") or {}).get("front")},
            "goals": {k: v and v.get("goal") for k, v in compares.items()},
        }
    sys.stdout.write(json_text(report))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
