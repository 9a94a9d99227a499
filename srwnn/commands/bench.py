"""`srwnn bench`: benchmark the compiled controller."""

from __future__ import annotations

import argparse
import sys

from srwnn.cli_errors import CLIError
from srwnn.numeric.bench.modifications import modification_step_ratios
from srwnn.numeric.bench.plants import bench_plants
from srwnn.numeric.files import json_text
from srwnn.options import add_design_arguments, check_period, design_from_args
from srwnn.symbolic.laws.signals import aux_names
from srwnn.symbolic.networks.wavelet import MAX_WAVELETS

HELP = "benchmark the compiled controller"
DESCRIPTION = """\
Time the generated C controller against its alternatives, all in the same run (ratios are
meaningful within one run only; the figures are medians of --repeats timings):

  step_ns           ns per compiled srwnn_step, by N_w (a C loop times it, no Python)
  floor_ns          the same loop over benchmarks/floor_step_nw1.c, a hand-fused N_w = 1 step
                    (looked up in $SRWNN_FLOOR_SOURCE, ./benchmarks/, the checkout; null if absent)
  casadi_call_ns    the CasADi step Function called from Python, f(x, ref, A, mem, theta_u)
  casadi_buffer_ns  the same Function through Function.buffer() (CasADi VM, preset buffers)
  rollout_s         the compiled rollout of the paper scenario (600 samples, 10 RK4 substeps)
  python_control_s  control.input_output_response on the same closed loop (a discrete nlsys
                    with the log as outputs: two CasADi calls per sample, update and output)
  compile_s         seconds of gcc -O3 on the generated source, by N_w (uncached)

Also: codegen_s (CasADi generation, by N_w), monte_carlo_s for monte_carlo_n rollouts on
monte_carlo_threads (2) threads, step_exponent (log-log slope of step_ns over N_w;
step_exponent_large over N_w >= 8), floor_rel_error (the floor against CasADi's VM; above
1e-12 the floor computes another step and its ratio and target are null), ratios and targets
(issue 5's targets, true/false, null when not measured).

Sections beyond the controller step (each a JSON key; --sections picks them, default all;
--quick keeps only "modifications", shortened):

  modifications     ns per step of each robust modification (issue 9) and its ratio to none
                    (goal <= 1.3x), the fastest of interleaved rounds
  plants            a 200 s zigzag rollout of each plant (remus-yaw, sway-yaw, 6dof), compiled
                    and in the CasADi VM: x real time (goal >= 4000) and x VM (goal >= 100)
  tune              srwnn tune's evaluation on Dask: kernel rollouts/s, evaluations/s with 1
                    and 2 workers, scheduling overhead per task by batch size, and the
                    smallest batch that keeps it under 5 % (starts two LocalClusters)

The design options (--k1 ... --plant, --modification, --design FILE) set the design whose
N_w is swept (the paper's by default; the floor is Table 1's N_w = 1 step on the remus-yaw
plant, so another design makes it not comparable, and floor_rel_error says so). Its network
must be the SRWNN with the truncated gradient (the C timing loop's signature): another
network is refused (exit 2). --json prints "design" ({"fingerprint", "name"}) first.

example:
  srwnn bench --json            full run, N_w = 1..64, about a minute
  srwnn bench --quick --json    smoke run, N_w = 1, 2, 4, a few seconds
  srwnn bench --quick --k2 0.6 --plant-split exact --json
"""


def _wavelet_list(text: str) -> list[int]:
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"wavelets must be integers, got {text!r}") from None
    if not values or min(values) < 1 or max(values) > MAX_WAVELETS:
        raise argparse.ArgumentTypeError(
            f"wavelets must be integers in [1, {MAX_WAVELETS}], got {text!r}")
    return values


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add this subcommand's options to ``parser``."""
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument("--quick", action="store_true",
                        help="smoke run: N_w = 1, 2, 4, 3 repeats, 200 Monte Carlo rollouts")
    parser.add_argument("--wavelets", type=_wavelet_list, default=None, metavar="LIST",
                        help="comma-separated N_w values (default 1,2,4,8,16,32,64)")
    parser.add_argument("--repeats", type=int, default=None,
                        help="timings per figure (default 5; 3 with --quick)")
    parser.add_argument("--monte-carlo", type=int, default=None, metavar="N",
                        help="rollouts of the Monte Carlo timing (default 10000; 0 skips)")
    parser.add_argument("--sections", type=_section_list, default=None, metavar="LIST",
                        help="comma-separated extra sections: " + ",".join(SECTIONS)
                        + " (default all; modifications only with --quick)")
    add_design_arguments(parser, plant=False, exclude=("--wavelets",))


#: The extra sections of the run, in order.
SECTIONS = ("modifications", "plants", "tune")


def _section_list(text: str) -> list[str]:
    values = [v.strip() for v in text.split(",") if v.strip()]
    bad = [v for v in values if v not in SECTIONS]
    if bad:
        raise argparse.ArgumentTypeError(f"sections must be among {SECTIONS}, got {bad[0]!r}")
    return values


def run_sections(sections: list[str], design: object, quick: bool,
                 say: object) -> dict[str, object]:
    """The extra sections' figures, keyed by section name."""
    out: dict[str, object] = {}
    if "modifications" in sections:
        say("robust modifications: step time against none")
        out["modifications"] = modification_step_ratios(
            design, rounds=5 if quick else 15, n_iter=20_000 if quick else 200_000)
    if "plants" in sections:
        say("plants: 200 s zigzag rollouts, compiled and in the VM")
        out["plants"] = bench_plants(repeats=3 if quick else 5)
    if "tune" in sections:
        from srwnn.numeric.tuning.distributed import tune_benchmark

        say("tune: Dask evaluation (two LocalClusters)")
        out["tune"] = tune_benchmark(quick=quick)
    return out


def run(args: argparse.Namespace) -> int:
    """Run the benchmarks; print JSON or a table."""
    from srwnn.numeric.bench.measure import (
        FLOOR_RTOL,
        WAVELETS,
        check_counts,
        run_benchmarks,
    )

    wavelets = args.wavelets or ([1, 2, 4] if args.quick else list(WAVELETS))
    repeats = args.repeats if args.repeats is not None else (3 if args.quick else 5)
    if repeats < 1:
        raise ValueError(f"--repeats must be >= 1, got {repeats!r}")
    mc = args.monte_carlo if args.monte_carlo is not None else (200 if args.quick else 10_000)
    if mc < 0:
        raise ValueError(f"--monte-carlo must be >= 0, got {mc!r}")
    design = design_from_args(args)
    check_period(design)
    check_counts(design, repeats, mc, len(wavelets), names=("--repeats", "--monte-carlo"))
    net = design.approximator
    if net.family != "srwnn" or net.recurrent:
        raise CLIError(f"bench times the SRWNN's N_w series with the truncated gradient; the "
                       f"design's network is {net.name!r} (gradient {net.gradient})")
    states = aux_names(design)
    if states:  # its C loop and CasADi calls pass the step's five inputs
        raise CLIError(f"bench times the step without controller states of its own; the "
                       f"design's controller keeps {', '.join(states)} (its law "
                       f"{design.law.name!r} or its input map)")
    res = {"design": design.identity(), **run_benchmarks(
        wavelets, design=design, repeats=repeats,
        step_iters=50_000 if args.quick else 200_000, monte_carlo=mc,
        log=lambda msg: print(f"srwnn bench: {msg}", file=sys.stderr))}
    sections = args.sections if args.sections is not None else (
        ["modifications"] if args.quick else list(SECTIONS))
    res.update(run_sections(sections, design, args.quick,
                            lambda msg: print(f"srwnn bench: {msg}", file=sys.stderr)))
    if args.json:
        sys.stdout.write(json_text(res))
        return 0
    print("N_w   step_ns   compile_s")
    for key, ns in res["step_ns"].items():
        print(f"{key:>3} {ns:9.1f} {res['compile_s'][key]:11.2f}")
    for key in ("floor_ns", "casadi_call_ns", "casadi_buffer_ns", "rollout_s",
                "python_control_s", "monte_carlo_s", "step_exponent", "step_exponent_large"):
        print(f"{key}: {res[key]}")
    floor_err = res["floor_rel_error"]
    for key, ok in res["targets"].items():
        state = "met" if ok else ("not measured" if ok is None else "MISSED")
        if key == "step_within_1.5x_floor" and floor_err is not None and floor_err > FLOOR_RTOL:
            state = f"not comparable (the floor differs from the design by {floor_err:.2g})"
        print(f"target {key}: {state}")
    for m, r in res.get("modifications", {}).items():
        print(f"modification {m}: {r['ns_per_step']:.1f} ns, {r['ratio']:.2f}x none")
    for r in res.get("plants", []):
        print(f"plant {r['plant']}: {r['realtime_over_compiled']:.0f}x real time, "
              f"{r['casadi_over_compiled']:.1f}x the CasADi VM")
    if "tune" in res:
        print(f"tune: {json_text(res['tune'], indent=None).strip()}")
    return 0
