"""Firmware targets: cross builds of the generated code through c_runtime/Makefile, test images with
embedded verification vectors, and running them in QEMU (or natively, for the sanitizer build).

Targets (name -> precision, compiler, flags, how to run):
    cortex-m4f      float,  arm-none-eabi-gcc -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard, qemu-system-arm mps2-an386,
                    256 KiB RAM (a mid-range part)
    cortex-m7       double, arm-none-eabi-gcc -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard,    qemu-system-arm mps2-an500,
                    512 KiB RAM (the 480-600 MHz M7 parts have 1 MiB: STM32H7's AXI SRAM + DTCM, i.MX RT1062's)
    aarch64-double  double, aarch64-linux-gnu-gcc -static, qemu-aarch64
    aarch64-float   float,  aarch64-linux-gnu-gcc -static, qemu-aarch64
    host-sanitize   double, cc -fsanitize=address,undefined (runs natively)
Every build is warning-free with -std=c99 -pedantic -Wall -Wextra -Werror plus -Wconversion -Wshadow
-Wdouble-promotion (and those on the test harness too).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

from . import BuildError, runtime_dir

STRICT = "-Wconversion -Wshadow -Wdouble-promotion"
TIMEOUT = 300


@dataclass(frozen=True)
class Target:
    name: str
    precision: str
    cc: str
    flags: str
    run: tuple[str, ...]          # command prefix; the image path is appended (with -kernel for QEMU system)
    bare_metal: bool
    link: str = ""
    tools: tuple[str, ...] = field(default=())   # what must be on PATH (tools/system_deps.py installs it)
    ram_kib: int = 0                             # bare metal: the RAM the linker script gives (cortex_m.ld)
    defines: tuple[str, ...] = ()                # -D flags of the library and every image (e.g. the MPC's bounds)

    @property
    def prefix(self) -> str:
        return self.cc[: -len("gcc")] if self.cc.endswith("gcc") else ""


_M_LINK = "-nostartfiles --specs=nosys.specs -Wl,--gc-sections"
TARGETS = {
    "cortex-m4f": Target("cortex-m4f", "float", "arm-none-eabi-gcc",
                         "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard",
                         ("qemu-system-arm", "-machine", "mps2-an386", "-cpu", "cortex-m4", "-nographic", "-monitor", "none",
                          "-serial", "none", "-semihosting-config", "enable=on,target=native", "-icount", "shift=0", "-kernel"),
                         True, _M_LINK, ("arm-none-eabi-gcc", "qemu-system-arm"), 256),
    "cortex-m7": Target("cortex-m7", "double", "arm-none-eabi-gcc",
                        "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard",
                        ("qemu-system-arm", "-machine", "mps2-an500", "-cpu", "cortex-m7", "-nographic", "-monitor", "none",
                         "-serial", "none", "-semihosting-config", "enable=on,target=native", "-icount", "shift=0", "-kernel"),
                        True, _M_LINK, ("arm-none-eabi-gcc", "qemu-system-arm"), 512),
    "aarch64-double": Target("aarch64-double", "double", "aarch64-linux-gnu-gcc", "", ("qemu-aarch64",), False, "-static",
                             ("aarch64-linux-gnu-gcc", "qemu-aarch64")),
    "aarch64-float": Target("aarch64-float", "float", "aarch64-linux-gnu-gcc", "", ("qemu-aarch64",), False, "-static",
                            ("aarch64-linux-gnu-gcc", "qemu-aarch64")),
    "host-sanitize": Target("host-sanitize", "double", "cc", "-fsanitize=address,undefined -fno-sanitize-recover=all -g",
                            (), False, "-fsanitize=address,undefined", ("cc",)),
}

FIRMWARE_DIR = "firmware"   # inside c_runtime/


def missing_tools(target: Target) -> list[str]:
    return [t for t in target.tools if shutil.which(t) is None]


def _run(cmd, cwd=None, env=None) -> str:
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=TIMEOUT)
    if proc.returncode != 0:
        raise BuildError(f"command failed ({proc.returncode}): {' '.join(map(str, cmd))}\n{proc.stdout}{proc.stderr}")
    return proc.stdout


def build_library(target: Target, generated: Path, out: Path, opt: str = "-O2") -> Path:
    """libhexgen.a for the target from c_runtime/Makefile (with GCC: -fstack-usage and call-graph info)."""
    analysis = " -fstack-usage -fcallgraph-info=su" if target.cc.endswith("gcc") else ""
    extra = " ".join([target.flags, STRICT, "-ffunction-sections -fdata-sections", *(f"-D{d}" for d in target.defines)])
    extra += analysis
    _run(["make", "-s", "-C", str(runtime_dir()), "static", f"GEN={Path(generated).resolve()}", f"OUT={Path(out).resolve()}",
          f"CC={target.cc}", f"AR={target.prefix}ar" if target.prefix else "AR=ar", "PIC=", f"OPT={opt}",
          f"CFLAGS_EXTRA={extra}"])
    return Path(out) / "libhexgen.a"


def build_image(target: Target, generated: Path, vectors_header: Path | None, out: Path, main: str = "fw_vectors.c",
                opt: str = "-O2", lib: Path | None = None, defines: tuple[str, ...] = (), name: str | None = None) -> Path:
    """Link a program: `main` (c_runtime/firmware) + the target's fw_io (+ startup on bare metal) + libhexgen.a.

    lib: an already built libhexgen.a for this target (default: build one in out/lib); defines: extra -D
    flags; name: the image's file name without extension (default: main's stem)."""
    lib = lib or build_library(target, generated, out / "lib", opt)
    Path(out).mkdir(parents=True, exist_ok=True)
    fw = runtime_dir() / FIRMWARE_DIR
    io = "fw_io_semihost.c" if target.bare_metal else "fw_io_hosted.c"
    sources = [fw / main, fw / io] + ([fw / "startup_cortex_m.c"] if target.bare_metal else [])
    includes = [f"-I{generated}", f"-I{runtime_dir()}", f"-I{fw}"] + ([f"-I{vectors_header.parent}"] if vectors_header else [])
    image = out / ((name or Path(main).stem) + (".elf" if target.bare_metal else ""))
    link = target.link + (f" -Wl,--defsym=__hx_ram_kib={target.ram_kib or 256} -T{fw / 'cortex_m.ld'} -Wl,-Map={image}.map"
                          if target.bare_metal else "")
    cmd = [target.cc, "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", *STRICT.split(), opt, *target.flags.split(),
           "-ffunction-sections", "-fdata-sections", *(f"-D{d}" for d in (*target.defines, *defines)), *includes, *map(str, sources),
           str(lib), *link.split(), "-lm", "-o", str(image)]
    _run(cmd)
    return image


def qemu_user_instructions(target: Target, exe: Path, function_id: int, repeats: int, log: Path) -> int:
    """Guest instructions of `exe FUNCTION_ID REPEATS` under qemu user mode: with -singlestep every
    translation block is one instruction and -d exec logs one "Trace" line per block executed."""
    subprocess.run([*target.run, "-singlestep", "-d", "exec,nochain", "-D", str(log), str(exe), str(function_id),
                    str(repeats)], capture_output=True, timeout=TIMEOUT, check=True)
    with open(log, "rb") as fh:
        count = sum(1 for line in fh if line.startswith(b"Trace"))
    log.unlink()
    return count


def run_image(target: Target, image: Path) -> str:
    env = dict(os.environ)
    if target.name == "host-sanitize":
        env["ASAN_OPTIONS"] = "detect_leaks=1:abort_on_error=0"
        env["UBSAN_OPTIONS"] = "print_stacktrace=1:halt_on_error=1"
    cmd = [*target.run, str(image)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT, env=env)
    text = proc.stdout + proc.stderr
    if "RESULT" not in text:
        raise BuildError(f"{target.name}: the image did not finish ({proc.returncode}):\n{text[-3000:]}")
    return text


@dataclass
class RunReport:
    target: str
    passed: bool
    functions: dict          # name -> {vectors, max_error, tolerance, max_host_diff, passed}
    stack: dict              # name -> bytes (bare metal)
    instructions: dict       # name -> instructions per call (bare metal, QEMU icount)
    calibration: float | None
    sanitizer_report: bool
    text: str


def parse_run(target: str, text: str) -> RunReport:
    funcs, stack, ticks = {}, {}, {}
    cal = None
    for line in text.splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "VEC" and len(parts) == 7:
            funcs[parts[1]] = {"vectors": int(parts[2]), "max_error": float(parts[3]), "tolerance": float(parts[4]),
                               "max_host_diff": float(parts[5]), "passed": parts[6] == "PASS"}
        elif parts[0] == "STACK":
            stack[parts[1]] = int(parts[2])
        elif parts[0] == "TICKS":
            ticks[parts[1]] = (int(parts[2]), int(parts[3]))
        elif parts[0] == "CAL":
            cal = int(parts[2]) / max(int(parts[1]), 1)   # instructions per tick
    insns = {k: round(t * cal / n) for k, (t, n) in ticks.items()} if cal else {}
    sanitizer = bool(re.search(r"(AddressSanitizer|runtime error:|LeakSanitizer)", text))
    passed = "RESULT PASS" in text and all(f["passed"] for f in funcs.values()) and not sanitizer
    return RunReport(target, passed, funcs, stack, insns, cal, sanitizer, text)
