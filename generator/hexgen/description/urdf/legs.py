"""From a URDF tree to hexgen's structure: a floating base and serial revolute legs.

Fixed joints are merged: every link reached from a moving link through fixed joints (sensors,
covers, foot links) is lumped into it (parallel-axis theorem, in the moving link's frame); the root
link and its fixed children become the platform. Frozen joints (``--freeze`` or limbs that are not
legs) are fixed joints at a given angle. A leg is the serial chain of moving joints from the platform
to a leaf; a branch inside a limb is an error that names it.
"""

from __future__ import annotations

import fnmatch
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import DescriptionError
from .read import MOVING, UrdfJoint, UrdfRobot, rotation_about

_FOOT_WORDS = ("foot", "toe", "tip", "contact")


@dataclass(frozen=True)
class LumpedBody:
    """A moving link with its fixed descendants lumped in: mass (kg), CoM (m) and inertia about the
    CoM (kg*m^2) in the frame of ``link``; ``merged`` names the links lumped into it."""
    link: str
    mass: float
    com: np.ndarray
    inertia: np.ndarray
    merged: tuple[str, ...]


@dataclass(frozen=True)
class LegChain:
    """One leg: its joints from the platform outwards, the lumped body each one moves, and the foot.

    ``frames`` are the joints' child-link frames at q = 0 in the root link's frame (4x4);
    ``foot`` is the contact point in the root link's frame at q = 0, ``foot_link`` the link it is
    fixed to and ``foot_offset`` its position in that link's frame; ``foot_choice`` says why."""
    name: str
    joints: tuple[UrdfJoint, ...]
    bodies: tuple[LumpedBody, ...]
    frames: tuple[np.ndarray, ...]
    foot: np.ndarray
    foot_link: str
    foot_offset: np.ndarray
    foot_choice: str


@dataclass(frozen=True)
class LegLayout:
    base: LumpedBody
    legs: tuple[LegChain, ...]
    frozen: dict[str, float] = field(default_factory=dict)


def find_legs(urdf: UrdfRobot, legs: tuple[str, ...] = (), freeze: dict[str, float] | None = None,
              foot_offset: np.ndarray | None = None) -> LegLayout:
    """Split the tree into platform and legs. ``legs``: names or glob patterns of the legs to keep (the
    other limbs are frozen at 0); ``freeze``: joint name -> angle (rad) to treat as fixed."""
    freeze = dict(freeze or {})
    for name in freeze:
        if not any(j.name == name for j in urdf.joints):
            raise DescriptionError(urdf.path, f"--freeze {name}", "no joint of that name", f"use one of: {_some(j.name for j in urdf.joints)}")
    limbs = _limbs(urdf, freeze)
    if legs:
        names = _leg_names(urdf, limbs)
        keep = [i for i, n in enumerate(names) if any(fnmatch.fnmatchcase(n, p) or fnmatch.fnmatchcase(limbs[i][0].name, p) for p in legs)]
        if not keep:
            raise DescriptionError(urdf.path, "--legs", f"no limb matches {','.join(legs)}", f"the limbs are: {', '.join(names)}")
        for i, limb in enumerate(limbs):
            if i not in keep:
                freeze.update({j.name: 0.0 for j in limb if j.name not in freeze})
        limbs = _limbs(urdf, freeze)
    if not limbs:
        raise DescriptionError(urdf.path, "(tree)", f"the root link {urdf.root!r} has no moving (revolute or continuous) joint below it",
                               "a legged robot needs legs: check the joint types")
    if len(limbs) < 2:
        raise DescriptionError(urdf.path, f"joint[{limbs[0][0].name}]", f"one limb ({len(limbs[0])} joints from the root "
                               f"link {urdf.root!r}) and no other: an arm or a single leg, not a legged robot",
                               "import a robot with two or more legs (a fixed-base arm is not one)")
    _check_limbs(urdf, limbs)
    names = _leg_names(urdf, limbs)
    poses, body_of = _poses(urdf, freeze)
    bodies = _lump(urdf, poses, body_of)
    chains = tuple(_chain(urdf, name, limb, poses, body_of, bodies, foot_offset) for name, limb in zip(names, limbs))
    return LegLayout(bodies[urdf.root], chains, freeze)


def fixed_joint_bodies(urdf: UrdfRobot) -> tuple[dict[str, str], dict[str, LumpedBody]]:
    """The URDF's rigid bodies as its fixed joints make them, before any freezing: (the body each link is
    fixed to, the lumped body of each). What MuJoCo's ``fusestatic`` builds, computed here so that MuJoCo can
    be given the bodies instead of links it would refuse one by one (check/mujoco_urdf.py)."""
    poses, body_of = _poses(urdf, {})
    return body_of, _lump(urdf, poses, body_of)


def _effective(j: UrdfJoint, freeze: dict[str, float]) -> tuple[bool, np.ndarray]:
    """(moves, origin): a frozen joint is a fixed one at its angle (rad) or position (m)."""
    if j.name in freeze:
        value = freeze[j.name]
        if j.type == "prismatic":
            shift = np.eye(4)
            shift[:3, 3] = j.axis * value
            return False, j.origin @ shift
        return False, j.origin @ rotation_about(j.axis, value) if j.type in MOVING else j.origin
    return j.type != "fixed", j.origin


def _limbs(urdf: UrdfRobot, freeze) -> list[list[UrdfJoint]]:
    """Chains of moving joints below the platform, in file order; a limb ends at its last moving joint."""
    def moving_below(link: str) -> list[UrdfJoint]:
        out = []
        for j in urdf.children(link):
            moves, _ = _effective(j, freeze)
            out += [j] if moves else moving_below(j.child)
        return out

    limbs = []
    for first in moving_below(urdf.root):
        limb, link = [first], first.child
        while True:
            below = moving_below(link)
            if not below:
                break
            if len(below) > 1:
                above = " ".join(f"--freeze {j.name}" for j in limb)
                floating = [j.name for j in limb if j.type == "floating"]
                fix = (f"{above}: a {'floating' if floating else 'moving'} joint above the branch (hexgen's platform "
                       "floats by itself), frozen, makes the limbs below start at the platform"
                       + ("" if floating else f"; or, if the branch is inside one leg, freeze the extra branch "
                          f"(--freeze {below[-1].name}=ANGLE)") + " (--legs picks among limbs that start at the "
                       "platform, so it cannot drop this one)")
                raise DescriptionError(urdf.path, f"link[{link}]", f"the limb starting at joint {first.name!r} branches here into "
                                       f"{len(below)} moving joints ({', '.join(j.name for j in below)}): a leg must be one serial chain",
                                       fix)
            limb.append(below[0])
            link = below[0].child
        limbs.append(limb)
    return limbs


def _check_limbs(urdf: UrdfRobot, limbs):
    for limb in limbs:
        for j in limb:
            if j.mimic is not None:
                raise DescriptionError(urdf.path, f"joint[{j.name}]/mimic", f"a mimic joint (follows {j.mimic!r}) in a leg",
                                       f"mimic joints are not supported yet: freeze it (--freeze {j.name}=ANGLE)")
            if j.type not in MOVING:
                raise DescriptionError(urdf.path, f"joint[{j.name}]", f"a {j.type} joint in a leg",
                                       f"hexgen's legs are revolute chains; {j.type} joints are not supported yet: freeze it (--freeze {j.name}=VALUE)")
    counts = [len(limb) for limb in limbs]
    usual = max(set(counts), key=counts.count)
    odd = [limb for limb in limbs if len(limb) != usual]
    if odd:
        limb = odd[0]
        raise DescriptionError(urdf.path, f"joint[{limb[0].name}]", f"the limb starting here has {len(limb)} joints, the others {usual} "
                               "(hexgen's legs all have the same number of joints; an arm or a head is not a leg)",
                               "name the legs (--legs A,B,...; the other limbs are then held at 0) or freeze this limb (--freeze JOINT=ANGLE ...)")


def _leg_names(urdf: UrdfRobot, limbs) -> list[str]:
    """A leg's name: the common prefix of its joint names (FR_hip_joint, FR_thigh_joint -> FR)."""
    names = []
    for i, limb in enumerate(limbs):
        prefix = _common_prefix([j.name for j in limb]) if len(limb) > 1 else re.split(r"[_\W]", limb[0].name)[0]
        names.append(identifier(prefix) or f"leg{i}")
    if len({n.upper() for n in names}) != len(names):
        names = [f"leg{i}" for i in range(len(limbs))]
    return names


def identifier(text: str) -> str:
    """``text`` as a description name (ASCII letters, digits and '_', starting with a letter, at most
    48: the loader's rule), other characters replaced by '_'; '' when no such name is left."""
    name = re.sub(r"[^A-Za-z0-9_]", "_", text).strip("_")[:48]
    return name if re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name) else ""


def _common_prefix(words: list[str]) -> str:
    prefix = words[0]
    for w in words[1:]:
        while not w.startswith(prefix):
            prefix = prefix[:-1]
    cut = max(prefix.rfind(c) for c in "_-. ")          # whole words only: LF_H of LF_HAA, LF_HFE -> LF
    return prefix[:cut] if cut > 0 else prefix


def _poses(urdf: UrdfRobot, freeze):
    """Every link's frame in the root frame at q = 0, and the moving link (or root) it is fixed to."""
    poses, body_of = {urdf.root: np.eye(4)}, {urdf.root: urdf.root}
    todo = [urdf.root]
    while todo:
        link = todo.pop()
        for j in urdf.children(link):
            moves, origin = _effective(j, freeze)
            poses[j.child] = poses[link] @ origin
            body_of[j.child] = j.child if moves else body_of[link]
            todo.append(j.child)
    return poses, body_of


def _lump(urdf: UrdfRobot, poses, body_of) -> dict[str, LumpedBody]:
    out, members = {}, {}
    for link, owner in body_of.items():   # one pass: linear in the links, however many fixed ones hang on a body
        members.setdefault(owner, []).append(link)
    for body, links in members.items():
        frame_inv = np.linalg.inv(poses[body])
        parts, merged = [], []
        for link in links:
            if link != body:
                merged.append(link)
            inertial = urdf.links[link].inertial
            if inertial is None:
                continue   # a massless link with an inertia still adds it (as Pinocchio and MuJoCo read it)
            t = frame_inv @ poses[link]
            parts.append((inertial.mass, t[:3, :3] @ inertial.com + t[:3, 3], t[:3, :3] @ inertial.inertia @ t[:3, :3].T))
        mass = sum(p[0] for p in parts)
        if mass <= 0:
            out[body] = LumpedBody(body, 0.0, np.zeros(3), np.zeros((3, 3)), tuple(sorted(merged)))
            continue
        com = sum((m * c for m, c, _ in parts), np.zeros(3)) / mass
        inertia = sum(i + m * (np.dot(c - com, c - com) * np.eye(3) - np.outer(c - com, c - com)) for m, c, i in parts)
        out[body] = LumpedBody(body, mass, com, (inertia + inertia.T) / 2, tuple(sorted(merged)))
        _check_physical(urdf, out[body])
    return out


def _check_physical(urdf: UrdfRobot, body: LumpedBody):
    """What the generated dynamics need of a rigid body: positive principal moments, triangle inequality."""
    eig = np.linalg.eigvalsh(body.inertia)
    scale = max(float(np.abs(eig).max()), 1e-300)
    merged = f" (with {', '.join(body.merged)} merged in)" if body.merged else ""
    a, b, c = sorted(eig)
    if a > 0 and c > a + b + 1e-9 * scale:
        pass   # positive moments that break the triangle inequality: said below, not "not positive definite"
    elif a <= 1e-12 * scale:
        raise DescriptionError(urdf.path, f"link[{body.link}]/inertial/inertia", f"the rigid body{merged} has principal moments "
                               f"{a:.4g}, {b:.4g}, {c:.4g} kg*m^2: not positive definite", "give the link a physical inertia (every principal moment > 0)")
    if c > a + b + 1e-9 * scale:
        raise DescriptionError(urdf.path, f"link[{body.link}]/inertial/inertia", f"the rigid body{merged} violates the triangle "
                               f"inequality ({c:.4g} > {a:.4g} + {b:.4g} kg*m^2)",
                               "no rigid body has one principal moment larger than the sum of the other two: check ixx, iyy, izz")


def _chain(urdf, name, limb, poses, body_of, bodies, foot_offset) -> LegChain:
    for j in limb:
        if bodies[j.child].mass <= 0:
            raise DescriptionError(urdf.path, f"link[{j.child}]/inertial", f"the link moved by joint {j.name!r} has no mass "
                                   "(no <inertial>, or zero mass, also after merging its fixed children)",
                                   "add <inertial> with the link's mass (> 0), centre of mass and inertia")
    last = limb[-1].child
    foot_link, offset, why = _foot(urdf, name, last, poses, body_of, foot_offset)
    foot = poses[foot_link] @ np.append(offset, 1.0)
    if np.linalg.norm(np.linalg.inv(poses[last]) @ foot - np.array([0, 0, 0, 1.0])) < 1e-9:
        raise DescriptionError(urdf.path, f"link[{last}]", f"leg {name}: the foot point found ({why}) is on the last joint's origin",
                               "give the foot point: --foot-offset X,Y,Z (m, in the last link's frame)")
    return LegChain(name, tuple(limb), tuple(bodies[j.child] for j in limb), tuple(poses[j.child] for j in limb),
                    foot[:3], foot_link, offset, why)


def _foot(urdf: UrdfRobot, leg: str, last: str, poses, body_of, foot_offset):
    """(link, offset in its frame, why): the foot link is the deepest link fixed to the last moving one
    (preferring foot/toe names); its collision sphere's centre, else its frame origin."""
    members = [link for link, owner in body_of.items() if owner == last]
    depth = {link: _depth(urdf, link, last) for link in members}
    named = [link for link in members if any(w in link.lower() for w in _FOOT_WORDS)]
    rank = lambda link: (depth[link], bool(urdf.links[link].spheres))   # noqa: E731
    foot_link = max(named or members, key=rank)   # the first in the file among equals
    ties = [link for link in (named or members) if rank(link) == rank(foot_link)]
    tie = f"; the first in the file of {len(ties)} equally deep links ({_some(ties)}): --foot-offset or edit" \
        if len(ties) > 1 else ""
    if foot_offset is not None:
        return foot_link, np.asarray(foot_offset, float), f"--foot-offset in {foot_link}'s frame"
    spheres = urdf.links[foot_link].spheres
    if spheres:
        # several spheres: the one farthest from the last joint (the toe, not a knee bumper)
        far = max(spheres, key=lambda s: np.linalg.norm((np.linalg.inv(poses[last]) @ poses[foot_link] @ np.append(s[0], 1))[:3]))
        several = f", the farthest from joint {last}'s link of its {len(spheres)} spheres" if len(spheres) > 1 else ""
        return foot_link, far[0].copy(), f"centre of {foot_link}'s collision sphere (radius {far[1]:g} m{several}){tie}"
    return foot_link, np.zeros(3), f"origin of {foot_link}'s frame (no collision sphere){tie}"


def _depth(urdf: UrdfRobot, link: str, top: str) -> int:
    n = 0
    while link != top:
        link = urdf.joint_to(link).parent
        n += 1
    return n


def _some(names) -> str:
    names = list(names)
    return ", ".join(names[:12]) + (", ..." if len(names) > 12 else "")


def parse_vector(path: Path, flag: str, text: str) -> np.ndarray:
    """'x,y,z' (m) from the command line."""
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 3 or not np.all(np.isfinite(values)):
        raise DescriptionError(path, flag, f"expected three numbers x,y,z, got {text!r}", f"write e.g. {flag} 0,0,-0.02 (m)")
    return np.array(values)
