"""docs/firmware.md from a firmware report (hexgen.toolchain.firmware.report): tables a person reads."""

from __future__ import annotations

from .footprint import ENTRY_POINTS

INTRO = """# Firmware targets

Written by `hexgen firmware report {config}` on {date} for robot `{robot}`; the raw figures are in
`{report}`. Re-run it to reproduce every number below.

How each figure is obtained:
- **Errors**: every target runs the same verification vectors (`hexgen.check.vectors`: {count} vectors,
  inputs and expected outputs from the independent references: NumPy Newton-Euler from the MDH rows,
  quadprog on the force-distribution QP, the NumPy control law, quadprog on the NumPy condensing of the
  MPC's horizon QP), embedded as constant tables in a test image (`c_runtime/firmware/fw_vectors.c`). Model errors are relative (max |out - ref| / max |ref|);
  force distribution (N) and control step (N, N*m) are absolute. "vs host" is the same measure against
  the host build of the same precision: 0 means bit-for-bit equal.
- **Runs**: Cortex-M images under `qemu-system-arm` (mps2-an386 = Cortex-M4F, mps2-an500 = Cortex-M7),
  pass/fail and figures through ARM semihosting; the linker script gives 1 MiB of flash and the RAM of a
  real part: 256 KiB on the M4F (a mid-range part), 512 KiB on the M7 (the 480-600 MHz M7 parts have
  1 MiB: STM32H7, i.MX RT1062). The Cortex-M builds bound the MPC's workspace to the vectors' horizon
  (hx_mpc.h's `-DHX_MPC_MAX_STEPS=10 -DHX_MPC_MAX_BLOCKS=` 10 x half the feet); the hosted builds keep
  the default bounds (every foot in stance at every step), which does not change the arithmetic; aarch64 Linux binaries under `qemu-aarch64`;
  `host-sanitize` natively with AddressSanitizer + UndefinedBehaviorSanitizer.
- **Flash / RAM** per entry point: an image that calls only that entry point
  (`c_runtime/firmware/fw_footprint.c`, `--gc-sections`) minus an image that calls none; flash =
  .text + .rodata + .data, RAM = .data + .bss (the static workspaces of the force distribution,
  the control step and the MPC are in .bss). `mpc` = hx_mpc_reference + hx_mpc_setup + hx_mpc_solve,
  `mpc_legs` = hx_mpc_legs_step. Library code (newlib libm, libgcc) is included.
- **Stack**: measured = stack painting in QEMU around one call (includes the runner's small dispatch
  frame); static = GCC `-fstack-usage` + `-fcallgraph-info` over the generated code and the runtime,
  each indirect kernel call charged the deepest kernel, libm leaves not included. The larger counts.
- **Instructions per call**: on the Cortex-M targets counted in QEMU with `-icount shift=0` (one virtual nanosecond per guest
  instruction) through SysTick, calibrated against a loop of 2 000 000 instructions; averaged over 20
  calls of the first vector. Instructions, not cycles: a real Cortex-M4F at 168 MHz takes roughly as
  many cycles plus flash wait states. The MPC's count is one iteration (hx_mpc_setup + hx_mpc_solve) of
  its first vector, cold (`mpc`) and warm-started (`mpc_warm`: the next plan, its state and feet drifted;
  the first call starts from the previous plan's active set, the 19 after it from its own, as a controller
  re-planning a steady gait does). On the host (x86-64): valgrind's callgrind. aarch64: qemu-aarch64
  single-stepping with an execution log (one line per instruction; not for the MPC, whose millions of
  instructions would log ~0.3 GB per call).
- **Heap / soft float**: `nm` of the linked control-step image has no malloc/calloc/realloc/free/sbrk;
  `objdump -d` of the float images shows no call to a double-precision helper (`__aeabi_d*`,
  `__*df3`, `__extendsfdf2`, `__truncdfsf2`).
"""


def _e(x) -> str:
    return "-" if x is None else f"{x:.1e}"


def markdown(result: dict, config: str = "configs/hexapod_paper.toml", report: str = "build/firmware/report.json") -> str:
    """``config`` and ``report``: the description and report.json the figures came from (named in the text)."""
    targets = result["targets"]
    count = next((sum(f["vectors"] for f in t["functions"].values()) for t in targets.values()), 0)
    out = [INTRO.format(date=result["date"], robot=result["robot"], count=count, config=config, report=report)]
    out.append("## Figures (issues 5 and 26)\n\n| figure | measured | limit | met |\n|---|---:|---:|---|")
    for r in result["figures"]:
        v = r["value"]
        shown = f"{v:.2e}" if isinstance(v, float) else f"{v}"
        extra = ""
        if r.get("not_bitwise") is not None:
            extra = (f" (bit-for-bit: {len(r['bitwise'])} of {len(r['bitwise']) + len(r['not_bitwise'])} functions; "
                     f"not: {', '.join(r['not_bitwise']) or 'none'})")
        out.append(f"| {r['figure']}{extra} | {shown} | {r['limit']} | {'yes' if r['met'] else '**no**'} |")
    out.append("\nWhy the Cortex-M7 double build is bit-for-bit equal to the host's almost everywhere: the kernels "
               "evaluate sin/cos with hexgen's own polynomial (the same operations on every target), use no other "
               "libm function, and `-std=c99` keeps GCC from contracting a*b+c into fused multiply-adds, so IEEE "
               "double arithmetic gives the same bits. The IK calls atan2/acos/sqrt from the C library -- newlib "
               "on the M7, glibc on the host -- which may differ in the last bit: hence the 1e-16 difference there.\n")
    names = list(targets)
    out.append("## Errors per function and target\n")
    out.append("| function | " + " | ".join(f"{n} ({targets[n]['precision']}) vs ref / vs host" for n in names) + " |")
    out.append("|---|" + "---|" * len(names))
    funcs = sorted({f for t in targets.values() for f in t["functions"]}, key=lambda f: (f not in ENTRY_POINTS, f))
    for f in funcs:
        cells = []
        for n in names:
            v = targets[n]["functions"].get(f)
            cells.append("-" if v is None else f"{_e(v['max_error'])} / {_e(v['max_host_diff'])}"
                         + ("" if v["passed"] else " **FAIL**"))
        out.append(f"| {f} | " + " | ".join(cells) + " |")
    out.append("\nTolerances: double 1e-9 (model), 1e-6 (N, N*m); float 1e-4 (model), 1e-3 (N, N*m); "
               "float forward dynamics under a foot load (`forward_dynamics_loaded`, tau nearly balancing "
               "J^T f) 1e-3: the cancellation in M^-1 (tau + J^T f - H) costs float about 300x. MPC (one iteration: "
               "`hx_mpc_setup` + `hx_mpc_solve` on a 10-step trot or tripod horizon, every step's forces relative to "
               "the largest, against quadprog on the NumPy condensing): double 1e-8, float 3e-2 (float is good to "
               "about cond(H) eps_float, cond(H) 1e5..1e6 from the force weight; docs/mpc.md).\n")
    for n in names:
        t = targets[n]
        if "footprint" not in t:
            continue
        out.append(f"## {n} ({t['precision']}; `{t['cc']} {t['flags']}`)\n")
        out.append("| entry point | flash (B) | RAM (B) | stack measured (B) | stack static (B) | instructions/call |")
        out.append("|---|---:|---:|---:|---:|---:|")
        for f in ENTRY_POINTS + ("mpc_warm",):   # mpc_warm: the mpc entry points again, warm-started
            fp = t["footprint"].get(f, {})
            st = t["stack_static"].get(f, {})
            out.append(f"| {f} | {fp.get('flash', '-')} | {fp.get('ram', '-')} | {t['stack_measured'].get(f, '-')} | "
                       f"{st.get('bytes', '-')} | {t['instructions_per_call'].get(f, '-')} |")
        whole = t["footprint"].get("all")
        if whole:
            out.append(f"| **all entry points (total)** | **{whole['flash']}** | **{whole['ram']}** | | | |")
        base = t["footprint"]["baseline"]
        out.append(f"\nBaseline image (startup + semihosting only): {base['flash']} B flash, {base['ram']} B RAM, "
                   "already subtracted. Heap symbols in the control-step image: "
                   f"{', '.join(t['heap_symbols']) or 'none'}; in the test image: "
                   f"{', '.join(t['heap_symbols_test_image']) or 'none'}. Double soft-float helpers called: "
                   f"{', '.join(t['soft_double_calls_test_image']) or 'none'}.\n")
    hi = result.get("host_instructions_per_call")
    if hi:
        out.append("## Host (x86-64, gcc -O2, double): instructions per call\n")
        out.append("Counted by valgrind's callgrind (inclusive, averaged over every call the vector runner makes).\n")
        out.append("| entry point | instructions/call |\n|---|---:|")
        out += [f"| {k} | {hi[k]} |" for k in ENTRY_POINTS if k in hi]
        a64 = {n: targets[n]["instructions_per_call"] for n in ("aarch64-double", "aarch64-float")
               if targets.get(n, {}).get("instructions_per_call")}
        if a64:
            out.append("\n## aarch64: instructions per call\n")
            out.append("Counted under `qemu-aarch64 -singlestep -d exec,nochain` (one logged translation block per "
                       "guest instruction): the static `c_runtime/firmware/fw_count.c` calls one entry point 0 and "
                       "10 times; the difference over 10, libm and libc included.\n")
            out.append("| entry point | " + " | ".join(a64) + " |\n|---|" + "---:|" * len(a64))
            out += [f"| {k} | " + " | ".join(str(a64[n].get(k, "-")) for n in a64) + " |" for k in ENTRY_POINTS]
            out.append("")
    fz = result.get("fuzz")
    out.append("## Hardening\n")
    san = targets.get("host-sanitize")
    if san:
        out.append(f"- ASan + UBSan (`-fsanitize=address,undefined -fno-sanitize-recover=all`): the whole vector set "
                   f"{'ran clean' if san['passed'] and not san['sanitizer_report'] else '**reported errors**'}.")
    sv = result.get("sanitized_verify")
    if sv:
        out.append(f"- The whole `hexgen verify` (every row: NumPy, identities, finite differences, QP solvers, MuJoCo) on "
                   f"a libhexgen.so built with ASan + UBSan, loaded into Python with the ASan runtime preloaded "
                   f"(leak detection off: CPython does not free everything at exit): "
                   f"{'clean' if sv['passed'] else '**failed or reported**'} ({sv['summary'].strip()}).")
    if fz:
        out.append(f"- libFuzzer (`c_runtime/firmware/fw_fuzz.c`, every public entry point, arbitrary doubles incl. "
                   f"NaN/Inf/huge/subnormal, leg indices -128..127): {fz['executions']} executions in {fz['seconds']} s, "
                   f"{'**a crash**' if fz['crashed'] else 'no crash, no sanitizer report, no non-finite output with HX_OK'}. "
                   "Longer: `.venv/bin/hexgen firmware fuzz --seconds 3600` (the corpus stays in build/firmware/fuzz/corpus).")
    out.append("")
    return "\n".join(out)
