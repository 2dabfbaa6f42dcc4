"""What every command shares: argparse types, the extras a missing module belongs to, progress lines, and
writing one output file atomically (never over an input, never half-written, with the umask's mode)."""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path


def int_in(lo: int, hi: int | None = None):
    """An argparse type: a whole number in [lo, hi] (hi None: no upper bound)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if value < lo:
            raise argparse.ArgumentTypeError(f"{value} is not positive: give at least {lo}" if lo == 1
                                             else f"{value} is below {lo}")
        if hi is not None and value > hi:
            raise argparse.ArgumentTypeError(f"{value} is outside {lo} .. {hi}")
        return value
    return parse


positive_int = int_in(1)


seed = int_in(0, 2**31 - 1)


def seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"{text} is not a positive, finite number of seconds")
    return value


# The optional extras a command may need, by the module that is missing.
EXTRAS = {"mujoco": "sim", "matplotlib": "sim", "PIL": "sim", "qpsolvers": "verify", "quadprog": "verify",
          "daqp": "verify", "clarabel": "verify", "osqp": "verify", "pinocchio": "verify", "yourdfpy": "urdf",
          "lxml": "urdf"}


def progress(quiet: bool):
    t0 = time.perf_counter()

    def say(msg: str):
        if not quiet:
            print(f"[{time.perf_counter() - t0:6.2f}s] {msg}", file=sys.stderr, flush=True)
    return say


def write_file_atomically(path: Path, text: str, flag: str) -> None:
    """Write one file through a hidden temporary beside it; a clear error (and nothing left) otherwise."""
    from ..emit.writer import OutputFolderError
    path = Path(path)
    if path.is_dir():
        raise OutputFolderError(f"{flag} {path} is a folder; pass a file name, e.g. {path / 'robot.xml'}")
    if not path.parent.is_dir():
        raise OutputFolderError(f"{flag} {path}: the folder {path.parent} does not exist; create it first")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.hexgen-tmp-", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        # mkstemp makes the file 0600: give it the mode a plain open() would (the umask's), or the old file's
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, path.stat().st_mode & 0o7777 if path.exists() else 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
