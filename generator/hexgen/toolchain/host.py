"""Host build: runs c_runtime/Makefile (GNU make + the host C compiler) on a generated folder."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from contextlib import contextmanager
from importlib import resources
from pathlib import Path

# characters GNU make cannot take in a path (it splits words on blanks, and ':', '#', '$', '%', '=' mean things)
_MAKE_UNSAFE = re.compile(r"[\s:#$%=;*?\[\]\\'\"]")


class BuildError(RuntimeError):
    pass


def runtime_dir() -> Path:
    """The c_runtime folder (package data when installed, the repository's folder in a checkout)."""
    try:
        return Path(str(resources.files("hexgen.c_runtime")))
    except ModuleNotFoundError:
        return Path(__file__).resolve().parents[3] / "c_runtime"


def build_host(gen_dir: str | Path, out_dir: str | Path, cc: str | None = None, opt: str = "-O2",
               extra_cflags: str = "", extra_ldflags: str = "") -> Path:
    """Compile ``gen_dir`` into ``out_dir``/libhexgen.{a,so}; returns the shared library path."""
    gen, out = Path(gen_dir).resolve(), Path(out_dir).resolve()
    if not (gen / "sources.mk").exists():
        raise BuildError(f"{gen} is not a generated folder (no sources.mk); run `hexgen generate` first")
    make = shutil.which("make")
    if make is None:
        raise BuildError("GNU make is not installed; install it (e.g. apt-get install make)")
    out.mkdir(parents=True, exist_ok=True)
    with make_safe_paths(runtime_dir(), gen, out) as (rt, gen_m, out_m):
        cmd = [make, "-s", "-C", str(rt), f"GEN={gen_m}", f"OUT={out_m}", f"OPT={opt}",
               f"CFLAGS_EXTRA={extra_cflags}", f"LDFLAGS_EXTRA={extra_ldflags}"]
        env = dict(os.environ)
        if cc:
            cmd.append(f"CC={cc}")
        proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if proc.returncode != 0:
        raise BuildError(f"build failed ({' '.join(cmd)}):\n{proc.stdout}{proc.stderr}")
    return out / "libhexgen.so"


def make_unsafe(path: Path) -> bool:
    """True if GNU make (or a linker flag built from it) would split or interpret this path."""
    return bool(_MAKE_UNSAFE.search(str(path)))


@contextmanager
def make_safe_paths(*paths: Path):
    """The paths as make can take them: unchanged when they can be, else through symlinks in a
    temporary folder whose own path is plain (a project in "My Robots/" builds like any other)."""
    if not any(make_unsafe(p) for p in paths):
        yield paths
        return
    base = tempfile.gettempdir()
    folder = Path(tempfile.mkdtemp(prefix="hexgen-make-", dir="/tmp" if make_unsafe(Path(base)) else None))
    try:
        links = []
        for i, p in enumerate(paths):
            link = folder / f"p{i}"
            link.symlink_to(p, target_is_directory=True)
            links.append(link)
        yield tuple(links)
    finally:
        shutil.rmtree(folder, ignore_errors=True)
