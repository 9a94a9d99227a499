"""The planted bugs of the mutation run (issue 20): each one a plausible mistake a careful
reviewer could miss, applied to a scratch copy of the package (never the working tree) by
:mod:`run` (benchmarks/mutation/run.py).

A mutant replaces one exact text of one file (it must occur exactly once) and names the
commands that should catch it: ``srwnn verify --quick`` with the options that put the bug
in play (a robust modification, a wrapping plant), ``srwnn codegen`` + ``srwnn
check-package`` for the C templates. ``core`` mutants make the core set (under 15 minutes
here); ``owner`` marks a hole another engineer closes (listed in the table, not run).
"""

from __future__ import annotations

from dataclasses import dataclass

#: ``srwnn verify --quick --json`` on the paper's design.
VERIFY = ("verify", "--quick", "--json")

#: codegen into the scratch folder, then check-package on it (``{pkg}`` is filled in).
PACKAGE = (("codegen", "--out", "{pkg}", "--force", "--json"), ("check-package", "{pkg}"))


@dataclass(frozen=True)
class Mutant:
    """One planted bug.

    Attributes
    ----------
    name : str
    file : str
        Path in the repository (``symbolic/...``, ``numeric/...``, ``verification/...``).
    old, new : str
        The exact text replaced (once) and its replacement.
    why : str
        The mistake, as a reviewer would describe it.
    commands : tuple of tuple of str
        srwnn argument lists (``{pkg}`` is a scratch package folder).
    core : bool
    owner : str
        Another engineer's hole (not run here), or "".
    tests : tuple of str
        Unit-test files run when the commands do not catch it (does only a test see it?).
    """

    name: str
    file: str
    old: str
    new: str
    why: str
    commands: tuple[tuple[str, ...], ...] = (VERIFY,)
    core: bool = True
    owner: str = ""
    tests: tuple[str, ...] = ()


def verify(*options: str) -> tuple[tuple[str, ...], ...]:
    """``srwnn verify --quick --json`` with ``options``."""
    return ((*VERIFY, *options),)


MUTANTS: tuple[Mutant, ...] = (
    # ---- the four holes of issue 20 ----------------------------------------------------
    Mutant("H1 sigma side condition", "verification/proofs/bound_forms.py",
           "q = max_(1 / k1, k1 + 1 / (2 * k2))", "q = max_(1 / k1, k1)",
           "the sigma bound's condition sigma2 >= 4 beta^2 q with the 1/(2 K2) dropped",
           verify("--modification", "sigma")),
    Mutant("H2 modification E2 unwrapped", "symbolic/laws/signals.py",
           "wrap=design.plant.wrap_heading, T=design.params.T",
           "wrap=False, T=design.params.T",
           "the robust modification's E2 formed without the heading wrap (since issue 17 the "
           "modification's E2 is the law's own, built once with eq. (24)'s errors)",
           verify("--modification", "e", "--plant", "sway-yaw")),
    Mutant("H3 C output finiteness", "numeric/codegen/templates/api.c.tmpl",
           "\n        || !srwnn_within(delta, 1, SRWNN_DELTA_LIMIT)", "",
           "the C step no longer checks delta for finiteness (nor its range); since the cpkg "
           "merge check-package's fault injection exercises that path", PACKAGE),
    Mutant("H4 control law unwrapped", "symbolic/laws/control_law.py",
           "    if wrap:  # the shortest turn", "    if False:  # the shortest turn",
           "the control law ignores the heading wrap (the 6-DOF takes the long turn)",
           verify("--plant", "6dof")),
    # ---- symbolic/laws -------------------------------------------------------------------
    Mutant("sigma leakage sign", "symbolic/laws/modifications/sigma.py",
           "theta_dot - ctx.lambda2 * s2 * ctx.theta_u_hat",
           "theta_dot + ctx.lambda2 * s2 * ctx.theta_u_hat",
           "the theta_u leakage of the sigma-modification added instead of subtracted",
           verify("--modification", "sigma")),
    Mutant("e-modification statement sign", "symbolic/laws/modifications/e_modification.py",
           'return (-(self.setting("sigma1", ctx) * ctx.lambda1) * scale * ctx.A_hat,',
           'return ((self.setting("sigma1", ctx) * ctx.lambda1) * scale * ctx.A_hat,',
           "the e-modification's stated change of A_hat with the wrong sign",
           verify("--modification", "e")),
    Mutant("projection direction", "symbolic/laws/modifications/projection.py",
           "ca.fmax(ca.dot(y, u), 0) / ca.fmax(uu, _FLOOR) * u",
           "ca.fmax(-ca.dot(y, u), 0) / ca.fmax(uu, _FLOOR) * u",
           "the ball projection acts when the rate points inwards instead of outwards",
           verify("--modification", "projection")),
    Mutant("dead zone saturation", "symbolic/laws/modifications/deadzone.py",
           "ca.fmin(ca.fmax(ca.fabs(E2) / width - 1, 0), 1)",
           "ca.fmin(ca.fmax(ca.fabs(E2) / width - 1, 0), 2)",
           "the dead zone's factor saturates at 2 instead of 1 (adaptation doubled)",
           verify("--modification", "deadzone")),
    Mutant("eq. (24) E1 sign", "symbolic/laws/control_law.py",
           "+ ddpsi_d - k2 * E2 - E1", "+ ddpsi_d - k2 * E2 + E1",
           "the -E1 coupling term of eq. (24) with the wrong sign"),
    Mutant("regressor without |x1|", "symbolic/laws/control_law.py",
           "return ca.vertcat(1, ca.fabs(x[0]), ca.fabs(x[1]))",
           "return ca.vertcat(1, x[0], ca.fabs(x[1]))",
           "Lambda_u of eq. (23) with psi instead of |psi|"),
    Mutant("boundary layer sign", "symbolic/laws/control_law.py",
           "return E2 / (ca.fabs(E2) + beta)", "return E2 / (ca.fabs(E2) - beta)",
           "the boundary layer of eq. (24) divides by |E2| - beta"),
    Mutant("eq. (22) Taylor sign", "symbolic/laws/error_dynamics.py",
           "omega = omega_hat + ca.dot(A_tilde, taylor) + sym.alpha",
           "omega = omega_hat - ca.dot(A_tilde, taylor) + sym.alpha",
           "the error model of Omega with the Taylor term subtracted"),
    Mutant("Assumption 4 worst case sign", "symbolic/law_derivation.py",
           "worst = ca.substitute(cl.vdot3, s.alpha, 0) + ca.fabs(c_alpha) * cl.delta_u",
           "worst = ca.substitute(cl.vdot3, s.alpha, 0) - ca.fabs(c_alpha) * cl.delta_u",
           "the worst admissible alpha taken as the best (|alpha| <= delta_u read the wrong "
           "way): the theta_u law is solved with the wrong sign"),
    Mutant("V3 without the 1/2", "symbolic/laws/lyapunov.py",
           "        + ca.dot(A_tilde, A_tilde) / (2 * lambda1)",
           "        + ca.dot(A_tilde, A_tilde) / lambda1",
           "eq. (27)'s A_tilde term without its 1/2 (the solved law doubles)"),
    Mutant("sampled update ignores T", "symbolic/laws/adaptation.py",
           "return value + T * rate", "return value + 0.1 * rate",
           "the Euler step of the laws uses the default period whatever T is"),
    # ---- symbolic/networks ---------------------------------------------------------------
    Mutant("SRWNN dilation", "symbolic/networks/wavelet.py",
           'z_jk = (u_jk - p["m"][q]) / p["d"][q]', 'z_jk = (u_jk - p["m"][q]) * p["d"][q]',
           "eq. (6) multiplies by the dilation instead of dividing"),
    Mutant("RTRL sensitivity", "symbolic/networks/wavelet.py",
           "S_next = ca.jacobian(mem_next, A) + ca.mtimes(ca.jacobian(mem_next, mem), S)",
           "S_next = ca.jacobian(mem_next, A)",
           "the recurrent gradient drops the memory's own sensitivity"),
    # ---- symbolic/plants -----------------------------------------------------------------
    Mutant("sway-yaw drag sign", "symbolic/plants/sway_yaw.py",
           'c["Y_vv"] * v * ca.fabs(v)', 'c["Y_vv"] * v * v',
           "the sway cross-flow drag v|v| written v^2 (no longer opposes the motion)",
           verify("--plant", "sway-yaw")),
    Mutant("REMUS yaw drag sign", "symbolic/plants/remus_yaw.py",
           "return self.f_linear * r + self.f_quadratic * r * ca.fabs(r)",
           "return self.f_linear * r + self.f_quadratic * r * r",
           "the yaw model's quadratic drag r|r| written r^2 (eq. 3)"),
    # ---- numeric/simulate ----------------------------------------------------------------
    Mutant("RK4 stage", "numeric/integrators.py",
           "k2 = rate(2 * i + 1, x + h / 2 * k1)", "k2 = rate(2 * i + 1, x + h * k1)",
           "the second RK4 stage steps a full h instead of h/2"),
    # ---- numeric/codegen templates -------------------------------------------------------
    Mutant("C step argument order", "numeric/codegen/templates/api.c.tmpl",
           "    arg[3] = mem;\n    arg[4] = theta_u;",
           "    arg[3] = theta_u;\n    arg[4] = mem;",
           "the C step passes theta_u_hat and the memory in each other's place", PACKAGE),
    Mutant("C rollout logs the old state", "numeric/codegen/templates/api.c.tmpl",
           "if (Z) srwnn_copy(Z + (long)n * SRWNN_N_Z, nxt, SRWNN_N_Z);",
           "if (Z) srwnn_copy(Z + (long)n * SRWNN_N_Z, cur, SRWNN_N_Z);",
           "the C rollout records the state before the sample instead of after; since the "
           "rollchk merge check-package runs the rollout against its chained sample and the VM",
           PACKAGE, tests=("tests/numeric/test_compiled_equivalence.py",)),
    # ---- numeric/simulate: the public edge -----------------------------------------------
    Mutant("checked step takes NaN", "numeric/simulate/evaluate.py",
           "    if not np.all(np.isfinite(arr)):\n        flat",
           "    if False:\n        flat",
           "the checked step (srwnn.controller_step_function) no longer refuses a non-finite "
           "input: the unchecked graph's saturation turns a NaN heading into a finite command",
           core=False, tests=("tests/numeric/test_evaluate.py",)),
    # ---- verification/proofs (a lenient checker) -----------------------------------------
    Mutant("stated-term check always passes", "verification/proofs/stated_results.py",
           "passed=by is not None, figure", "passed=True, figure",
           "the stated-term check reports a pass whatever it found (a check that cannot "
           "fail)", verify("--modification", "sigma")),
    Mutant("finite-graphs check always passes", "verification/oracles/finite_graphs.py",
           "    passed = not bad\n", "    passed = True\n",
           "the finite-graphs check reports a pass whatever it found (a check that cannot "
           "fail)", tests=("tests/verification/test_finite_graphs.py",)),
)


def by_name(name: str) -> Mutant:
    """The mutant called ``name``.

    Raises
    ------
    KeyError
        For an unknown name.
    """
    for m in MUTANTS:
        if m.name == name:
            return m
    raise KeyError(name)
