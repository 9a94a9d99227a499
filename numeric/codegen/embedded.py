"""The Cortex-M4 target of the C package: build files, size and stack figures, the QEMU run.

``srwnn codegen --target cortex-m4`` adds to the package a bare-metal start
(``cm4_startup.c``: vector table, reset handler, semihosting through ``bkpt 0xAB``), a linker
script for QEMU's MPS2 AN386 board (``cm4.ld``), a test program (``target_main.c``: the step,
a short rollout and the NaN safety, printed as the exact bits of every result) and the
Makefile rules ``cortex-m4``, ``size``, ``qemu``, ``target_main_host``. The toolchain is
Debian's ``gcc-arm-none-eabi`` with ``libnewlib-arm-none-eabi``; QEMU is ``qemu-system-arm``.
"""

from __future__ import annotations

import functools
import re
import shutil
import subprocess
from pathlib import Path

import casadi as ca

from srwnn.symbolic.errors import CompilationError

#: Accepted ``--target`` values (None: host only).
TARGETS = ("cortex-m4",)
#: Files the target adds to the package, in the order they are written.
TARGET_FILES = ("target_main.c", "cm4_startup.c", "cm4.ld")
#: The issue's target flags (also in the generated Makefile).
ARM_FLAGS = ("-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard", "-O2")
#: Samples of target_main's rollout. Short: the sample calls sinf/cosf/expf, and glibc's and
#: newlib's differ in the last bit for some arguments; over 5 samples host and target agree
#: bit for bit (measured), over 20 a few state entries differ by 1 to 12 ulp.
N_ROLL = 5
#: QEMU: the MPS2 AN386 board (Cortex-M4F), semihosting output on stdio, no display.
QEMU_FLAGS = ("-M", "mps2-an386", "-cpu", "cortex-m4", "-display", "none", "-monitor", "none",
              "-serial", "none", "-chardev", "stdio,id=sh0",
              "-semihosting-config", "enable=on,target=native,chardev=sh0")
_OPS = {getattr(ca, k): k[3:].lower() for k in dir(ca) if k.startswith("OP_")}
#: Ops that are floating-point work on the target (moves, inputs, outputs, constants and
#: the sign flip ``neg`` are not counted).
FLOP_OPS = frozenset({"add", "sub", "mul", "div", "sq", "twice", "exp", "sin", "cos",
                      "sqrt", "inv", "fmin", "fmax", "fabs", "tanh", "log", "pow", "sign",
                      "atan2"})


def check_target(target: object) -> str | None:
    """Validate ``--target``.

    Raises
    ------
    ValueError
        Not None and not one of :data:`TARGETS`.
    """
    if target is not None and target not in TARGETS:
        raise ValueError(f"target must be one of {TARGETS} or None, got {target!r}")
    return target


def count_flops(f: ca.Function) -> dict[str, int]:
    """Floating-point operations of one call of SX Function ``f``, by op, and ``"total"``."""
    counts: dict[str, int] = {}
    for k in range(f.n_instructions()):
        op = _OPS.get(f.instruction_id(k), "?")
        if op in FLOP_OPS:
            counts[op] = counts.get(op, 0) + 1
    counts["total"] = sum(counts.values())
    return counts


@functools.lru_cache(maxsize=1)
def arm_toolchain() -> tuple[bool, str]:
    """Whether ``arm-none-eabi-gcc`` (with newlib) and ``-size`` are usable, and why not."""
    for tool in ("arm-none-eabi-gcc", "arm-none-eabi-size"):
        if shutil.which(tool) is None:
            return False, (f"{tool} not found (Debian: apt-get install gcc-arm-none-eabi "
                           "libnewlib-arm-none-eabi)")
    proc = subprocess.run(["arm-none-eabi-gcc", *ARM_FLAGS, "-print-file-name=libm.a"],
                          capture_output=True, text=True, check=False)
    if proc.returncode != 0 or not Path(proc.stdout.strip()).is_file():
        return False, ("arm-none-eabi-gcc has no newlib libm "
                       "(apt-get install libnewlib-arm-none-eabi)")
    return True, ""


@functools.lru_cache(maxsize=1)
def qemu_available() -> tuple[bool, str]:
    """Whether ``qemu-system-arm`` with the ``mps2-an386`` board is installed, and why not."""
    if shutil.which("qemu-system-arm") is None:
        return False, "qemu-system-arm not found (Debian: apt-get install qemu-system-arm)"
    proc = subprocess.run(["qemu-system-arm", "-M", "help"], capture_output=True, text=True,
                          check=False)
    if "mps2-an386" not in proc.stdout:
        return False, "this qemu-system-arm has no mps2-an386 board"
    return True, ""


def _make(pkg: Path, target: str, timeout: float = 300) -> str:
    proc = subprocess.run(["make", "-s", "-C", str(pkg), target], capture_output=True,
                          text=True, check=False, timeout=timeout)
    if proc.returncode != 0:
        tail = " | ".join(proc.stderr.strip().splitlines()[-6:])
        raise CompilationError(f"make {target} failed (exit {proc.returncode}): {tail}")
    return proc.stdout + proc.stderr


#: Functions of the step's call tree in the generated C (CasADi's helpers are prefixed).
_STEP_TREE = ("srwnn_step", "srwnn_casadi_step", "srwnn_controller_f0", "srwnn_within",
              "srwnn_all_finite", "srwnn_copy", "srwnn_controller_fmin",
              "srwnn_controller_fmax", "srwnn_controller_fabs", "srwnn_controller_sq")


def measure_target(pkg: str | Path) -> dict[str, object]:
    """Build the package's ``cortex-m4`` object and read its size and stack figures.

    Returns
    -------
    dict
        ``step``: ``.text``/``.data``/``.bss`` bytes of the step's functions (sections of
        ``-ffunction-sections``; libm's ``expf`` not included) and its worst-case stack
        (the frames of the call chain srwnn_step -> srwnn_casadi_step -> f0 plus the
        largest leaf helper, from ``-fstack-usage``; libm's frame not included);
        ``object``: the same for the whole controller object (step, sample, rollouts);
        ``frames``: every function's frame; ``flags``.

    Raises
    ------
    CompilationError
        The toolchain is missing or the build fails (warnings are not errors here: the
        warning contract is tested separately with -Werror).
    """
    ok, why = arm_toolchain()
    if not ok:
        raise CompilationError(why)
    pkg = Path(pkg)
    out = _make(pkg, "size")
    sections: dict[str, int] = {}
    for line in out.splitlines():
        m = re.match(r"^(\.\S+)\s+(\d+)\s+\d+\s*$", line)
        if m:
            sections[m.group(1)] = int(m.group(2))
    frames: dict[str, int] = {}
    su = pkg / "srwnn_controller_cm4.su"
    for line in su.read_text().splitlines():
        where, size, _ = line.split("\t")
        # gcc's clones (f0.constprop.0, .isra) keep their base name's role.
        name = where.rsplit(":", 1)[-1].split(".")[0]
        frames[name] = max(frames.get(name, 0), int(size))

    def total(kind: str, names: tuple[str, ...] | None) -> int:
        return sum(v for k, v in sections.items()
                   if (k == kind or k.startswith(kind + ".")) and (
                       names is None or k.split(".", 2)[-1].split(".")[0] in names))

    helpers = [frames.get(n, 0) for n in _STEP_TREE[3:]]
    chain = sum(frames.get(n, 0) for n in _STEP_TREE[:3]) + max(helpers, default=0)
    return {
        "step": {"text": total(".text", _STEP_TREE) + total(".rodata", _STEP_TREE),
                 "data": total(".data", _STEP_TREE), "bss": total(".bss", _STEP_TREE),
                 "stack": chain},
        "object": {"text": total(".text", None) + total(".rodata", None),
                   "data": total(".data", None), "bss": total(".bss", None),
                   "stack_max_frame": max(frames.values(), default=0)},
        "frames": frames, "flags": " ".join(ARM_FLAGS) + " -ffp-contract=off",
        "toolchain": subprocess.run(["arm-none-eabi-gcc", "--version"], capture_output=True,
                                    text=True, check=False).stdout.splitlines()[0],
    }


def run_qemu(pkg: str | Path, timeout: float = 60) -> str:
    """Build ``target_main.elf`` and run it under QEMU (MPS2 AN386, Cortex-M4); its output.

    Raises
    ------
    CompilationError
        Toolchain or QEMU missing, the build fails, or the program fails or times out.
    """
    for ok, why in (arm_toolchain(), qemu_available()):
        if not ok:
            raise CompilationError(why)
    pkg = Path(pkg)
    _make(pkg, "target_main.elf")
    cmd = ["qemu-system-arm", *QEMU_FLAGS, "-kernel", str(pkg / "target_main.elf")]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        raise CompilationError(f"qemu run exceeded {timeout} s") from None
    if proc.returncode != 0:
        raise CompilationError(f"target_main under qemu exited {proc.returncode}: "
                               f"{(proc.stdout + proc.stderr)[-400:]}")
    return proc.stdout


def run_host(pkg: str | Path) -> str:
    """Build and run ``target_main`` on the host (the output QEMU's must equal)."""
    pkg = Path(pkg)
    _make(pkg, "target_main_host")
    proc = subprocess.run([str(pkg / "target_main_host")], capture_output=True, text=True,
                          check=False, timeout=60)
    if proc.returncode != 0:
        raise CompilationError(f"target_main_host exited {proc.returncode}: {proc.stdout[-400:]}")
    return proc.stdout
