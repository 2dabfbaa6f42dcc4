"""`hexgen generate`: derive the models of a description and write the C sources."""

from __future__ import annotations

import sys

from .common import progress


def register(sub) -> None:
    p = sub.add_parser("generate", help="derive the model and write the C sources")
    p.add_argument("config", help="robot description (TOML, or a URDF imported on the fly)")
    p.add_argument("-o", "--output", required=True, help="output folder (created or replaced as a whole)")
    p.add_argument("--precision", choices=("double", "float"), default="double",
                   help="type of hx_real: float for single-precision FPUs (default: double)")
    p.add_argument("--robot-regressor", action="store_true",
                   help="also hx_robot_regressor, the full robot's base regressor for identifying the trunk "
                        "(thousands of operations: compiling it takes seconds)")
    p.add_argument("--standard-parameters", action="store_true",
                   help="derive the dynamics from the description's standard inertial parameters instead of "
                        "the base parameters (same results, more operations: the textbook model)")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_generate)


def cmd_generate(args) -> int:
    from ..description import load_robot
    from ..emit.generate import generate
    from ..emit.writer import write_tree
    say = progress(args.quiet)
    robot = load_robot(args.config)
    say(f"loaded {args.config}: {robot.num_legs} legs x {robot.leg_dof} joints")
    result = generate(robot, say, precision=args.precision, robot_regressor=args.robot_regressor,
                      grouped=not args.standard_parameters)
    out = write_tree(result.files, args.output)
    total_ops = sum(k.ops.total for k in result.kernels)
    say(f"wrote {len(result.files)} files to {out} ({len(result.kernels)} kernels, {total_ops} ops in all; "
        f"symbolic {result.seconds_symbolic:.2f} s, emit {result.seconds_emit:.2f} s)")
    if out.kept:
        print(f"hexgen: kept what hexgen did not write in {out}: {', '.join(out.kept)}", file=sys.stderr)
    return 0
