"""Static figures of a cross build: flash and RAM per public entry point, worst-case stack from the
call graph, no heap, no double-precision soft-float helpers.

- Flash / RAM: one image per entry point (c_runtime/firmware/fw_footprint.c, --gc-sections) minus an
  image without it, and one with all of them ("all": the whole library); flash = .text + .rodata + .data (its initial values live in flash), RAM = .data +
  .bss (the static workspaces of the force distribution, the control step and the MPC count here).
- Stack: GCC's -fstack-usage + -fcallgraph-info call graph of the generated code and the runtime,
  longest path from each entry point. The kernels are called through a table of function pointers
  (one per leg model); an indirect call is charged the deepest kernel. Library functions (libm,
  libgcc) are outside the graph: their share shows in the measured figure (stack painting in QEMU).
- Heap: no malloc, calloc, realloc, free, _sbrk or sbrk symbol in the linked control-step image.
- Soft float: no call to a double-precision helper (__aeabi_d*, __*df3, __extendsfdf2, __truncdfsf2)
  in the disassembly of a float image.
"""

from __future__ import annotations

import re
from pathlib import Path

from . import BuildError
from .cross import Target, _run, build_image

ENTRY_POINTS = ("fk", "jacobian", "jdot_qd", "mass_matrix", "kinetic_energy", "bias", "inverse_dynamics",
                "forward_dynamics", "ik", "leg_kinematics", "leg_model", "robot_inverse_dynamics", "fdp", "control_step",
                "mpc", "mpc_legs")
PUBLIC_SYMBOL = {"fk": "hx_leg_fk", "jacobian": "hx_leg_jacobian", "jdot_qd": "hx_leg_jdot_qd",
                 "mass_matrix": "hx_leg_mass_matrix", "kinetic_energy": "hx_leg_kinetic_energy", "bias": "hx_leg_bias",
                 "inverse_dynamics": "hx_leg_inverse_dynamics", "forward_dynamics": "hx_leg_forward_dynamics",
                 "ik": "hx_leg_ik", "leg_kinematics": "hx_leg_kinematics", "leg_model": "hx_leg_model", "robot_inverse_dynamics": "hx_robot_inverse_dynamics",
                 "fdp": "hx_fdp_solve", "control_step": "hx_control_step",
                 "mpc": ("hx_mpc_reference", "hx_mpc_setup", "hx_mpc_solve"), "mpc_legs": "hx_mpc_legs_step"}
HEAP_SYMBOLS = {"malloc", "calloc", "realloc", "free", "_sbrk", "sbrk", "_malloc_r", "_free_r"}
SOFT_DOUBLE = re.compile(r"<(__aeabi_d\w*|__aeabi_f2d|__aeabi_l2d|__aeabi_ul2d|__aeabi_i2d|__aeabi_ui2d|"
                         r"__\w*df[23]\w*|__extendsfdf2|__truncdfsf2)>")


def _sizes(target: Target, image: Path) -> dict:
    out = _run([f"{target.prefix}size", "-A", str(image)])
    sections = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[1].isdigit():
            sections[parts[0]] = int(parts[1])
    text = sections.get(".text", 0) + sections.get(".ARM.exidx", 0)
    data, bss = sections.get(".data", 0), sections.get(".bss", 0)
    return {"flash": text + data, "ram": data + bss, "text": text, "data": data, "bss": bss}


def footprint_image(target: Target, generated: Path, lib: Path, out: Path, entry: str | None) -> Path:
    name = entry or "none"
    return build_image(target, generated, None, out, main="fw_footprint.c", lib=lib,
                       defines=(f"FW_ENTRY_{name.upper()}",), name=f"footprint_{name}")


def footprints(target: Target, generated: Path, lib: Path, out: Path) -> dict:
    """Per entry point: flash and RAM of its closure (image minus the baseline), plus the images."""
    out.mkdir(parents=True, exist_ok=True)
    base = _sizes(target, footprint_image(target, generated, lib, out, None))
    result = {"baseline": base}
    for entry in ENTRY_POINTS + ("all",):
        s = _sizes(target, footprint_image(target, generated, lib, out, entry))
        result[entry] = {k: s[k] - base[k] for k in s}
    return result


def heap_symbols(target: Target, image: Path) -> list[str]:
    out = _run([f"{target.prefix}nm", str(image)])
    names = {line.split()[-1] for line in out.splitlines() if line.strip()}
    return sorted(names & HEAP_SYMBOLS)


def soft_double_calls(target: Target, image: Path) -> list[str]:
    out = _run([f"{target.prefix}objdump", "-d", str(image)])
    return sorted({m.group(1) for m in SOFT_DOUBLE.finditer(out)})


# ---- static stack analysis ----

_NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
_EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
_BYTES = re.compile(r"(\d+) bytes \((static|dynamic|bounded)")


def _call_graph(lib_dir: Path):
    stack, edges = {}, {}
    for ci in sorted(Path(lib_dir).glob("*.ci")):
        text = ci.read_text()
        for title, label in _NODE.findall(text):
            m = _BYTES.search(label.replace("\\n", "\n"))
            if m:
                stack[title] = max(stack.get(title, 0), int(m.group(1)))
        for src, dst in _EDGE.findall(text):
            edges.setdefault(src, set()).add(dst)
    return stack, edges


def static_stack(lib_dir: Path) -> dict:
    """Worst-case stack (bytes) from each public entry point over the generated + runtime call graph."""
    stack, edges = _call_graph(lib_dir)
    kernels = [name for name in stack if name.startswith("hxk_")]

    def depth(fn: str, seen: tuple) -> tuple[int, list[str]]:
        if fn in seen:
            raise BuildError(f"recursion through {fn}: no bounded stack")
        callees = set(edges.get(fn, ()))
        if "__indirect_call" in callees:
            callees.discard("__indirect_call")
            callees |= set(kernels)
        outside = sorted(c for c in callees if c not in stack)
        best, path_outside = 0, []
        for c in callees:
            if c in stack:
                d, o = depth(c, seen + (fn,))
                if d > best:
                    best, path_outside = d, o
        return stack.get(fn, 0) + best, sorted(set(path_outside) | set(outside))

    out = {}
    for entry, symbols in PUBLIC_SYMBOL.items():   # an entry called as several functions: the deepest
        for symbol in (symbols,) if isinstance(symbols, str) else symbols:
            if symbol in stack:
                d, outside = depth(symbol, ())
                if d >= out.get(entry, {}).get("bytes", -1):
                    out[entry] = {"bytes": d, "outside_graph": outside}
    return out
