"""The verify table of docs/strict-feedback.md: the V_n proofs at n = 2, 3, 4 and the wrong
derivatives they reject (not a timing; prints a Markdown table).

Usage: python benchmarks/verify_strict_feedback.py

Per order: on the proof chain with a network at step n, the V_n identity (beta symbolic and
beta = 0) and the bound (beta symbolic and 0), each proved by sympy with every gain
symbolic; on the proof chain with networks at steps n-1 and n, the right design at random
points and each wrong virtual-control derivative (srwnn.verification.proofs.strict_feedback.
wrong_derivatives), with the relative size of V_n_dot - closed form that refutes it.
"""

from __future__ import annotations

import time

from srwnn.verification.proofs.strict_feedback import (
    PROOF_ORDERS,
    bound_check,
    identity_check,
    proof_chain_design,
    wrong_derivatives,
)


def main() -> int:
    """Run and print."""
    hooks = wrong_derivatives()
    print("| n | identity, beta symbolic | identity, beta = 0 | bound, beta symbolic | "
          "bound, beta = 0 | coupled (networks at n-1, n), right | "
          + " | ".join(k.replace("_", " ") for k in hooks) + " | time (s) |")
    print("|---" * (7 + len(hooks)) + "|")
    for n in PROOF_ORDERS:
        t0 = time.perf_counter()
        d = proof_chain_design(n)
        cells = [identity_check(d).passed, identity_check(d, beta_zero=True).passed,
                 bound_check(d).passed, bound_check(d, beta_zero=True).passed]
        dc = proof_chain_design(n, steps=(n - 1, n))
        right = identity_check(dc, exact=False)
        wrong = [identity_check(dc, derivative=h, exact=False) for h in hooks.values()]
        row = (["proved" if c else "FAIL" for c in cells]
               + [f"pass ({right.figure:.1g})" if right.passed else "FAIL"]
               + [f"fails ({r.figure:.2g})" if not r.passed else "PASSES" for r in wrong])
        print(f"| {n} | " + " | ".join(row) + f" | {time.perf_counter() - t0:.1f} |",
              flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
