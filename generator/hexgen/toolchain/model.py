"""Generate a robot's C into a folder, build it for the host and load it: the step every consumer of
a live model needs (simulation, firmware vectors, tests, benchmarks)."""

from __future__ import annotations

from pathlib import Path

from ..description.model import Robot
from ..emit.generate import generate
from ..emit.writer import write_tree
from ..runtime import HexgenLibrary
from .host import build_host


def build_model(robot: Robot, folder: str | Path, precision: str = "double", opt: str = "-O2",
                robot_regressor: bool = False, grouped: bool = True):
    """folder/generated (the C) and folder/build (libhexgen.a/.so); returns (generated folder, library).
    robot_regressor, grouped: as in emit.generate.generate."""
    folder = Path(folder)
    gen = write_tree(generate(robot, precision=precision, robot_regressor=robot_regressor, grouped=grouped).files,
                     folder / "generated")
    so = build_host(gen, folder / "build", opt=opt)
    return Path(gen), HexgenLibrary(so, Path(gen) / "hexgen.json")
