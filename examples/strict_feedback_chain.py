# %% [markdown]
# # Your own chain: order-n adaptive backstepping by AD, with the proofs attached
#
# A third-order strict-feedback plant written as a user writes it: `f` and `g` as lists of
# callables of the state, the law knowing all of `f` but one term of step 3. srwnn builds the
# virtual controls alpha_1, alpha_2 and their time derivatives by CasADi AD, solves the
# adaptation laws from V_3, proves the V_3 identity with the gains symbolic, runs the
# trajectory check, simulates and exports C (issue 18; docs/strict-feedback.md).

# %%
import sys
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np

import srwnn
from srwnn.verification.checks import registry, run_checks

# x1' = x2 - 0.5 sin(x1);  x2' = (1 + 0.1 x1^2) x3;  x3' = -x3 + 0.8 x1 x2 + 2 u.
# The law knows all of it but the 0.8 x1 x2 of step 3: an SRWNN on (x1, x2, x3) learns it.
f = [lambda x: -0.5 * ca.sin(x[0]), lambda x: 0.0, lambda x: -x[2] + 0.8 * x[0] * x[1]]
g = [lambda x: 1.0, lambda x: 1.0 + 0.1 * x[0] ** 2, lambda x: 2.0]
nominal_f = [f[0], f[1], lambda x: -x[2]]
plant = srwnn.StrictFeedbackPlant(f, g, nominal_f=nominal_f, x0=[0.4, 0.0, 0.0], u_max=1.5,
                                  name="my chain")

# %%
design = srwnn.backstepping_design(
    plant, gains=[2.0, 2.0, 2.0], approximators={3: srwnn.srwnn_approximator(1, n_inputs=3)},
    params=srwnn.ControllerParams(lambda1=0.5, lambda2=0.05, beta=0.1, delta_max=1.5))
print("design:", design.fingerprint()[:16], design.describe()["law"]["order"], "steps")

# The laws, solved from V_3 (eqs. 25-26 at step 3): evaluated at one point.
laws = srwnn.derive_adaptation_laws(design).function()
x, ref = [0.4, 0.1, -0.2], [0.0, 0.5, 0.0, -0.125]
A0 = design.approximator.init(np.random.default_rng(0))
A_dot, theta_dot = laws(x, ref, A0, np.zeros(design.approximator.n_mem), np.zeros(4))
print("A_hat_dot[:3] =", np.asarray(A_dot).ravel()[:3].round(4))

# %% [markdown]
# The checks of the strict-feedback law (the others are the paper's law's and are skipped,
# each with its reason): the V_3 identity on this design (quick: at random points), the
# proofs on the proof chain at n = 2, 3, 4 with every gain symbolic, the rejection of wrong
# derivatives, V_3 along a matched trajectory.

# %%
mine = [c for c in registry() if c.name.startswith(("V_n identity and bound (issue 18",
                                                    "V_n identity rejects", "V_n along"))]
checks = run_checks(design, quick=True, checks=mine)
for r in checks:
    print("PASS" if r.passed else "FAIL", r.name)
assert checks and all(r.passed for r in checks)

# %%
scenario = srwnn.Scenario(name="sine", disturbance=False, horizon=30.0,
                          heading=lambda t: 0.5 * ca.sin(0.4 * t))
run = srwnn.simulate(design, scenario)
run_c = srwnn.simulate(design, scenario, backend="c")
print(f"MSE(z1) = {run.mse:.3g} (C: {run_c.mse:.3g}), max |u| = {run.max_abs_delta:.3g}")
assert abs(run.mse - run_c.mse) < 1e-9 and run.mse < 0.05

# %%
out = Path(sys.argv[1]) if len(sys.argv) > 1 and "ipykernel" not in sys.argv[0] else Path(
    tempfile.mkdtemp())
pkg = srwnn.generate_c_package(design, out / "c", scenario)
print("C package:", sorted(p.name for p in pkg.files), pkg.sizes["N_X"], "states")
