"""`hexgen import ROBOT.urdf -o ROBOT.toml`: the URDF front door of the command line."""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

from .common import write_file_atomically


def register(sub) -> None:
    p = sub.add_parser("import", help="turn a URDF (floating base, serial revolute legs) into a hexgen description")
    p.add_argument("urdf", help="robot URDF file (meshes are not needed and never read)")
    p.add_argument("-o", "--output", required=True, help="description to write (TOML); nothing is written on an error")
    p.add_argument("--legs", help="comma-separated leg names or glob patterns to keep (e.g. FL,FR,RL,RR or '*_leg'); "
                                  "the other limbs are held at 0 rad")
    p.add_argument("--freeze", action="append", default=[], metavar="JOINT[=ANGLE]",
                   help="hold a joint fixed at ANGLE rad (default 0); repeatable")
    p.add_argument("--foot-offset", metavar="X,Y,Z", help="foot point in the foot link's frame (m), for every leg "
                                                          "(default: centre of the foot link's collision sphere, else its origin)")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_import)


def cmd_import(args) -> int:
    from ..description.errors import DescriptionError
    from ..description.urdf.importer import import_urdf
    from ..description.urdf.legs import parse_vector
    from ..emit.writer import refuse_overwriting_inputs
    t0 = time.perf_counter()
    urdf, out = Path(args.urdf), Path(args.output)
    refuse_overwriting_inputs(out, {"input URDF": urdf})
    freeze = {}
    for item in args.freeze:
        name, _, value = item.partition("=")
        try:
            freeze[name] = float(value) if value else 0.0
        except ValueError:
            freeze[name] = math.nan
        if not math.isfinite(freeze[name]):
            raise DescriptionError(urdf, f"--freeze {item}", f"{value!r} is not a finite angle in rad",
                                   f"write e.g. --freeze {name or 'JOINT'}=0.5") from None
    foot = parse_vector(urdf, "--foot-offset", args.foot_offset) if args.foot_offset else None
    legs = tuple(p for p in (args.legs or "").split(",") if p)
    command = "hexgen import " + " ".join(sys.argv[2:]) if sys.argv[1:2] == ["import"] else "hexgen import"
    result = import_urdf(urdf, legs=legs, freeze=freeze, foot_offset=foot, toml_path=out, command=command)
    robot = result.robot    # the ordinary loader's checks passed, before anything is written
    write_file_atomically(out, result.text, "-o")
    if not args.quiet:
        for line in result.summary:
            print(line)
        shared = ", ".join(f"{m.name} ({sum(leg.model is m for leg in robot.legs)} legs)" for m in robot.leg_models)
        print(f"leg models: {shared}")
        print(f"wrote {out} in {time.perf_counter() - t0:.2f} s; next: hexgen info {out} / hexgen verify {out}")
    return 0
