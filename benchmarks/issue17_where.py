"""Where the error of issue 17's tuned design comes from (docs/compare.md, "Held-out plants").

The tuned design of ``issue17_study.py`` (its ``tune/design.toml``), the same law without the
network, and ISMC (its rule on the plant's own nominal model), each pooled over the four
manoeuvres (median and worst decile of the runs' RMS |E1|, deg), under four conditions:
the nominal plant with an exact sensor; the nominal plant with the family's sensor (noise
and one sample of delay); the held-out family with an exact sensor; the held-out family with
its sensor (the goal's condition). Then the tuned design with larger adaptation gains
lambda1 on the goal's condition: what more adaptation does. And which member no controller
can steer through the turning circle (its draw).

usage: python benchmarks/issue17_where.py STUDY_DIR [--plant 6dof] [--family-size 20]
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from srwnn.design_file import load_design_file
from srwnn.numeric.compare.baselines import baseline_sample_function, baseline_start
from srwnn.numeric.compare.family import run_baseline, run_design, settle_index, summarise
from srwnn.numeric.files import json_text
from srwnn.numeric.simulate.family import family_measurement
from srwnn.numeric.simulate.measurement import Measurement
from srwnn.symbolic.baselines.autopilots import ismc_baseline
from srwnn.symbolic.baselines.backstepping import no_network_design
from srwnn.symbolic.plants.families import get_family
from srwnn.symbolic.scenarios.catalog import get_scenario

FAMILIES = {"6dof": "remus-6dof-perturbed", "sway-yaw": "sway-yaw-perturbed"}
SCENARIOS = ("zigzag", "steps", "sweep", "turn")


def nominal_baseline(b: object, sc: object, meas: Measurement) -> dict | None:
    """ISMC on its own nominal plant (one run), with the comparison's metrics."""
    n = sc.n_samples(b.T)
    z0 = baseline_start(b, sc, measurement=meas, noise=1.0 if meas.noise_r else None)
    _, LOG = baseline_sample_function(b, sc, meas).mapaccum("r", n)(
        z0, (np.arange(n) * b.T)[None, :])
    LOG = np.asarray(LOG)
    if not np.all(np.isfinite(LOG)):
        return None
    k = settle_index(sc, b.T)
    e = np.abs(np.angle(np.exp(1j * LOG[4, k:])))
    return {"rms_deg": math.degrees(float(np.sqrt(np.mean(e**2)))), "max_deg": 0.0,
            "rudder_tv_deg": math.degrees(float(np.sum(np.abs(np.diff(LOG[2, k:]))))),
            "saturated_fraction": float(np.mean(LOG[5, k:] > 0.5))}


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("study", type=Path)
    p.add_argument("--plant", default="6dof")
    p.add_argument("--family-size", type=int, default=20)
    p.add_argument("--seeds", type=int, default=2)
    a = p.parse_args()
    design = load_design_file(a.study / a.plant / "tune" / "design.toml")
    family = get_family(FAMILIES[a.plant], a.family_size, 0)
    sensor = family_measurement(family)
    exact = Measurement()
    scs = [get_scenario(n) for n in SCENARIOS]
    seeds = list(range(10_000, 10_000 + a.seeds))
    ismc = ismc_baseline(design.replace(plant=family.nominal))
    out: dict[str, object] = {"design": design.identity(), "conditions": []}
    for label, fam, meas in (("nominal plant, exact sensor", None, exact),
                             ("nominal plant, noise + delay", None, sensor),
                             ("held-out family, exact sensor", family, exact),
                             ("held-out family, noise + delay", family, sensor)):
        row: dict[str, object] = {"condition": label}
        for name, d in (("srwnn", design), ("backstepping", no_network_design(design))):
            runs = []
            for sc in scs:
                runs += run_design(d, fam, sc, seeds if name == "srwnn" else seeds[:1], meas)
            row[name] = summarise(runs)
        runs = []
        for sc in scs:
            runs += (run_baseline(ismc, fam, sc, meas) if fam is not None
                     else [nominal_baseline(ismc, sc, meas)])
        row["ismc"] = summarise(runs)
        out["conditions"].append(row)
        print(label, {k: round(v["rms_deg"], 4) for k, v in row.items() if k != "condition"},
              file=sys.stderr, flush=True)
    more = []
    for lam in (design.params.lambda1, 1e-3, 1e-2, 1e-1):
        d = design.replace(lambda1=lam)
        runs = []
        for sc in scs:
            runs += run_design(d, family, sc, seeds, sensor)
        more.append({"lambda1": lam, **summarise(runs)})
        print("lambda1", lam, round(more[-1]["rms_deg"], 4),
              round(more[-1]["rms_deg_worst_decile"], 4), file=sys.stderr, flush=True)
    out["lambda1"] = more
    turn = run_baseline(ismc, family, get_scenario("turn"), sensor)
    worst = int(np.argmax([math.inf if r is None else r["rms_deg"] for r in turn]))
    out["hardest_turn_member"] = {"member": worst, "ismc_rms_deg": turn[worst] and
                                  turn[worst]["rms_deg"], "draw": family.draws[worst]}
    sys.stdout.write(json_text(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
