#!/usr/bin/env python3
"""The one place that knows which system packages hexgen's make targets need, and installs the missing ones.

    python3 tools/system_deps.py GROUP...            # install what GROUP needs and is missing (Debian/Ubuntu)
    python3 tools/system_deps.py --check GROUP...    # only report; exit 1 if anything is missing
    (--root DIR looks for files under DIR instead of /: the tests' bare machine)

Groups: `demo` (generate, build, verify, walk), `simulate` (+ the rendered walk), `bench` (+ C++), `test` (the whole suite, firmware tests included),
`firmware` (make firmware-test/report/fuzz). `make demo`, `make test` and `make firmware-*` call this
before anything else, and `.ci/run` only calls those make targets, so CI proves that the README's
commands provision a bare machine by themselves.

Installing: as root with apt-get (one `apt-get update`, non-interactive, quiet); not root but with
sudo, through sudo; otherwise it stops with exit 1 and the exact command to run. On a system without
apt-get it says what is missing and exits 0: the tests that need a missing tool skip, each naming the
package (tests/system_tools.py reads the same table).

Python packages come from pip, not from here: Eigen's headers, for instance, are the package index's
`cmeel-eigen` (a test extra), so libeigen3-dev is not needed. Standard library only: this runs before
the virtual environment exists.
"""

from __future__ import annotations

import glob
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass


@dataclass(frozen=True)
class Need:
    """One system requirement: present when `command` is on PATH, or when a file matches `files`."""
    what: str                 # what it is for, in the messages
    package: str              # Debian package that provides it
    command: str = ""
    files: tuple[str, ...] = ()

    def present(self, root: str = "/", path: str | None = None) -> bool:
        if self.command:
            return shutil.which(self.command, path=path) is not None
        return any(glob.glob(os.path.join(root, pattern.lstrip("/"))) for pattern in self.files)


BASE = (
    Need("make", "make", command="make"),
    Need("the C compiler", "gcc", command="cc"),
)
# The C++ API test compiles generated/hexgen.hpp against Eigen (headers from pip's cmeel-eigen).
CPP = (Need("the C++ compiler", "g++", command="g++"),)
# `hexgen simulate --animate` renders off-screen through MuJoCo's OSMesa backend.
RENDER = (Need("off-screen OpenGL (OSMesa)", "libosmesa6",
               files=("/usr/lib/*-linux-gnu/libOSMesa.so*", "/usr/lib64/libOSMesa.so*", "/usr/lib/libOSMesa.so*")),)
FIRMWARE = (
    Need("the Cortex-M cross compiler", "gcc-arm-none-eabi", command="arm-none-eabi-gcc"),
    Need("newlib for Cortex-M", "libnewlib-arm-none-eabi",
         files=("/usr/lib/arm-none-eabi/newlib", "/usr/lib/arm-none-eabi/lib/libc.a")),
    Need("QEMU for Cortex-M", "qemu-system-arm", command="qemu-system-arm"),
    Need("QEMU user mode for aarch64", "qemu-user", command="qemu-aarch64"),
    Need("the aarch64 cross compiler", "gcc-aarch64-linux-gnu", command="aarch64-linux-gnu-gcc"),
    Need("the aarch64 C library", "libc6-dev-arm64-cross", files=("/usr/aarch64-linux-gnu/lib/libc.a",)),
    Need("clang (fuzzing, sanitizers)", "clang", command="clang"),
    Need("valgrind (host instruction counts)", "valgrind", command="valgrind"),
)
GROUPS = {
    "demo": BASE,
    "simulate": BASE + RENDER,
    "bench": BASE + CPP,
    "firmware": BASE + FIRMWARE,
    "test": BASE + CPP + RENDER + FIRMWARE,
}


def fuzzer_runtime(path: str | None = None) -> Need | None:
    """libFuzzer's runtime comes with clang's versioned libclang-rt-N-dev; None until clang is there."""
    clang = shutil.which("clang", path=path)
    if clang is None:
        return None
    try:
        out = subprocess.run([clang, "-print-resource-dir"], capture_output=True, text=True, timeout=30).stdout.strip()
        version = subprocess.run([clang, "-dumpversion"], capture_output=True, text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    major = version.split(".")[0] or "14"
    return Need("libFuzzer's runtime", f"libclang-rt-{major}-dev",
                files=(os.path.join(out, "lib", "linux", "libclang_rt.fuzzer-*.a"),
                       os.path.join(out, "lib", "*", "libclang_rt.fuzzer*.a")))


def needs(groups: list[str], path: str | None = None) -> list[Need]:
    unknown = [g for g in groups if g not in GROUPS]
    if unknown:
        raise SystemExit(f"system_deps: unknown group {', '.join(unknown)} (choose from {', '.join(GROUPS)})")
    seen, out = set(), []
    for group in groups:
        for need in GROUPS[group]:
            if need.package not in seen:
                seen.add(need.package)
                out.append(need)
    if any("clang" == n.package for n in out):
        runtime = fuzzer_runtime(path)
        if runtime is not None:
            out.append(runtime)
    return out


def missing(groups: list[str], root: str = "/", path: str | None = None) -> list[Need]:
    return [n for n in needs(groups, path) if not n.present(root, path)]


def install_command(packages: list[str], as_root: bool, sudo: bool) -> list[list[str]] | None:
    """The commands that install `packages`, or None when this user cannot install them."""
    prefix = [] if as_root else (["sudo"] if sudo else None)
    if prefix is None:
        return None
    flags = ["-y", "-qq", "--no-install-recommends"]
    return [prefix + ["apt-get", "update", "-qq"], prefix + ["apt-get", "install", *flags, *packages]]


def _install(todo: list[Need], say) -> int:
    packages = sorted({n.package for n in todo})
    if shutil.which("apt-get") is None:
        say("hexgen set-up: not a Debian/Ubuntu system (no apt-get); missing: "
            + ", ".join(f"{n.what} ({n.package})" for n in todo)
            + ". The tests that need them will be skipped, each naming what to install.")
        return 0
    commands = install_command(packages, os.geteuid() == 0, shutil.which("sudo") is not None)
    if commands is None:
        say("hexgen set-up: missing system packages and no root or sudo to install them. Run, as root:\n"
            f"    apt-get update && apt-get install -y {' '.join(packages)}\nthen run make again.")
        return 1
    say(f"hexgen set-up: installing {' '.join(packages)} (apt-get; once per machine)")
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    for cmd in commands:
        proc = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if proc.returncode != 0:
            tail = "\n".join(proc.stderr.strip().splitlines()[-5:])
            say(f"hexgen set-up: `{' '.join(cmd)}` failed ({proc.returncode}):\n{tail}")
            return 1
    return 0


def main(argv: list[str]) -> int:
    check_only = "--check" in argv
    # --root DIR: look for files under DIR instead of / (how the tests simulate a bare machine)
    root = argv[argv.index("--root") + 1] if "--root" in argv else "/"
    argv = [a for i, a in enumerate(argv) if a != "--root" and (i == 0 or argv[i - 1] != "--root")]
    groups = [a for a in argv if not a.startswith("-")] or ["test"]
    say = lambda text: print(text, flush=True)   # noqa: E731
    todo = missing(groups, root)
    if check_only:
        for n in todo:
            say(f"missing: {n.what} (Debian package {n.package})")
        return 1 if todo else 0
    if not todo:
        say(f"hexgen set-up: system packages for {'+'.join(groups)} present")
        return 0
    status = _install(todo, say)
    if status:
        return status
    # clang's fuzzer runtime is versioned after clang, so it can only be named once clang is installed
    later = missing(groups, root)
    if later and shutil.which("apt-get") is not None:
        status = _install(later, say)
        still = missing(groups, root)
        if status == 0 and still:
            say("hexgen set-up: still missing after installing: " + ", ".join(n.package for n in still))
            return 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
