"""Instructions per call of the public entry points on the host (x86-64), counted by valgrind's
callgrind on the hosted vector runner: repeatable instruction counts, not time."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from .footprint import PUBLIC_SYMBOL


def instructions_per_call(exe: Path, folder: Path) -> dict:
    """{entry point: instructions per call (inclusive)} from one callgrind run of `exe`; {} without valgrind."""
    if shutil.which("valgrind") is None:
        return {}
    out = Path(folder) / "callgrind.out"
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", "--compress-strings=no",
                    "--compress-pos=no", str(exe)], capture_output=True, text=True, timeout=600, check=True)
    calls, cost = {}, {}
    callee, pending = None, False
    for line in out.read_text().splitlines():
        if line.startswith("cfn="):
            callee = line[4:].strip()
        elif line.startswith("calls="):
            calls[callee] = calls.get(callee, 0) + int(line.split("=")[1].split()[0])
            pending = True
        elif pending and line and line[0].isdigit():
            parts = line.split()
            cost[callee] = cost.get(callee, 0) + int(parts[1])
            pending = False
    out = {}
    for name, symbols in PUBLIC_SYMBOL.items():   # an entry called as several functions (the MPC): their sum
        called = [s for s in ((symbols,) if isinstance(symbols, str) else symbols) if calls.get(s)]
        if called:
            out[name] = sum(round(cost[s] / calls[s]) for s in called)
    return out
