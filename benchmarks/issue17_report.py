"""The tables and the "where" figure of issue 17's study (docs/compare.md, docs/tuning.md).

Reads what the CLI steps of ``issue17_study.py`` wrote (each ``compare-*/compare_family.json``
and ``tune/tune.json`` under ``STUDY/PLANT``) and, with ``--where PLANT=FILE``, the JSON of
``issue17_where.py`` for that plant; prints the docs' Markdown tables (every controller's
``all`` row per design, the goal test, the tuned design's training vs held-out table, its
per-manoeuvre rows against ISMC, the where conditions and the lambda1 sweep) and, with
``--figures DIR``, writes ``PLANT-where.png`` per where file. Nothing is computed here that
the commands did not report, except the ratios of two reported figures.

usage: python benchmarks/issue17_report.py STUDY [--plants 6dof,sway-yaw]
       [--compare-dir PLANT=DIR ...] [--where PLANT=FILE ...] [--figures DIR]
"""

import argparse
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, never a window; must precede pyplot

import matplotlib.pyplot as plt  # noqa: E402

DESIGNS = ("tuned", "identified", "paper")
CONTROLLERS = ("srwnn", "backstepping", "wnn", "rbf", "pid", "ismc")
WHERE = ("srwnn", "backstepping", "ismc")


def g(x: float, digits: int = 3) -> str:
    """A figure as the docs print it."""
    return "inf" if not math.isfinite(x) else f"{x:.{digits}g}"


def table(head: list[str], body: list[list[str]]) -> str:
    """A Markdown table."""
    return "\n".join(["| " + " | ".join(head) + " |", "|" + "---|" * len(head),
                      *("| " + " | ".join(r) + " |" for r in body)]) + "\n"


def compare_tables(plant: str, files: dict[str, Path]) -> str:
    """Every controller's ``all`` row per design, and the goal test per design."""
    body, goals, out = [], [], []
    for label, path in files.items():
        d = json.loads(path.read_text())
        pf = d["plant_family"]
        out.append(f"- `{label}`: `{d['design']['name']}` (fingerprint "
                   f"`{d['design']['fingerprint'][:12]}`), family `{pf['name']}` size "
                   f"{pf['size']} seed {pf['seed']}, {d['seeds']} seeds per member")
        for r in d["rows"]:
            if r["scenario"] == "all" and r["controller"] in CONTROLLERS:
                body.append([label, r["controller"], g(r["rms_deg"]),
                             g(r["rms_deg_worst_decile"]), g(r["rms_deg_max"]),
                             g(r["rudder_tv_deg"], 4), f"{100 * r['saturated_fraction']:.1f} %",
                             str(r["n_diverged"]), str(r["n_runs"]), str(r["family_seed"])])
        q = d["goal"]
        goals.append([label, g(q["median_rms_ratio"]), g(q["worst_decile_ratio"]),
                      g(q["rudder_tv_ratio"]), str(q["diverged"]),
                      f"{100 * q['contribution']:.2g} %",
                      f"{100 * q['contribution_worst_decile']:.2g} %",
                      "met" if q["met"] else "**not met**"])
    return (f"{plant}:\n\n" + "\n".join(out) + "\n\n"
            + table(["design", "controller", "median RMS", "worst decile", "max RMS",
                     "rudder TV", "saturated", "diverged", "runs", "family seed"], body)
            + "\ngoal test (`srwnn` against `ismc`, the `all` rows):\n\n"
            + table(["design", "median / ISMC (<= 0.75)", "worst decile / ISMC (<= 1)",
                     "rudder TV / ISMC (<= 1.5)", "diverged", "network's contribution "
                     "(>= 1 %)", "its contribution to the worst decile", "goal"], goals))


def manoeuvre_table(path: Path) -> str:
    """The tuned design, its ablation and ISMC per manoeuvre."""
    rows = {(r["controller"], r["scenario"]): r for r in json.loads(path.read_text())["rows"]}
    body = []
    for sc in ("zigzag", "steps", "sweep", "turn", "all"):
        s, i = rows[("srwnn", sc)], rows[("ismc", sc)]
        body.append([sc, g(s["rms_deg"]), g(i["rms_deg"]), g(s["rms_deg"] / i["rms_deg"], 2),
                     g(s["rms_deg_worst_decile"]), g(i["rms_deg_worst_decile"]),
                     g(s["rms_deg_worst_decile"] / i["rms_deg_worst_decile"], 2),
                     g(s["rudder_tv_deg"], 4), g(i["rudder_tv_deg"], 4)])
    return table(["manoeuvre", "SRWNN median", "ISMC median", "ratio", "SRWNN worst decile",
                  "ISMC worst decile", "ratio", "SRWNN TV", "ISMC TV"], body)


def tune_table(path: Path) -> str:
    """The tuned design's training vs held-out table, and its front."""
    d = json.loads(path.read_text())
    body = [[r["design"], r["set"], g(r["rms_deg"]), g(r["rms_deg_worst_decile"]),
             g(r["rms_deg_max"]), g(r["rudder_tv_deg"], 4), str(r["n_runs"]),
             str(r["n_diverged"])] for r in d["held_out_family"]["training_vs_held_out"]]
    par = d["pareto"]
    ch = next(r for r in par["front"] if r["chosen"])
    gains = ", ".join(f"{k} = {v:.3g}" for k, v in ch["gains"].items())
    return (table(["design", "set", "median RMS", "worst decile", "max RMS", "rudder TV",
                   "runs", "diverged"], body)
            + f"\nfront: {len(par['front'])} of {par['n_candidates']} feasible candidates; "
            f"chosen (knee): {gains}; training median RMS {g(math.degrees(ch['rms_median_rad']))}"
            f" deg, rudder travel {g(math.degrees(ch['tv_rate_median_rad_s']))} deg/s; "
            f"tune {d['seconds']:.0f} s, {d['evaluations']} evaluations, status {d['status']}\n")


def where_tables(path: Path) -> str:
    """The four conditions and the lambda1 sweep of issue17_where.py."""
    d = json.loads(path.read_text())
    body = [[c["condition"], *(f"{g(c[k]['rms_deg'])} / {g(c[k]['rms_deg_worst_decile'])}"
                               for k in WHERE), g(c["srwnn"]["rms_deg"] / c["ismc"]["rms_deg"],
                                                  2),
             *(g(c[k]["rudder_tv_deg"], 4) for k in ("srwnn", "ismc"))]
            for c in d["conditions"]]
    lam = [[g(r["lambda1"], 2), g(r["rms_deg"], 4), g(r["rms_deg_worst_decile"], 4),
            g(r["rudder_tv_deg"], 4)] for r in d["lambda1"]]
    h = d["hardest_turn_member"]
    dr = h["draw"]
    return (table(["condition", "SRWNN median / worst decile", "no network", "ISMC",
                   "SRWNN / ISMC (median)", "SRWNN TV", "ISMC TV"], body) + "\n"
            + table(["lambda1", "median RMS", "worst decile", "rudder TV"], lam)
            + f"\nhardest turn member {h['member']}: ISMC {g(h['ismc_rms_deg'])} deg; rudder x "
            f"{dr['rudder_scale']:.3f}, speed {dr['speed']:.3f} m/s, actuator "
            f"{dr['actuator_tau']:.3f} s, current {dr['current_speed']:.3f} m/s\n")


def where_figure(plant: str, path: Path, out: Path) -> Path:
    """Left: median (bar) and worst decile (dot) per condition and controller; right: the
    tuned design on the goal's condition against lambda1, beside its ablation and ISMC."""
    d = json.loads(path.read_text())
    fig, (a, b) = plt.subplots(1, 2, figsize=(11.5, 4.0), layout="constrained",
                               gridspec_kw={"width_ratios": [1.6, 1]})
    conds = d["conditions"]
    w = 0.26
    for k, name in enumerate(WHERE):
        xs = [i + (k - 1) * w for i in range(len(conds))]
        a.bar(xs, [c[name]["rms_deg"] for c in conds], w, color=f"C{k}", label=f"{name} median")
        a.scatter(xs, [c[name]["rms_deg_worst_decile"] for c in conds], color=f"C{k}",
                  edgecolors="k", zorder=3, s=22)
    a.scatter([], [], color="w", edgecolors="k", s=22, label="worst decile (dot)")
    a.set_xticks(range(len(conds)), [c["condition"].replace(", ", ",\n") for c in conds],
                 fontsize=8)
    a.set_yscale("log")
    a.set_ylabel("RMS |E1| over the four manoeuvres (deg)")
    a.legend(fontsize=7)
    a.set_title("where the error comes from", fontsize=9)
    lam = d["lambda1"]
    x = [r["lambda1"] for r in lam]
    goal = conds[-1]
    for key, style, what in (("rms_deg", "-o", "median"),
                             ("rms_deg_worst_decile", "--s", "worst decile")):
        b.plot(x, [r[key] for r in lam], style, color="C0", label=f"SRWNN {what}")
        b.axhline(goal["ismc"][key], color="C2", ls=style[:-1], lw=1, label=f"ISMC {what}")
        b.axhline(goal["backstepping"][key], color="C1", ls=style[:-1], lw=1,
                  label=f"no network {what}")
    b.axhline(0.75 * goal["ismc"]["rms_deg"], color="C3", ls=":", lw=1,
              label="goal: 0.75x ISMC median")
    b.set_xscale("log")
    b.set_yscale("log")
    b.set_xlabel("adaptation gain lambda1 (tuned value first)")
    b.set_title("held-out family, noise + delay: more adaptation", fontsize=9)
    b.legend(fontsize=6.5)
    fig.suptitle(f"{plant}: {d['design']['name']}", fontsize=10)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def pairs(items: list[str]) -> dict[str, Path]:
    """``PLANT=PATH`` arguments."""
    out = {}
    for it in items:
        k, _, v = it.partition("=")
        if not v:
            raise SystemExit(f"expected PLANT=PATH, got {it!r}")
        out[k] = Path(v)
    return out


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("study", type=Path)
    p.add_argument("--plants", default="6dof,sway-yaw")
    p.add_argument("--compare-dir", action="append", default=[],
                   help="PLANT=DIR: the compare-* folders of a re-run (default STUDY/PLANT)")
    p.add_argument("--where", action="append", default=[], help="PLANT=FILE")
    p.add_argument("--figures", type=Path, default=None)
    a = p.parse_args()
    cdirs, where = pairs(a.compare_dir), pairs(a.where)
    for plant in [s.strip() for s in a.plants.split(",") if s.strip()]:
        root = cdirs.get(plant, a.study / plant)
        files = {k: root / f"compare-{k}" / "compare_family.json" for k in DESIGNS}
        files = {k: f if f.is_file() else a.study / plant / f"compare-{k}" /
                 "compare_family.json" for k, f in files.items()}
        print(f"## {plant}\n\n" + compare_tables(plant, files))
        print(f"tuned design per manoeuvre:\n\n{manoeuvre_table(files['tuned'])}")
        print(f"training vs held out:\n\n{tune_table(a.study / plant / 'tune' / 'tune.json')}")
        if plant in where:
            print(f"where:\n\n{where_tables(where[plant])}")
            if a.figures is not None:
                fig = where_figure(plant, where[plant], a.figures / f"{plant}-where.png")
                print(f"wrote {fig}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
