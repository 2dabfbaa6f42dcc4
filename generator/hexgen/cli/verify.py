"""`hexgen verify`: generate, build and check the C against independent references."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from .common import positive_int, progress, seed


def register(sub) -> None:
    p = sub.add_parser("verify", help="generate, build and check the C against independent references")
    p.add_argument("config", help="robot description (TOML, or a URDF imported on the fly)")
    p.add_argument("--generated", help="verify this already generated folder instead of regenerating")
    p.add_argument("--library", help="with --generated: load this built libhexgen.so instead of building one "
                                     "(e.g. a sanitizer build)")
    p.add_argument("--samples", type=positive_int, default=100, help="random states per leg and check (default: 100)")
    p.add_argument("--seed", type=seed, default=0)
    p.add_argument("--no-mujoco", action="store_true", help="skip the MuJoCo reference")
    p.add_argument("--precision", choices=("double", "float"), default="double",
                   help="float: verify a single-precision build against the double references (its error budget)")
    p.add_argument("--json", help="also write the results as JSON to this file")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_verify)


def cmd_verify(args) -> int:
    from ..toolchain import build_host
    from ..check.verify import format_table, verify
    from ..description import load_robot
    from ..emit.generate import generate
    from ..emit.writer import write_tree
    from ..runtime import HexgenLibrary
    say = progress(args.quiet)
    robot = load_robot(args.config)
    with tempfile.TemporaryDirectory(prefix="hexgen-verify-") as tmp:
        gen = args.generated
        if gen is None:
            gen = os.path.join(tmp, "generated")
            say(f"generating {robot.name} ({args.precision}) into a temporary folder")
            write_tree(generate(robot, say, precision=args.precision).files, gen)
        if args.library:
            so = args.library
        else:
            say("building")
            so = build_host(gen, os.path.join(tmp, "build"))
        lib = HexgenLibrary(so, os.path.join(gen, "hexgen.json"))
        results = verify(robot, lib, samples=args.samples, seed=args.seed, use_mujoco=not args.no_mujoco, progress=say)
    print(f"hexgen verify: {robot.name} ({robot.num_legs} legs x {robot.leg_dof} joints), {lib.precision} build, seed {args.seed}"
          + (" -- float error budget against the double references" if lib.precision == "float" else ""))
    print(format_table(results))
    if args.json:
        Path(args.json).write_text(json.dumps([r.as_dict() for r in results], indent=2) + "\n")
    failed = [r for r in results if not r.passed and not r.skipped]
    return 1 if failed else 0
