"""Read a URDF file into plain, checked numbers: the first step of `hexgen import`.

Parsing is done by yourdfpy (a maintained URDF parser: it knows the format's defaults, e.g. a
missing <origin> is the identity and a missing <axis> is x, and it never touches meshes unless asked).
This module adds what a dynamics generator needs on top: one tree with one root, no loops, and
physical inertial parameters, each problem a DescriptionError naming the file, the element and the fix.
Meshes are never loaded: `package://` paths are irrelevant to the dynamics.
"""

from __future__ import annotations

import hashlib
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import DescriptionError

MOVING = ("revolute", "continuous")


@dataclass(frozen=True)
class UrdfInertial:
    """Mass (kg), centre of mass (m) and inertia about it (kg*m^2), all in the link's frame."""
    mass: float
    com: np.ndarray
    inertia: np.ndarray


@dataclass(frozen=True)
class UrdfLink:
    name: str
    inertial: UrdfInertial | None
    spheres: tuple[tuple[np.ndarray, float], ...]   # collision spheres: (centre in the link frame, radius)


@dataclass(frozen=True)
class UrdfJoint:
    """A joint: ``origin`` is the child frame in the parent frame at q = 0 (4x4); ``axis`` a unit vector
    in the joint (= child) frame. Limits in rad, ``effort`` in N*m, ``velocity`` in rad/s (None if absent);
    ``damping`` (N*m*s/rad) and ``friction`` (N*m) from <dynamics>, 0 where absent."""
    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray
    lower: float | None
    upper: float | None
    effort: float | None
    velocity: float | None
    mimic: str | None
    damping: float = 0.0
    friction: float = 0.0


@dataclass(frozen=True)
class UrdfRobot:
    path: Path
    sha256: str
    name: str
    links: dict[str, UrdfLink]
    joints: tuple[UrdfJoint, ...]
    root: str

    def __post_init__(self):
        # indexes built once: a URDF with 10^5 fixed sensor links must not scan every joint for every link
        parent_joint, children = {}, {}
        for j in self.joints:
            parent_joint.setdefault(j.child, j)
            children.setdefault(j.parent, []).append(j)
        object.__setattr__(self, "_joint_to", parent_joint)
        object.__setattr__(self, "_children", children)

    def joint_to(self, link: str) -> UrdfJoint | None:
        """The joint whose child is ``link`` (None for the root)."""
        return self._joint_to.get(link)

    def children(self, link: str) -> list[UrdfJoint]:
        return list(self._children.get(link, ()))


def read_urdf(path: str | Path) -> UrdfRobot:
    """Parse and check a URDF file. Raises DescriptionError (file, element, fix) on any problem."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise DescriptionError(path, "(file)", f"cannot read the file: {e.strerror}", "check the path (it must be a readable URDF file)") from None
    parsed = _parse(path, raw)
    links = {link.name: _link(path, link) for link in parsed.links}
    joints = tuple(_joint(path, j, links) for j in parsed.joints)
    root = _root(path, links, joints)
    return UrdfRobot(path, hashlib.sha256(raw).hexdigest(), parsed.name or path.stem, links, joints, root)


def _parse(path: Path, raw: bytes):
    try:
        import yourdfpy
    except ModuleNotFoundError:
        raise DescriptionError(path, "(file)", "reading URDF needs the Python package yourdfpy",
                               "pip install 'hexgen[urdf]' (or: pip install yourdfpy)") from None
    from lxml import etree
    if b"<!ENTITY" in raw:   # an external entity can change the robot silently (a foot sphere dropped): never expanded
        raise DescriptionError(path, "(xml)", "the file declares XML entities (<!ENTITY ...>)",
                               "expand them into a plain URDF first (e.g. xmllint --noent FILE > robot.urdf)")
    try:
        root = etree.fromstring(raw, parser=etree.XMLParser(remove_comments=True, resolve_entities=False))
    except etree.XMLSyntaxError as e:
        raise DescriptionError(path, "(xml)", f"not well-formed XML: {e}", "fix the XML at the line given") from None
    macro = next((el for el in root.iter() if isinstance(el.tag, str) and el.tag.startswith("{http://www.ros.org/wiki/xacro}")), None)
    expression = next((v for tag in ("link", "joint") for el in root.findall(tag) for sub in el.iter()
                       for v in sub.attrib.values() if "${" in v or "$(" in v), None)
    if macro is not None or expression is not None:   # comments (removed above) and plugin text may keep such words
        found = f"<xacro:{etree.QName(macro).localname}>" if macro is not None else repr(expression)
        raise DescriptionError(path, "(xml)", f"this is a xacro file ({found}), not a URDF",
                               f"expand it first: xacro {path.name} > robot.urdf, then import robot.urdf")
    if root.tag != "robot":
        raise DescriptionError(path, "(xml)", f"the top element is <{root.tag}>, not <robot>", "pass a URDF file (<robot name=...> ... </robot>)")
    for tag in ("link", "joint"):
        seen: dict[str, int] = {}
        for i, el in enumerate(root.findall(tag)):   # top level only: <transmission> has <joint>s too
            name = el.get("name")
            if not name:
                raise DescriptionError(path, f"{tag}[{i}]", f"a <{tag}> has no name", f"give every <{tag}> a unique name attribute")
            if any(ord(c) < 32 or ord(c) == 127 for c in name):   # would break the TOML (and every message) it is written into
                raise DescriptionError(path, f"{tag}[{i}]", f"the name {name!r} has a control character (newline, tab, ...)",
                                       "use names of printable characters only")
            if name in seen:
                raise DescriptionError(path, f"{tag}[{name}]", f"two <{tag}> elements are named {name!r} (the "
                                       f"{_ordinal(seen[name] + 1)} and the {_ordinal(i + 1)} <{tag}>)",
                                       f"give each <{tag}> a unique name")
            seen[name] = i
    for el in root.findall("joint"):
        for child in ("parent", "child"):
            sub = el.find(child)
            if sub is None or not sub.get("link"):
                raise DescriptionError(path, f"joint[{el.get('name')}]", f"no <{child} link=...>", f"add <{child} link=\"...\"/> to the joint")
    try:
        # well-formed now (checked above, strictly: yourdfpy alone would recover from broken XML silently)
        return yourdfpy.URDF.load(io.BytesIO(raw), build_scene_graph=False, load_meshes=False,
                                  build_collision_scene_graph=False, load_collision_meshes=False).robot
    except (ValueError, TypeError, KeyError, AttributeError) as e:
        raise DescriptionError(path, "(xml)", f"not a valid URDF: {e}", "check the element against the URDF specification") from None


def _link(path: Path, link) -> UrdfLink:
    field = f"link[{link.name}]/inertial"
    inertial = None
    if link.inertial is not None:
        mass = _finite(path, f"{field}/mass", link.inertial.mass if link.inertial.mass is not None else 0.0)
        if mass < 0:
            raise DescriptionError(path, f"{field}/mass", f"negative mass {mass} kg", "write the link's mass in kg (> 0)")
        origin = np.asarray(link.inertial.origin if link.inertial.origin is not None else np.eye(4), float)
        inertia = np.asarray(link.inertial.inertia if link.inertial.inertia is not None else np.zeros((3, 3)), float)
        _finite(path, f"{field}/origin", origin)
        _finite(path, f"{field}/inertia", inertia)
        rot = origin[:3, :3]
        inertial = UrdfInertial(mass, origin[:3, 3].copy(), rot @ inertia @ rot.T)
        _check_inertia(path, field, inertial)
    spheres = []
    for c in link.collisions:
        g = c.geometry
        if g is not None and g.sphere is not None:
            origin = np.asarray(c.origin if c.origin is not None else np.eye(4), float)
            spheres.append((origin[:3, 3].copy(), float(g.sphere.radius)))
    return UrdfLink(link.name, inertial, tuple(spheres))


def _check_inertia(path: Path, field: str, inertial: UrdfInertial):
    """Positive semi-definite. The triangle inequality is checked on the lumped bodies (legs.py): real
    URDFs carry placeholder links (1e-6 kg, one moment) that are only meaningful merged into a body."""
    eig = np.linalg.eigvalsh(inertial.inertia)
    scale = max(float(np.abs(eig).max()), 1e-300)
    if inertial.mass > 0 and eig.min() < -1e-9 * scale:
        raise DescriptionError(path, f"{field}/inertia", f"not positive semi-definite (principal moments "
                               f"{', '.join(f'{e:.4g}' for e in eig)} kg*m^2)", "check the signs of ixy, ixz, iyz")


def _joint(path: Path, j, links: dict) -> UrdfJoint:
    field = f"joint[{j.name}]"
    for end in (j.parent, j.child):
        if end not in links:
            raise DescriptionError(path, field, f"refers to link {end!r}, which is not defined", f"add <link name=\"{end}\"> or correct the name")
    origin = _finite(path, f"{field}/origin", np.asarray(j.origin if j.origin is not None else np.eye(4), float))
    axis = _finite(path, f"{field}/axis", np.asarray(j.axis if j.axis is not None else (1.0, 0.0, 0.0), float))
    if j.type in MOVING or j.type == "prismatic":
        norm = float(np.linalg.norm(axis))
        if norm < 1e-9:
            raise DescriptionError(path, f"{field}/axis", "zero axis", "write a non-zero axis, e.g. <axis xyz=\"0 1 0\"/>")
        axis = axis / norm
    limit = j.limit
    value = lambda name: None if limit is None or getattr(limit, name) is None else _finite(path, f"{field}/limit/{name}", float(getattr(limit, name)))
    lower, upper = value("lower"), value("upper")
    if j.type == "revolute" and lower is not None and upper is not None and lower >= upper:
        raise DescriptionError(path, f"{field}/limit", f"lower {lower} is not below upper {upper}", "make lower < upper (rad)")
    mimic = j.mimic.joint if j.mimic is not None else None
    dynamics = {}
    for name in ("damping", "friction"):
        raw = getattr(j.dynamics, name, None) if j.dynamics is not None else None
        v = 0.0 if raw is None else _finite(path, f"{field}/dynamics/{name}", float(raw))
        if v < 0:
            raise DescriptionError(path, f"{field}/dynamics/{name}", f"negative {name} {v:g}",
                                   f"write the joint's {name} as a value >= 0 ({'N*m*s/rad' if name == 'damping' else 'N*m'})")
        dynamics[name] = v
    return UrdfJoint(j.name, j.type, j.parent, j.child, origin, axis, lower, upper, value("effort"), value("velocity"), mimic,
                     **dynamics)


def _root(path: Path, links: dict, joints: tuple[UrdfJoint, ...]) -> str:
    parents: dict[str, str] = {}
    for j in joints:
        if j.child in parents:
            raise DescriptionError(path, f"joint[{j.name}]", f"link {j.child!r} is the child of two joints ({parents[j.child]}, {j.name}): "
                                   "a closed kinematic loop", "hexgen needs a tree: remove one of the joints (closed loops are not supported)")
        parents[j.child] = j.name
    roots = [name for name in links if name not in parents]
    if len(roots) != 1:
        raise DescriptionError(path, "(tree)", f"{len(roots)} root links ({', '.join(roots) or 'none: the joints form a loop'})",
                               "a URDF robot is one tree: connect every link to the base by a joint")
    children: dict[str, list[str]] = {}
    for j in joints:
        children.setdefault(j.parent, []).append(j.child)
    reached, todo = {roots[0]}, [roots[0]]
    while todo:
        for child in children.get(todo.pop(), ()):
            if child not in reached:
                reached.add(child)
                todo.append(child)
    if len(reached) != len(links):
        missing = sorted(set(links) - reached)
        raise DescriptionError(path, f"link[{missing[0]}]", "not connected to the root (a kinematic loop)", "hexgen needs a tree: remove the loop")
    return roots[0]


def _finite(path: Path, field: str, value):
    if not np.all(np.isfinite(value)):
        bad = sorted({repr(float(v)) for v in np.ravel(value) if not np.isfinite(v)})
        raise DescriptionError(path, field, f"{' and '.join(bad)} where a finite number must stand",
                               "write finite numbers (no nan or inf)")
    return value


def _ordinal(k: int) -> str:
    return f"{k}{'th' if 10 <= k % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(k % 10, 'th')}"


def rotation_about(axis: np.ndarray, angle: float) -> np.ndarray:
    """4x4 rotation by ``angle`` (rad, right-handed) about the unit ``axis``."""
    x, y, z = axis
    c, s, v = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    t = np.eye(4)
    t[:3, :3] = [[c + x * x * v, x * y * v - z * s, x * z * v + y * s],
                 [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
                 [z * x * v - y * s, z * y * v + x * s, c + z * z * v]]
    return t
