"""`hexgen info`: validate a description and summarise it (legs, models, IK, base inertial parameters)."""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("info", help="validate a description and summarise it")
    p.add_argument("config")
    p.add_argument("--base-parameters", action="store_true",
                   help="also print each leg model's base inertial parameters and their values")
    p.set_defaults(func=cmd_info)


def cmd_info(args) -> int:
    from ..description import load_robot
    from ..symbolic.ik import supports_analytic_ik
    robot = load_robot(args.config)
    print(f"{robot.name}: {robot.num_legs} legs x {robot.leg_dof} revolute joints, body {float(robot.body.mass)} kg, "
          f"mu = {float(robot.friction)}")
    if robot.urdf is not None:
        print(f"  imported from {robot.urdf.file} (root link {robot.urdf.base_link}, sha256 {robot.urdf.sha256[:12]}...)")
    for i, leg in enumerate(robot.legs):
        origin = f", URDF joints {', '.join(robot.urdf.leg(leg.name).joints)}" if robot.urdf is not None else ""
        print(f"  leg {i} {leg.name}: model {leg.model.name}, gait group {leg.gait_group}{origin}")
    for m in robot.leg_models:
        why = supports_analytic_ik(m)
        print(f"  model {m.name}: joints {', '.join(j.name for j in m.joints)}; analytic IK: {'yes' if why is None else 'no (' + why + ')'}")
        if args.base_parameters:
            from ..symbolic.base_parameters import base_parameters
            base = base_parameters(m)
            print(f"    {len(base.base)} base parameters of {len(base.standard)} standard ones (fixed body; "
                  "Khalil & Bennis grouping, docs/identification.md):")
            for line, value in zip(base.formulas(), base.values()):
                print(f"      {line}    [{value:.6g}]")
    if args.base_parameters:
        _print_robot_base_parameters(robot)
    return 0


def _print_robot_base_parameters(robot) -> None:
    """The full robot's (floating base, joint torques + base wrench): the platform's and the first leg's;
    the other legs' have the same form with their own names."""
    from ..symbolic.robot_regressor import robot_base_parameters
    base = robot_base_parameters(robot)
    first = robot.legs[0].name
    print(f"  full robot: {len(base.base)} base parameters of {len(base.standard)} standard ones (floating base, "
          "joint torques and base wrench; the platform's first, then every leg's):")
    for b, line, value in zip(base.base, base.formulas(), base.values()):
        if "." not in b.name or b.name.startswith(first + "."):
            print(f"      {line}    [{value:.6g}]")
    if robot.num_legs > 1:
        print(f"      ... and the same {8 * robot.leg_dof} for each of the "
              f"other legs ({', '.join(leg.name for leg in robot.legs[1:])})")
