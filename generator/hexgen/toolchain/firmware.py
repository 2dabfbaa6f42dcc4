"""`hexgen firmware test|report|fuzz`: the generated code on firmware targets.

test:   generate the robot in float and double, build the host libraries, write the verification
        vectors (hexgen.check.vectors), cross-build a test image per target and run it (QEMU for the
        Cortex-M and aarch64 targets, natively under ASan + UBSan for host-sanitize); fails if any
        function misses its tolerance or a sanitizer reports.
report: test + the static figures (hexgen.toolchain.footprint) -> report.json and a Markdown report.
fuzz:   the libFuzzer harness (c_runtime/firmware/fw_fuzz.c, clang, ASan + UBSan) for a bounded time.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import re
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path
from typing import Callable

from ..check.vectors import MPC_STEPS, build_vectors, mpc_blocks, vectors_header
from ..description.model import Robot
from ..emit.generate import generate
from ..emit.writer import write_tree
from . import BuildError, build_host, runtime_dir
from .cross import (STRICT, TARGETS, Target, build_image, build_library, missing_tools, parse_run,
                    qemu_user_instructions, run_image)
from .callgrind import instructions_per_call
from .model import build_model
from .footprint import footprints, heap_symbols, soft_double_calls, static_stack

# issue 5's figures for the Cortex-M4F (float) control step
FLASH_LIMIT = 48 * 1024
STACK_LIMIT = 4 * 1024
FLOAT_MODEL_LIMIT = 1e-4
FLOAT_FDP_LIMIT = 1e-3
# issue 26's: one MPC iteration on the Cortex-M7 (about 3 ms at 600 MHz: a 100 Hz MPC with headroom)
MPC_INSTRUCTION_LIMIT = 1_800_000


def prepare(robot: Robot, folder: Path, say: Callable[[str], None]) -> dict:
    """Per precision: generated folder and the vectors header."""
    out = {}
    for precision in ("float", "double"):
        base = folder / precision
        gen, lib = build_model(robot, base, precision)
        say(f"{precision}: writing verification vectors from the independent references")
        vectors = build_vectors(robot, lib)
        (base / "vectors").mkdir(parents=True, exist_ok=True)
        header = base / "vectors" / "hx_vectors.h"
        header.write_text(vectors_header(vectors, robot, precision))
        out[precision] = {"generated": gen, "vectors": header, "count": len(vectors)}
    return out


def robot_target(name: str, robot: Robot) -> Target:
    """The target as built for this robot: on bare metal the MPC workspace is bounded to the vectors' horizon
    (hx_mpc.h's HX_MPC_MAX_STEPS / HX_MPC_MAX_BLOCKS: 10 steps, half the feet in stance), which is what makes
    it fit the part's RAM; the hosted builds keep the default bounds."""
    target = TARGETS[name]
    if target.bare_metal:
        target = replace(target, defines=(f"HX_MPC_MAX_STEPS={MPC_STEPS}", f"HX_MPC_MAX_BLOCKS={mpc_blocks(robot)}"))
    return target


def run_targets(robot: Robot, folder: Path, targets, say) -> tuple[dict, dict]:
    folder = Path(folder).resolve()
    prepared = prepare(robot, folder, say)
    reports = {}
    for name in targets:
        target = robot_target(name, robot)
        missing = missing_tools(target)
        if missing:
            raise BuildError(f"{name}: missing {', '.join(missing)}; install the firmware toolchains with "
                             "`make firmware-test` or `python3 tools/system_deps.py firmware` (Debian)")
        p = prepared[target.precision]
        say(f"{name}: cross-building and running {p['count']} vectors")
        image = build_image(target, p["generated"], p["vectors"], folder / name)
        reports[name] = parse_run(name, run_image(target, image))
        say(f"{name}: {'PASS' if reports[name].passed else 'FAIL'}")
    return prepared, reports


SANITIZE = "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g"


def sanitized_verify(robot: Robot, folder: Path, say) -> dict:
    """The whole `hexgen verify` (every row, MuJoCo and the QP solvers included) on a libhexgen.so built
    with AddressSanitizer + UndefinedBehaviorSanitizer, loaded into Python with the ASan runtime preloaded.
    Leak detection is off: CPython itself does not free everything at exit."""
    folder = Path(folder).resolve()
    gen = folder / "double" / "generated"
    if not (gen / "hexgen.json").exists():
        write_tree(generate(robot).files, gen)
    so = build_host(gen, folder / "sanitize-verify", opt="-O1", extra_cflags=SANITIZE, extra_ldflags=SANITIZE)
    preload = [subprocess.run(["cc", f"-print-file-name={name}"], capture_output=True, text=True).stdout.strip()
               for name in ("libasan.so", "libubsan.so")]
    env = dict(os.environ, LD_PRELOAD=" ".join(preload), ASAN_OPTIONS="detect_leaks=0:abort_on_error=0",
               UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    say("hexgen verify on an ASan + UBSan build of the library")
    proc = subprocess.run([sys.executable, "-m", "hexgen.cli", "verify", robot.source, "--generated", str(gen),
                           "--library", str(so), "-q"], capture_output=True, text=True, env=env, timeout=1200)
    text = proc.stdout + proc.stderr
    report = bool(re.search(r"(AddressSanitizer|runtime error:)", text))
    summary = next((line for line in text.splitlines() if " passed, " in line), "")
    return {"passed": proc.returncode == 0 and not report, "sanitizer_report": report, "summary": summary,
            "log_tail": text[-3000:] if (proc.returncode or report) else ""}


def fuzz(robot: Robot, folder: Path, seconds: int, say, runs: int | None = None) -> dict:
    """Build the libFuzzer harness against the double build and run it for `seconds` (or `runs`)."""
    if shutil.which("clang") is None:
        raise BuildError("fuzzing needs clang with libFuzzer (Debian: clang)")
    folder = Path(folder).resolve()
    gen = folder / "double" / "generated"
    if not (gen / "hexgen.json").exists():
        write_tree(generate(robot).files, gen)
    san = "-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -g"
    lib = build_library(Target("fuzz", "double", "clang", san, (), False), gen, folder / "fuzz" / "lib", opt="-O1")
    exe = folder / "fuzz" / "fw_fuzz"
    fw = runtime_dir() / "firmware"
    subprocess.run(["clang", "-std=c99", "-Wall", "-Wextra", "-Werror", *STRICT.split(), "-O1", "-g",
                    "-fsanitize=fuzzer,address,undefined", "-fno-sanitize-recover=all", f"-I{gen}", f"-I{runtime_dir()}",
                    str(fw / "fw_fuzz.c"), str(lib), "-lm", "-o", str(exe)], check=True, capture_output=True, text=True)
    # inputs that once failed (c_runtime/firmware/fuzz_regressions) run first, every time
    regressions = sorted((fw / "fuzz_regressions").glob("*.bin"))
    if regressions:
        proc = subprocess.run([str(exe), *map(str, regressions)], capture_output=True, text=True, timeout=120,
                              cwd=folder / "fuzz")
        if proc.returncode != 0:
            return {"seconds": 0, "executions": len(regressions), "crashed": True, "regressions": len(regressions),
                    "log_tail": (proc.stdout + proc.stderr)[-2000:]}
    corpus = folder / "fuzz" / "corpus"
    corpus.mkdir(parents=True, exist_ok=True)
    args = [str(exe), str(corpus), f"-max_total_time={seconds}", "-max_len=2100", "-print_final_stats=1"]
    if runs:
        args.append(f"-runs={runs}")
    say(f"fuzzing every public entry point for {seconds} s")
    proc = subprocess.run(args, capture_output=True, text=True, timeout=seconds + 120, cwd=folder / "fuzz")
    text = proc.stdout + proc.stderr
    execs = [int(line.split()[-1]) for line in text.splitlines() if line.startswith("stat::number_of_executed_units")]
    return {"seconds": seconds, "executions": execs[-1] if execs else None, "crashed": proc.returncode != 0,
            "regressions": len(regressions),
            "log_tail": text[-2000:] if proc.returncode else ""}


def report(robot: Robot, folder: Path, say, fuzz_seconds: int = 20) -> dict:
    folder = Path(folder).resolve()
    targets = [name for name in TARGETS if not missing_tools(TARGETS[name])]
    prepared, reports = run_targets(robot, folder, targets, say)
    result = {"robot": robot.name, "date": _dt.date.today().isoformat(), "targets": {}}
    for name, rep in reports.items():
        target = robot_target(name, robot)
        entry = {"precision": target.precision, "cc": target.cc, "flags": target.flags, "passed": rep.passed,
                 "functions": rep.functions, "stack_measured": rep.stack, "instructions_per_call": rep.instructions,
                 "instructions_per_tick": rep.calibration, "sanitizer_report": rep.sanitizer_report,
                 "defines": list(target.defines), "ram_kib": target.ram_kib}
        if target.bare_metal:
            say(f"{name}: footprints, stack graph, heap and soft-float checks")
            gen = prepared[target.precision]["generated"]
            lib_dir = folder / name / "lib"
            sizes = footprints(target, gen, lib_dir / "libhexgen.a", folder / name / "footprint")
            control_image = folder / name / "footprint" / "footprint_control_step.elf"
            entry["footprint"] = sizes
            entry["stack_static"] = static_stack(lib_dir)
            entry["heap_symbols"] = heap_symbols(target, control_image)
            entry["heap_symbols_test_image"] = heap_symbols(target, folder / name / "fw_vectors.elf")
            entry["soft_double_calls"] = soft_double_calls(target, control_image)
            entry["soft_double_calls_test_image"] = soft_double_calls(target, folder / name / "fw_vectors.elf")
        result["targets"][name] = entry
    result["sanitized_verify"] = sanitized_verify(robot, folder, say)
    for name in ("aarch64-double", "aarch64-float"):
        if name in reports:
            say(f"{name}: instructions per call (qemu-aarch64 -singlestep, exec log)")
            result["targets"][name]["instructions_per_call"] = aarch64_instructions(
                TARGETS[name], prepared[TARGETS[name].precision], folder / name)
    say("host: instructions per call (valgrind callgrind on the hosted vector runner)")
    host = Target("host", "double", "cc", "", (), False)
    p = prepared["double"]
    exe = build_image(host, p["generated"], p["vectors"], folder / "host")
    result["host_instructions_per_call"] = instructions_per_call(exe, folder / "host")
    if shutil.which("clang"):
        result["fuzz"] = fuzz(robot, folder, fuzz_seconds, say)
    result["figures"] = figures(result)
    (folder / "report.json").write_text(json.dumps(result, indent=2) + "\n")
    return result


def aarch64_instructions(target: Target, prepared: dict, folder: Path, repeats: int = 10) -> dict:
    """Instructions per call of every entry point on aarch64: (count(N calls) - count(0 calls)) / N."""
    from ..check.vectors import FUNCTIONS
    exe = build_image(target, prepared["generated"], prepared["vectors"], folder / "count", main="fw_count.c",
                      lib=folder / "lib" / "libhexgen.a")   # the library the target's test image was built with
    out = {}
    for fid, name in enumerate(FUNCTIONS):
        if name == "mpc":   # millions of instructions: a one-line-per-instruction log of ~0.3 GB per call; the
            continue        # Cortex-M targets count it (QEMU icount)
        base = qemu_user_instructions(target, exe, fid, 0, folder / "count" / "trace.log")
        many = qemu_user_instructions(target, exe, fid, repeats, folder / "count" / "trace.log")
        out[name] = round((many - base) / repeats)
    return out


def figures(result: dict) -> list[dict]:
    """Issue 5's figures: measured value, limit, met or not."""
    rows = []
    m4 = result["targets"].get("cortex-m4f")
    if m4:
        fp = m4["footprint"]["control_step"]
        stack = max(m4["stack_measured"].get("control_step", 0), m4["stack_static"].get("control_step", {}).get("bytes", 0))
        model = max(v["max_error"] for k, v in m4["functions"].items()
                    if k not in ("fdp", "control_step", "forward_dynamics_loaded") and not k.startswith("mpc"))
        rows += [
            {"figure": "Cortex-M4F control step flash (bytes)", "value": fp["flash"], "limit": FLASH_LIMIT},
            {"figure": "Cortex-M4F control step stack (bytes, max of measured and static)", "value": stack,
             "limit": STACK_LIMIT},
            {"figure": "Cortex-M4F float kinematics/dynamics relative error", "value": model, "limit": FLOAT_MODEL_LIMIT},
            {"figure": "Cortex-M4F float force distribution error (N)", "value": m4["functions"]["fdp"]["max_error"],
             "limit": FLOAT_FDP_LIMIT},
            {"figure": "Cortex-M4F no heap symbols linked", "value": len(m4["heap_symbols"]), "limit": 0},
            {"figure": "Cortex-M4F double soft-float helpers called", "value": len(m4["soft_double_calls_test_image"]),
             "limit": 0},
        ]
    for name, label in (("cortex-m4f", "Cortex-M4F"), ("cortex-m7", "Cortex-M7")):
        t = result["targets"].get(name)
        if t and "mpc" in t["footprint"]:
            ram = t["ram_kib"] * 1024
            rows.append({"figure": f"{label} all entry points' RAM, MPC workspace included (bytes; the part's "
                                   f"{t['ram_kib']} KiB less the largest stack)",
                         "value": t["footprint"]["all"]["ram"], "limit": ram - max(t["stack_measured"].values(), default=0)})
    m7 = result["targets"].get("cortex-m7")
    for fn, how in (("mpc", "cold"), ("mpc_warm", "warm-started")):   # speed targets: reported, met or not,
        if m7 and fn in m7["instructions_per_call"]:                      # not properties the tests assert
            rows.append({"figure": f"Cortex-M7 one {how} MPC iteration (hx_mpc_setup + hx_mpc_solve, 10-step "
                                   "horizon), instructions",
                         "value": m7["instructions_per_call"][fn], "limit": MPC_INSTRUCTION_LIMIT, "target": True})
    if m7:
        diff = {k: v["max_host_diff"] for k, v in m7["functions"].items()}
        rows.append({"figure": "Cortex-M7 double: largest difference from the host double build (relative)",
                     "value": max(diff.values()), "limit": 1e-12,
                     "bitwise": sorted(k for k, d in diff.items() if d == 0),
                     "not_bitwise": sorted(k for k, d in diff.items() if d != 0)})
    for r in rows:
        r["met"] = r["value"] <= r["limit"]
    return rows
