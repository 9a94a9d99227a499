# %%
"""Generate the C controller, compile it, and call the compiled step from Python.

Needs a C compiler (``cc``/``gcc`` or ``$CC``).

Run: python examples/export_c_controller.py
"""

import json
import tempfile
from pathlib import Path

import numpy as np

import srwnn

# %%
design = srwnn.paper_design(n_wavelets=2)  # the paper's design with two wavelets

with tempfile.TemporaryDirectory() as tmp:
    pkg = srwnn.generate_c_package(design, Path(tmp) / "c")
    print("wrote", sorted(p.name for p in Path(tmp, "c").iterdir()))
    manifest = json.loads((pkg.directory / "srwnn_manifest.json").read_text())
    assert manifest["design"]["fingerprint"] == design.fingerprint()  # names its design
    print("the manifest names the design", manifest["design"])

# %%
compiled = srwnn.build_controller(design)  # compiled once, cached by a hash of the source
step = srwnn.controller_step_function(design)  # the CasADi reference, inputs checked

net = design.approximator
A = net.init(np.random.default_rng(1))
x, ref = np.array([2.1, 0.05]), np.array([2.0, 0.7, -0.18])
mem, theta_u = np.zeros(net.n_mem), np.array([0.1, 0.0, 0.05])

c_out = compiled.step(x, ref, A, mem, theta_u)
vm_out = step(x, ref, A, mem, theta_u)
for name, a, b in zip(("delta", "A_next", "mem_next", "theta_u_next"), c_out, vm_out,
                      strict=True):
    err = np.max(np.abs(np.ravel(a) - np.ravel(b)))
    print(f"{name:13s} C vs CasADi VM: max |difference| {err:.1e}")

# The checked step refuses a non-finite input instead of commanding the rudder:
try:
    step([float("nan"), 0.0], ref, A, mem, theta_u)
except ValueError as exc:
    print(f"NaN heading refused: {exc}")
