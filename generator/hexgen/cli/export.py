"""`hexgen export`: write the robot as URDF or MJCF."""

from __future__ import annotations

import sys
from pathlib import Path

from .common import write_file_atomically


def register(sub) -> None:
    p = sub.add_parser("export", help="write the robot as URDF or MJCF")
    p.add_argument("config")
    p.add_argument("--format", choices=("urdf", "mjcf"), required=True)
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--fixed-base", action="store_true", help="MJCF: weld the platform to the world")
    p.set_defaults(func=cmd_export)


def cmd_export(args) -> int:
    from ..description import load_robot
    from ..emit.writer import refuse_overwriting_inputs
    from ..export import robot_to_mjcf, robot_to_urdf
    refuse_overwriting_inputs(args.output, {"robot description": args.config})
    robot = load_robot(args.config)
    text = robot_to_urdf(robot) if args.format == "urdf" else robot_to_mjcf(robot, fixed_base=args.fixed_base)
    out = Path(args.output)
    write_file_atomically(out, text, "-o")
    print(f"wrote {args.format.upper()} of {robot.name} to {out}", file=sys.stderr)
    return 0
