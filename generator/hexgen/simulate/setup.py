"""Everything a run needs before its first step: controller and plant libraries, terrain, plan.

Raises PlanError (with the time, leg and point) when a planned foot position is out of reach or
past a joint limit, before anything is simulated.
"""

from __future__ import annotations

import dataclasses
import fnmatch
import math
from fractions import Fraction
from pathlib import Path

import numpy as np

from ..toolchain.model import build_model
from ..control import GaitSchedule, Plan
from ..control.gait_table import GaitError, PhaseTableSchedule, custom_table, standard_table
from ..control.joint_space import joint_state
from ..control.stability import StabilityError
from ..description.errors import DescriptionError
from ..description.model import Robot
from ..runtime import HexgenLibrary
from .terrain import Terrain


class PlanError(ValueError):
    """A plan the robot cannot follow: names when, which leg and why, and what to change."""


def static_gait_refusal(robot: Robot, scenario) -> str | None:
    """Why no static gait of hexgen's can move this robot, from the description alone (so that it is said before
    anything is built), or None. A biped cannot keep three feet down; a leg whose joint axes are all parallel
    (hip and knee, Solo8's and the example quadruped's) moves its foot in one plane, so it cannot carry the body
    sideways over the support triangle: the sway every gait but the hexapod's tripod plans."""
    if robot.num_legs < 3:
        return (f"{robot.name} has {robot.num_legs} legs: a static gait keeps three feet on the ground while others "
                "swing, so it needs at least four (and hexgen's dynamic gaits on the MPC need four or six legs too); nothing in the "
                "scenario can change that")
    planar = [leg.name for leg in robot.legs
              if all(abs(math.sin(jt.alpha.radians)) < 1e-9 and abs(math.sin(jt.beta.radians)) < 1e-9 for jt in leg.model.joints[1:])]
    if planar and scenario.gait != "tripod":
        return (f"the legs {', '.join(planar)} of {robot.name} have parallel joint axes only ({robot.leg_dof} joints: "
                f"hip and knee), so each moves its foot in one plane and cannot carry the body sideways over the "
                f"support triangle, the sway a {scenario.gait} gait plans; no step height, path or body height changes "
                "that: static gaits cannot move this robot. A dynamic gait on the MPC can: a bound (its front and rear "
                "pairs hold the roll), e.g. configs/bound_solo8.toml with your robot's stand posture")
    return None


def build_library(robot: Robot, folder: Path, say) -> HexgenLibrary:
    """Generate ``robot`` into folder/generated, build into folder/build, load it."""
    say(f"generating and building {robot.name} in {folder}")
    return build_model(robot, folder)[1]


def mismatched(robot: Robot, mass: float, length: float) -> Robot:
    """The robot with every mass (and inertia) scaled by 1 + mass and every joint/contact offset d, b
    scaled by 1 + length: the model plant's 'true' robot."""
    fm, fl = Fraction(repr(1 + mass)), Fraction(repr(1 + length))

    def link(lk):
        return dataclasses.replace(lk, mass=lk.mass * fm, inertia=tuple(tuple(x * fm for x in r) for r in lk.inertia),
                                   com=tuple(c * fl for c in lk.com))

    def joint(jt):
        return dataclasses.replace(jt, link=link(jt.link), d=None if jt.d is None else jt.d * fl,
                                   b=None if jt.b is None else jt.b * fl)

    models = {m.name: dataclasses.replace(m, joints=tuple(joint(j) for j in m.joints),
                                          contact=dataclasses.replace(m.contact, d=m.contact.d * fl, b=m.contact.b * fl))
              for m in robot.leg_models}
    body = dataclasses.replace(robot.body, mass=robot.body.mass * fm,
                               inertia=tuple(tuple(x * fm for x in r) for r in robot.body.inertia))
    legs = tuple(dataclasses.replace(leg, model=models[leg.model.name]) for leg in robot.legs)
    return dataclasses.replace(robot, body=body, leg_models=tuple(models.values()), legs=legs)


def gait_groups(robot: Robot, source: str) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """The tripods: leg indices per gait group, in the description's order; a DescriptionError on the
    scenario ``source`` (its gait.kind) unless there are exactly two."""
    names = []
    for leg in robot.legs:
        if leg.gait_group not in names:
            names.append(leg.gait_group)
    if len(names) != 2:
        raise DescriptionError(source, "gait.kind", f"the tripod gait needs two gait groups; {robot.name} "
                               f"has {robot.num_legs} legs in {len(names)}",
                               "use kind = \"wave\" or \"crawl\" (quadrupeds), or set gait_group A/B on the legs")
    return tuple(tuple(j for j, leg in enumerate(robot.legs) if leg.gait_group == g) for g in names)


def stand_pose(robot: Robot, overrides=(), source: str = "") -> np.ndarray:
    """Standing joint angles: the description's, with the scenario's [body].stand "LEG.JOINT" patterns applied
    in file order (a later pattern wins)."""
    joints = [jt for leg in robot.legs for jt in leg.model.joints]
    names = [f"{leg.name}.{jt.name}" for leg in robot.legs for jt in leg.model.joints]
    q = np.array([float(jt.stand.radians) for jt in joints])
    for pattern, angle in overrides:
        hit = [k for k, name in enumerate(names) if fnmatch.fnmatchcase(name, pattern)]
        if not hit:
            raise DescriptionError(source, f"body.stand.{pattern}", "matches no joint of the robot",
                                   f"use LEG.JOINT names such as {names[0]} or {names[0].split('.')[0]}.*")
        q[hit] = angle
        for k in hit:   # the posture, not a foot target later, is what is wrong
            jt = joints[k]
            if not jt.lower.radians - 1e-12 <= angle <= jt.upper.radians + 1e-12:
                raise DescriptionError(source, f"body.stand.{pattern}", f"{angle:g} rad for {names[k]} is outside its "
                                       f"limits [{jt.lower.radians:.4g}, {jt.upper.radians:.4g}] rad",
                                       "pick standing angles within the joint limits")
    return q


def make_schedule(robot: Robot, scenario, nominal_xy):
    """The scenario's gait for this robot; a gait that does not fit is a DescriptionError on the scenario."""
    if scenario.gait == "tripod":
        return GaitSchedule(gait_groups(robot, scenario.source), scenario.duration, scenario.cycles,
                            scenario.six_support_fraction, scenario.transfer)
    names = [leg.name for leg in robot.legs]
    try:
        table = custom_table(dict(scenario.phases), names, scenario.duty_factor, scenario.six_support_fraction) \
            if scenario.gait == "custom" else standard_table(scenario.gait, nominal_xy, scenario.six_support_fraction)
        schedule = PhaseTableSchedule(table, scenario.duration, scenario.cycles, names, scenario.transfer)
    except GaitError as e:
        raise DescriptionError(scenario.source, e.field, e.problem, e.fix) from None
    period = 1.0 / scenario.control_rate
    shortest = min(ph.t1 - ph.t0 for ph in schedule.phases)
    if shortest < 5 * period:
        raise DescriptionError(scenario.source, "gait.duration", f"a gait phase of {shortest:.3g} s is too short",
                               "give every phase at least a few control periods: longer duration or fewer cycles")
    return schedule


def legs_com_offset(robot: Robot, lib: HexgenLibrary):
    """feet (flat, body frame) -> the whole robot's CoG minus the platform's (body frame, m): the legs' link
    masses at the joint angles of the analytic IK (link poses from the NumPy MDH model of check/reference)."""
    from ..check.reference import LegReference
    refs = [LegReference(leg) for leg in robot.legs]
    total = float(robot.body.mass) + sum(float(r.mass.sum()) for r in refs)
    n, stand = robot.leg_dof, stand_pose(robot)

    def offset(feet) -> np.ndarray:
        s = np.zeros(3)
        for j, ref in enumerate(refs):
            status, (q,) = lib.call("hx_leg_ik", j, feet[3 * j:3 * j + 3])
            if status != 0:   # out of reach: the check before the run names it; here the stand posture stands in
                q = stand[n * j:n * j + n]
            for m, com, T in zip(ref.mass, ref.com, ref.frames(q)):
                s += m * (T[:3, :3] @ com + T[:3, 3])
        return s / total
    return offset


FOOTHOLD_CLEARANCE = 0.01   # m beyond the foot sphere's radius between a foothold and a step's edge


def make_plan(robot: Robot, scenario, lib: HexgenLibrary, terrain: Terrain) -> Plan:
    n = robot.leg_dof
    q_stand = stand_pose(robot, scenario.stand, scenario.source)
    nominal = np.array([lib.leg_fk(j, q_stand[n * j:n * j + n]) for j in range(robot.num_legs)])
    schedule = make_schedule(robot, scenario, nominal[:, :2])
    try:
        return Plan(schedule, scenario.start, scenario.end, scenario.body_height, scenario.step_height, nominal,
                    terrain.height, scenario.foot_radius, gravity=float(robot.gravity),
                    com_offset=legs_com_offset(robot, lib),
                    sway_margin=None if scenario.gait == "tripod" else scenario.stability_margin, yaw=scenario.yaw,
                    place=lambda x, y: terrain.away_from_edges(x, y, scenario.foot_radius + FOOTHOLD_CLEARANCE))
    except StabilityError as e:
        raise PlanError(f"{e}; fix: lower gait.stability_margin, walk slower (longer gait.duration, more gait.cycles) "
                        "or stand wider (body.stand)") from None


def check_stability(plan: Plan, required: float, every: float = 0.01) -> np.ndarray:
    """Rows (t, CoG margin, ZMP margin) of the plan on a time grid; PlanError below ``required``."""
    rows = []
    for t in np.arange(0.0, plan.duration + 1e-9, every):
        c, z = plan.stability(float(t))
        rows.append((float(t), c, z))
        for k, (v, what) in enumerate(((c, "CoG"), (z, "ZMP"))):
            if v < required - 1e-9:
                where = f"{100 * v:.1f} cm inside" if v >= 0 else f"{-100 * v:.1f} cm outside"
                raise PlanError(f"t = {t:.2f} s: the planned {what} is {where} the support polygon, "
                                f"below gait.stability_margin = {100 * required:g} cm; fix: lower the margin, walk slower "
                                "or use a gait with more feet down (wave, crawl)")
    return np.array(rows)


def joint_limits(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    return (np.array([float(jt.lower.radians) for leg in robot.legs for jt in leg.model.joints]),
            np.array([float(jt.upper.radians) for leg in robot.legs for jt in leg.model.joints]))


_FIX = {"unreachable": "shorten the path, lower gait.step_height or change body.height",
        "joint limit": "shorten the steps (more gait.cycles), or change body.height",
        "singular": "keep the legs off their stretched posture: lower body.height or shorten the steps",
        "unsupported": "give the legs a structure with an analytic IK (see docs/description.md)",
        "not found by the iterative IK (within reach)": "move the target nearer the stand posture (body.height, "
                                                         "gait.step_height) or give the legs an analytic IK"}


def check_reachable(robot: Robot, plan: Plan, lib: HexgenLibrary, every: float = 0.02) -> None:
    """Joint-space image of every planned foot state on a grid of times; PlanError at the first failure."""
    limits = joint_limits(robot)
    n = robot.leg_dof
    for t in np.arange(0.0, plan.duration + 1e-9, every):
        x, xd, xdd = plan.at(float(t)).in_body()
        js = joint_state(lib, x, xd, xdd, limits)
        for j, status in enumerate(js.status):
            if status != "ok":
                leg = robot.legs[j]
                detail = ""
                if status == "joint limit":
                    q = js.q[n * j:n * j + n]
                    bad = [(jt.name, np.degrees(q[k]), np.degrees(limits[0][n * j + k]), np.degrees(limits[1][n * j + k]))
                           for k, jt in enumerate(leg.model.joints)
                           if not limits[0][n * j + k] - 1e-9 <= q[k] <= limits[1][n * j + k] + 1e-9]
                    detail = "; ".join(f"{name} would need {v:.1f} deg, outside [{lo:.0f}, {hi:.0f}] deg"
                                       for name, v, lo, hi in bad)
                raise PlanError(f"t = {t:.2f} s, leg {j} ({leg.name}): foot target "
                                f"{np.round(x[3 * j:3 * j + 3], 3).tolist()} m (body frame) is {status}"
                                + (f" ({detail})" if detail else "") + f"; fix: {_FIX.get(status, 'check the plan')}")
