"""What ``srwnn tune`` writes besides the design: the ``[tune]`` table and the text summary."""

from __future__ import annotations


def tune_table(summary: dict[str, object]) -> dict[str, object]:
    """The ``[tune]`` table: the search's settings and figures (flat where TOML wants)."""
    keys = ("status", "plant", "scenarios", "modification", "objective", "units",
            "tv_weight_s", "seed", "budget", "evaluations", "generations", "workers",
            "batch_size", "train_seeds", "holdout_seeds", "holdout_seed0", "scale",
            "n_wavelets", "seconds", "interrupted")
    table: dict[str, object] = {k: summary.get(k) for k in keys}
    table["bounds"] = summary["searched"]
    per = summary.get("n_wavelets_searched", [])
    table["n_wavelets_searched"] = [row["n_wavelets"] for row in per]
    table["cost_train_per_n_wavelets"] = [row["cost_train"] for row in per]
    tr = summary["training"]
    table["cost_train"] = tr["tuned"]["cost"]
    table["cost_train_table1"] = tr["table1"]["cost"]
    for i, row in enumerate(summary.get("held_out", [])):
        table[f"held_out_{i}"] = {"set": row["set"], "n_runs": row["n_runs"],
                                  "mse_median": row["tuned"]["mse_median"],
                                  "mse_median_table1": row["table1"]["mse_median"],
                                  "cost": row["tuned"]["cost"],
                                  "cost_table1": row["table1"]["cost"],
                                  "diverged": row["tuned"]["diverged"]}
    table["max_bound"] = summary["max_bound"]["status"]
    table["decile_weight"] = summary.get("decile_weight", 0.0)
    hf = summary.get("held_out_family")
    if hf:
        fam = hf["family"]
        table["held_out_family"] = {"name": fam["name"], "size": fam["size"],
                                    "seed": fam["seed"], "scenarios": hf["scenarios"],
                                    "goal_met": hf["goal"]["met"]}
        for i, row in enumerate(hf["training_vs_held_out"]):
            table[f"family_table_{i}"] = {k: row[k] for k in (
                "design", "set", "rms_deg", "rms_deg_worst_decile", "rms_deg_max",
                "rudder_tv_deg", "n_runs", "n_diverged")}
    if summary.get("pareto"):
        table["pareto_rule"] = summary["pareto"]["rule"]
        table["pareto_front_size"] = len(summary["pareto"]["front"])
    return table


def print_summary(summary: dict[str, object]) -> None:
    """The summary as text lines on stdout (``srwnn tune`` without ``--json``)."""
    tr = summary["training"]
    print(f"srwnn tune: {summary['status']}; {summary['evaluations']} evaluations on "
          f"{summary['workers']} worker(s) in {summary['seconds']:.1f} s")
    print(f"objective: {summary['objective']}")
    print("gains: " + ", ".join(f"{k} = {v:.4g}" for k, v in summary["gains"].items())
          + (f" (at a search bound: {', '.join(summary['at_bound'])})"
             if summary["at_bound"] else ""))
    print(f"training cost: tuned {tr['tuned']['cost']:.4g}, Table 1 {tr['table1']['cost']:.4g}")
    for row in summary.get("held_out", []):
        print(f"{row['set']} ({row['n_runs']} runs): median MSE(E1) tuned "
              f"{row['tuned']['mse_median']:.4g} rad^2 vs Table 1 "
              f"{row['table1']['mse_median']:.4g}; cost {row['tuned']['cost']:.4g} vs "
              f"{row['table1']['cost']:.4g}; diverged {row['tuned']['diverged']}")
    hf = summary.get("held_out_family")
    if hf:
        fam = hf["family"]
        print(f"held-out family {fam['name']} (size {fam['size']}, seed {fam['seed']}), "
              f"{', '.join(hf['scenarios'])}; deg after settling:")
        for r in hf["training_vs_held_out"]:
            print(f"  {r['design']:<6} {r['set']:<48} median {r['rms_deg']:.3g}, worst "
                  f"decile {r['rms_deg_worst_decile']:.3g}, max {r['rms_deg_max']:.3g}, "
                  f"rudder TV {r['rudder_tv_deg']:.3g}, diverged {r['n_diverged']}")
        g = hf["goal"]
        print(f"  goal vs ISMC: median ratio {g['median_rms_ratio']:.3g}, worst decile ratio "
              f"{g['worst_decile_ratio']:.3g}, TV ratio {g['rudder_tv_ratio']:.3g}, network "
              f"contributes {g.get('network_contributes')}: {'met' if g['met'] else 'NOT met'}")
    par = summary.get("pareto")
    if par:
        print(f"pareto: {len(par['front'])} front points of {par['n_candidates']} feasible "
              f"candidates; chosen by rule: {par['rule']}")
        for row in par["front"]:
            print(f"  {'*' if row['chosen'] else ' '} RMS {row['rms_median_rad']:.4g} rad, "
                  f"TV {row['tv_rate_median_rad_s']:.4g} rad/s: " + ", ".join(
                      f"{k} = {v:.3g}" for k, v in row["gains"].items()))
    ver = summary.get("verification")
    if ver:
        print(f"verification: {ver['checks']} checks, failed {ver['failed_checks'] or 'none'};"
              f" long horizon: {ver['long_horizon']['detail']}")
    if "design_file" in summary:
        print(f"wrote {summary['design_file']}")


__all__ = ["print_summary", "tune_table"]
