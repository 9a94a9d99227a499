# %%
"""Generate the C controller, compile it, and call the compiled step from Python.

Needs a C compiler (``cc``/``gcc`` or ``$CC``).

Run: python examples/export_c_controller.py
"""

import tempfile
from pathlib import Path

import numpy as np

import srwnn

# %%
params = srwnn.ControllerParams(n_wavelets=2)

with tempfile.TemporaryDirectory() as tmp:
    pkg = srwnn.generate_c_package(Path(tmp) / "c", params)
    print("wrote", sorted(p.name for p in Path(tmp, "c").iterdir()))

# %%
compiled = srwnn.build_controller(params)  # compiled once, cached by a hash of the source
step = srwnn.controller_step_function(params)  # the CasADi reference

layout = srwnn.ParameterLayout(2, params.n_wavelets)
A = srwnn.initial_weights(layout, rng=1)
x, ref = np.array([2.1, 0.05]), np.array([2.0, 0.7, -0.18])
mem, theta_u = np.zeros(layout.n_pairs), np.array([0.1, 0.0, 0.05])

c_out = compiled.step(x, ref, A, mem, theta_u)
vm_out = step(x, ref, A, mem, theta_u)
for name, a, b in zip(("delta", "A_next", "mem_next", "theta_u_next"), c_out, vm_out,
                      strict=True):
    err = np.max(np.abs(np.ravel(a) - np.asarray(b).ravel()))
    print(f"{name:13s} C vs CasADi VM: max |difference| {err:.1e}")
