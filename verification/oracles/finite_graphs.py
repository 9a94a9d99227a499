"""The design's own graphs are finite on its operating box (issue 15 item 8, "a NaN plant
passes").

The proofs are about the nominal model and the error dynamics, and the trajectory checks
run the matched teacher plant, so a plant whose right-hand side is NaN everywhere (``r
sqrt(-1 - psi^2)``) once passed ``srwnn verify --quick`` 20/20. This check evaluates every
graph of the design (the plant's right-hand side, the nominal model, the disturbance, the
network and every signal of the controller sample) at points of its operating box and fails
at the first non-finite value, naming the graph and the point. It applies to every law: a
heading law's graphs are the plant's heading, ``F_bar``, ``B_bar`` and the network at its
input map (measured extras and the kept previous command included); a strict-feedback
law's are the plant's ``f``, ``g``, ``nominal_f`` and the steps' networks.

The box: headings in [-pi, pi] (written where the plant holds them, ``heading_index``; the
other states at ``x0``, or ``x0`` moved by up to 10 % where the plant does not say),
yaw rates in [-1, 1] rad/s, the measurement the law reads of those states (``law.measure``),
rudder commands across the limit (``delta_max``, 0.5 rad if none), ``t`` in [0, 60] s,
references with ``|psi_d| <= 3``, ``|psi_d_dot| <= 1.3``, ``|psi_d_ddot| <= 1`` (a
strict-feedback reference's higher derivatives in [-1, 1]), the network's own
initial-weight draws (three seeds; zero weights without a draw), memories in [-0.5, 0.5],
``theta_u_hat`` in [0, 1] and the controller's own states (``aux``) in [-1, 1] (a held
rudder command across the limit).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from srwnn.numeric.simulate.evaluate import signals_function
from srwnn.symbolic.design import Design, require_design
from srwnn.symbolic.laws.law import DELTA_PREV, HeadingLaw
from srwnn.symbolic.laws.signals import aux_names, network_input
from srwnn.symbolic.plants.disturbance import evaluate_disturbance
from srwnn.symbolic.plants.model import N_HEADING
from srwnn.verification.result import CheckResult, source_of

#: Points of the box (``quick``: a quarter).
BOX_POINTS = 400


def operating_box(design: Design, n: int, seed: int = 0) -> dict[str, np.ndarray]:
    """``n`` points of the design's operating box, one column each.

    Returns
    -------
    dict
        ``x`` (plant states), ``measured`` (what the law reads of them), ``heading``
        (``[psi, r]``), ``delta``, ``t``, ``ref``, ``A``, ``mem``, ``theta_u`` (and
        ``dmem_dA``, stacked horizontally, in the recurrent mode; ``aux`` for a controller
        with states of its own).
    """
    design = require_design(design)
    rng = np.random.default_rng(seed)
    plant, net, law = design.plant, design.approximator, design.law
    X = np.repeat(np.asarray(plant.x0, dtype=float)[:, None], n, axis=1)
    psi, r = rng.uniform(-math.pi, math.pi, n), rng.uniform(-1.0, 1.0, n)
    if plant.heading_index is not None:
        X[plant.heading_index[0]], X[plant.heading_index[1]] = psi, r
    else:
        X = X * (1 + rng.uniform(-0.1, 0.1, X.shape)) + rng.uniform(-0.1, 0.1, X.shape)
    limit = design.params.delta_max if math.isfinite(design.params.delta_max) else 0.5
    draws = ([np.asarray(net.init(np.random.default_rng(s)), dtype=float).ravel()
              for s in range(3)] if net.init is not None else [np.zeros(net.n_A)])
    A = np.stack([draws[k % len(draws)] for k in range(n)], axis=1)
    box = {"x": X, "heading": np.vstack([psi, r]), "delta": rng.uniform(-1.2, 1.2, n) * limit,
           "t": rng.uniform(0.0, 60.0, n),
           "ref": np.vstack([rng.uniform(-3, 3, n), rng.uniform(-1.3, 1.3, n),
                             rng.uniform(-1, 1, n)]),
           "A": A, "mem": rng.uniform(-0.5, 0.5, (net.n_mem, n)),
           "theta_u": rng.uniform(0.0, 1.0, (law.n_theta(design), n))}
    if net.recurrent:
        box["dmem_dA"] = rng.normal(size=(net.n_mem, net.n_A * n))
    # drawn after the paper's entries, so that its box (and its figures) stay as they were
    n_ref = law.n_ref(design)
    if n_ref > 3:  # a strict-feedback reference: [y_d, y_d', ..., y_d^(n)]
        box["ref"] = np.vstack([box["ref"], rng.uniform(-1, 1, (n_ref - 3, n))])
    names = aux_names(design)
    if names:
        box["aux"] = np.vstack([rng.uniform(-1.2, 1.2, n) * limit
                                if name in ("delta", DELTA_PREV) else rng.uniform(-1, 1, n)
                                for name in names])
    x = ca.SX.sym("x", plant.n_states)
    measured = ca.Function("measured", [x], [law.measure(design, plant, x)])
    box["measured"] = np.asarray(measured.map(n)(X), dtype=float)
    if law.kind == HeadingLaw.kind:
        box["heading"] = box["measured"][:N_HEADING]
    return box


def _network(design: Design) -> tuple[ca.Function, tuple[str, ...]]:
    """The network at the law's input: a heading law's input map (its measured extras and
    kept command included), a strict-feedback law's steps."""
    net, law = design.approximator, design.law
    y = ca.SX.sym("y", law.n_measured(design))
    ref = ca.SX.sym("ref", law.n_ref(design))
    mem, A = ca.SX.sym("mem", net.n_mem), ca.SX.sym("A", net.n_A)
    n_aux = len(aux_names(design))
    aux = ca.SX.sym("aux", n_aux) if n_aux else None
    x_in = (network_input(design, y, ref, aux) if law.kind == HeadingLaw.kind
            else net.inputs(y, ref))
    out, mem_next, dy = net.function(x_in, mem, A)
    ins, feeds = [y, ref, mem, A], ("measured", "ref", "mem", "A")
    if aux is not None:
        ins, feeds = [*ins, aux], (*feeds, "aux")
    return ca.Function("network", ins, [out, mem_next, dy]), feeds


def _graphs(design: Design) -> dict[str, tuple[ca.Function, tuple[str, ...]]]:
    """Each graph checked, with the box entries it is fed."""
    plant = design.plant
    out = {"plant rhs": (plant.rhs, ("x", "delta", "t"))}
    if design.law.kind == HeadingLaw.kind:
        out.update({"plant heading": (plant.heading, ("x",)),
                    "nominal F_bar": (plant.nominal_F, ("heading",)),
                    "nominal B_bar": (plant.nominal_B, ("heading",))})
    else:  # the chain's own parts, x_i' = f_i + g_i x_(i+1), and what the law knows of f
        parts = plant.graphs()
        out.update({f"plant {k}": (parts[k], ("x",)) for k in ("f", "g", "nominal_f")})
    out["network"] = _network(design)
    sample = signals_function(design)
    # the sample reads the measurement as its "x"; every other input by its own name
    out["controller sample"] = (sample, tuple("measured" if k == "x" else k
                                              for k in sample.name_in()))
    if design.disturbance is not None:
        t, x = ca.SX.sym("t"), ca.SX.sym("x", plant.n_states)
        d = (evaluate_disturbance(design.disturbance, t, x, plant.heading)
             if design.law.kind == HeadingLaw.kind else design.disturbance(t, x))
        out["disturbance"] = (ca.Function("disturbance", [t, x], [ca.SX(d)]), ("t", "x"))
    return out


def finite_graphs_check(design: Design, quick: bool = False) -> CheckResult:
    """Every graph of the design is finite at every point of its operating box.

    Returns
    -------
    CheckResult
        ``figure`` the number of graphs with a non-finite value; ``data`` the graphs
        checked, the points and, for the first failure, the graph, output and point.
    """
    design = require_design(design)
    n = BOX_POINTS // 4 if quick else BOX_POINTS
    box = operating_box(design, n)
    bad: list[str] = []
    first: dict[str, object] = {}
    graphs = _graphs(design)
    for name, (f, feeds) in graphs.items():
        outs = f.map(n)(*[box[k] for k in feeds])
        outs = outs if isinstance(outs, (list, tuple)) else [outs]
        for k_out, v in enumerate(outs):
            v = np.atleast_2d(np.asarray(v, dtype=float))
            if v.size == 0 or np.all(np.isfinite(v)):
                continue
            bad.append(name)
            if not first:
                i, j = (int(k) for k in np.argwhere(~np.isfinite(v))[0])
                col = j // max(v.shape[1] // n, 1)  # a mapped output: n blocks of columns
                first = {"graph": name, "output": f.name_out(k_out), "value": float(v[i, j]),
                         "point": {k: np.asarray(box[k])[..., col].tolist()
                                   for k in feeds if k != "dmem_dA"}}
            break
    passed = not bad
    where = (f": {first['graph']} output {first['output']} = {first['value']} at "
             f"{first['point']}" if first else "")
    return CheckResult(
        name="the design's graphs are finite on its operating box", passed=passed,
        figure=len(bad),
        detail=f"{len(graphs)} graphs ({', '.join(graphs)}) at {n} points: "
        + ("all finite" if passed else f"non-finite in {', '.join(bad)}{where}"),
        source=source_of(finite_graphs_check),
        data={"graphs": list(graphs), "points": n, "non_finite": bad, "first": first})


def finite_graphs_results(design: Design, quick: bool) -> list[CheckResult]:
    """:func:`finite_graphs_check` (the registry's check)."""
    return [finite_graphs_check(design, quick)]


__all__ = ["BOX_POINTS", "finite_graphs_check", "finite_graphs_results", "operating_box"]
