"""Read a TOML robot description and validate it into a :class:`~hexgen.description.model.Robot`.

Every problem is reported as a DescriptionError naming the file, the dotted field and the fix.
"""

from __future__ import annotations

import math
import re
import tomllib
from fractions import Fraction
from pathlib import Path

import numpy as np

from .errors import DescriptionError
from .model import Body, Leg, Mount, Robot
from .leg_model_table import leg_model
from .urdf.source import read_urdf_table
from .units import MIN_MAGNITUDE, Angle, UnitError, check_range, example_unit, exact_number, parse_angle, parse_quantity, unit_factor

FORMAT_VERSION = 1
MAX_LEGS = 31
_ZERO = Fraction(0)


class _Reader:
    """Field-by-field reader that knows the file name and the dotted path of what it reads."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, field: str, problem: str, fix: str):
        raise DescriptionError(self.path, field, problem, fix)

    def table(self, value, field: str, required: tuple[str, ...], optional: tuple[str, ...] = ()) -> dict:
        if not isinstance(value, dict):
            self.fail(field, f"expected a table, got {type(value).__name__}", f"write [{field}] with keys {', '.join(required)}")
        unknown = sorted(set(value) - set(required) - set(optional))
        if unknown:
            allowed = ", ".join(required + optional)
            self.fail(f"{field}.{unknown[0]}" if field else unknown[0], "unknown key",
                      f"remove it or correct its spelling (allowed here: {allowed})")
        for key in required:
            if key not in value:
                self.fail(f"{field}.{key}" if field else key, "missing", f"add '{key} = ...' to [{field or 'top level'}]")
        return value

    def quantity(self, value, field: str, dimension: str, positive=False, nonnegative=False) -> Fraction:
        try:
            q = parse_quantity(value, dimension)
        except UnitError as e:
            self.fail(field, e.problem, e.fix)
        if positive and q <= 0:
            self.fail(field, f"must be positive, got {value!r}", f"write a {dimension} greater than zero")
        if positive and q < MIN_MAGNITUDE:
            self.fail(field, f"{value!r} is too small to be a positive {dimension} (below 1e-15 in SI units)",
                      f"write a {dimension} of at least 1e-15 {example_unit(dimension)}")
        if nonnegative and q < 0:
            self.fail(field, f"must not be negative, got {value!r}", f"write a {dimension} of zero or more")
        return q

    def angle(self, value, field: str) -> Angle:
        try:
            return parse_angle(value)
        except UnitError as e:
            self.fail(field, e.problem, e.fix)

    def number(self, value, field: str) -> Fraction:
        try:
            return exact_number(value)
        except UnitError as e:
            self.fail(field, e.problem, e.fix)

    def string(self, value, field: str) -> str:
        if not isinstance(value, str) or not value.strip():
            self.fail(field, f"expected a non-empty string, got {value!r}", "write a name in quotes")
        if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]{0,47}", value):
            self.fail(field, f"{value!r} is not a valid name", "use at most 48 ASCII letters, digits and '_', "
                      "starting with a letter (names become C identifiers)")
        return value

    def vector(self, value, field: str, dimension: str) -> tuple[Fraction, Fraction, Fraction]:
        t = self.table(value, field, ("unit", "xyz"))
        factor = self._unit(t["unit"], f"{field}.unit", dimension)
        xyz = t["xyz"]
        if not isinstance(xyz, list) or len(xyz) != 3:
            self.fail(f"{field}.xyz", f"expected 3 numbers, got {xyz!r}", "write xyz = [x, y, z]")
        return tuple(self.ranged(self.number(v, f"{field}.xyz[{i}]") * factor, dimension, f"{field}.xyz[{i}]", v)
                     for i, v in enumerate(xyz))

    def ranged(self, value: Fraction, dimension: str, field: str, written) -> Fraction:
        try:
            return check_range(value, dimension, f"{written!r}")
        except UnitError as e:
            self.fail(field, e.problem, e.fix)

    def inertia(self, value, field: str):
        """An inertia tensor: {unit, xx, yy, zz[, xy, xz, yz]} or {unit, matrix = 3x3}. Checked physical."""
        if not isinstance(value, dict):
            self.fail(field, "expected a table", "write { unit = \"kg*m^2\", xx = ..., yy = ..., zz = ... }")
        if "matrix" in value:
            t = self.table(value, field, ("unit", "matrix"))
            factor = self._unit(t["unit"], f"{field}.unit", "inertia")
            rows = t["matrix"]
            if not isinstance(rows, list) or len(rows) != 3 or any(not isinstance(r, list) or len(r) != 3 for r in rows):
                self.fail(f"{field}.matrix", "expected a 3x3 array", "write matrix = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]")
            m = [[self.ranged(self.number(v, f"{field}.matrix[{i}][{j}]") * factor, "inertia", f"{field}.matrix[{i}][{j}]", v)
                  for j, v in enumerate(r)] for i, r in enumerate(rows)]
            for i in range(3):
                for j in range(i + 1, 3):
                    if m[i][j] != m[j][i]:
                        self.fail(f"{field}.matrix", f"not symmetric: [{i}][{j}] = {float(m[i][j])} but [{j}][{i}] = {float(m[j][i])}",
                                  "an inertia tensor is symmetric: make the off-diagonal pairs equal")
        else:
            t = self.table(value, field, ("unit", "xx", "yy", "zz"), ("xy", "xz", "yz"))
            factor = self._unit(t["unit"], f"{field}.unit", "inertia")
            g = {k: self.ranged(self.number(t.get(k, 0), f"{field}.{k}") * factor, "inertia", f"{field}.{k}", t.get(k, 0))
                 for k in ("xx", "yy", "zz", "xy", "xz", "yz")}
            m = [[g["xx"], g["xy"], g["xz"]], [g["xy"], g["yy"], g["yz"]], [g["xz"], g["yz"], g["zz"]]]
        eig = np.linalg.eigvalsh(np.array(m, dtype=float))
        scale = max(abs(eig).max(), 1e-300)
        if eig.min() <= 1e-12 * scale:
            self.fail(field, f"not positive definite (principal moments {', '.join(f'{e:.4g}' for e in eig)} kg*m^2)",
                      "every principal moment of a rigid body is > 0; check signs of the products of inertia")
        a, b, c = sorted(eig)
        if c > a + b + 1e-9 * scale:
            self.fail(field, f"violates the triangle inequality ({c:.4g} > {a:.4g} + {b:.4g} kg*m^2)",
                      "no rigid body has one principal moment larger than the sum of the other two")
        return tuple(tuple(r) for r in m)

    def _unit(self, unit, field: str, dimension: str) -> Fraction:
        if not isinstance(unit, str):
            self.fail(field, f"expected a unit string, got {unit!r}", "write unit = \"kg*m^2\" (or another unit)")
        try:
            return unit_factor(unit, dimension)
        except UnitError as e:
            self.fail(field, e.problem, e.fix)


def load_toml_robot(path: str | Path) -> Robot:
    """Load and validate a TOML robot description. Raises DescriptionError on any problem."""
    path = Path(path)
    return load_robot_text(read_text_file(path, "a TOML robot description"), path)


def load_robot_text(text: str, path: Path) -> Robot:
    """Validate description text; ``path`` names it in errors and anchors relative paths in it."""
    rd = _Reader(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise DescriptionError(path, "(syntax)", f"not valid TOML: {e}", "fix the TOML syntax at the position given") from None

    top = rd.table(data, "", ("format", "robot", "body", "contact", "leg_models", "legs"), ("urdf",))
    if type(top["format"]) is not int or top["format"] != FORMAT_VERSION:   # true == 1 in Python: not a format
        rd.fail("format", f"unsupported format {top['format']!r}", f"write format = {FORMAT_VERSION}")
    robot_t = rd.table(top["robot"], "robot", ("name", "gravity"))
    name = rd.string(robot_t["name"], "robot.name")
    gravity = rd.quantity(robot_t["gravity"], "robot.gravity", "acceleration", positive=True)

    body_t = rd.table(top["body"], "body", ("mass", "inertia"))
    body = Body(rd.quantity(body_t["mass"], "body.mass", "mass", positive=True), rd.inertia(body_t["inertia"], "body.inertia"))

    contact_t = rd.table(top["contact"], "contact", ("friction",))
    friction = rd.number(contact_t["friction"], "contact.friction")
    if friction <= 0:
        rd.fail("contact.friction", f"must be positive, got {float(friction)}", "write the static friction coefficient mu > 0, e.g. 0.6")

    models_t = top["leg_models"]
    if not isinstance(models_t, dict) or not models_t:
        rd.fail("leg_models", "expected at least one [leg_models.NAME] table", "add [leg_models.my_leg] with joints and contact")
    models = {key: leg_model(rd, key, value) for key, value in models_t.items()}

    legs_t = top["legs"]
    if not isinstance(legs_t, list) or not legs_t:
        rd.fail("legs", "expected at least one [[legs]] entry", "add [[legs]] with name, model and mount")
    legs, seen = [], {}
    for i, leg_t in enumerate(legs_t):
        f = f"legs[{i}]"
        t = rd.table(leg_t, f, ("name", "model", "mount"), ("gait_group",))
        leg_name = rd.string(t["name"], f"{f}.name")
        if leg_name in seen:
            rd.fail(f"{f}.name", f"duplicate leg name {leg_name!r} (also legs[{seen[leg_name]}])", "give every leg a unique name")
        seen[leg_name] = i
        upper = next((k for k in seen if k.upper() == leg_name.upper() and k != leg_name), None)
        if upper is not None:
            rd.fail(f"{f}.name", f"leg name {leg_name!r} differs from legs[{seen[upper]}] {upper!r} only in case",
                    "leg names become upper-case C macros (HX_LEG_...): make them differ in more than case")
        if not isinstance(t["model"], str) or t["model"] not in models:
            rd.fail(f"{f}.model", f"unknown leg model {t['model']!r}", f"use one of: {', '.join(sorted(models))}")
        group = rd.string(t.get("gait_group", "all"), f"{f}.gait_group")
        legs.append(Leg(leg_name, models[t["model"]], _mount(rd, t["mount"], f"{f}.mount"), group))
    if len(legs) > MAX_LEGS:
        rd.fail("legs", f"{len(legs)} legs; hexgen supports at most {MAX_LEGS}",
                f"describe at most {MAX_LEGS} legs (contact masks are 32-bit unsigned integers, one bit per leg)")
    dofs = {leg.model.dof for leg in legs}
    if len(dofs) != 1:
        rd.fail("legs", f"legs have different joint counts {sorted(dofs)}", "all legs of one robot must have the same number of joints")
    used = tuple(m for k, m in models.items() if any(leg.model is m for leg in legs))
    urdf = read_urdf_table(rd, top["urdf"], legs) if "urdf" in top else None
    return Robot(name, str(path), gravity, friction, body, used, tuple(legs), urdf)


def read_text_file(path: Path, what: str) -> str:
    """A UTF-8 text file, with one-line errors for what is not one (binary, UTF-16, Latin-1, a BOM)."""
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise DescriptionError(path, "(file)", f"cannot read the file: {e.strerror}",
                               "check the path (it must be a readable file)") from None
    if raw.startswith(b"\xef\xbb\xbf"):
        raise DescriptionError(path, "(file)", "starts with a UTF-8 byte-order mark", "save it as UTF-8 without a BOM")
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise DescriptionError(path, "(file)", "is UTF-16 text", "save it as UTF-8")
    if b"\x00" in raw:
        raise DescriptionError(path, "(file)", f"is a binary file, not {what}", f"pass {what}")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise DescriptionError(path, "(file)", f"is not UTF-8 text (byte {e.start} is 0x{raw[e.start]:02x})",
                               "save it as UTF-8 (e.g. iconv -f latin1 -t utf-8)") from None


def _mount(rd: _Reader, value, field: str) -> Mount:
    """A mount is either the MDH constants {gamma, d[, b, alpha]} or a hip position {position = {unit, xyz}}."""
    if isinstance(value, dict) and "position" in value:
        t = rd.table(value, field, ("position",))
        x, y, z = rd.vector(t["position"], f"{field}.position", "length")
        if x == 0 and y == 0:
            return Mount(Angle.from_degrees(_ZERO), z, Angle.from_degrees(_ZERO), _ZERO)
        d2 = x * x + y * y
        d = _exact_sqrt(d2)
        gamma = _exact_atan2_deg(y, x)
        return Mount(gamma, z, Angle.from_degrees(_ZERO), d)
    t = rd.table(value, field, ("gamma", "d"), ("b", "alpha"))
    return Mount(rd.angle(t["gamma"], f"{field}.gamma"), rd.quantity(t.get("b", "0 m"), f"{field}.b", "length"),
                 rd.angle(t.get("alpha", "0 deg"), f"{field}.alpha"), rd.quantity(t["d"], f"{field}.d", "length", nonnegative=True))


def _exact_sqrt(x: Fraction) -> Fraction:
    n, d = math.isqrt(x.numerator), math.isqrt(x.denominator)
    if n * n == x.numerator and d * d == x.denominator:
        return Fraction(n, d)
    return Fraction(math.sqrt(float(x)))


def _exact_atan2_deg(y: Fraction, x: Fraction) -> Angle:
    """atan2 in degrees, exact on the axes and diagonals (so middle legs get exactly +-90 deg)."""
    exact = {(0, 1): 0, (1, 0): 90, (0, -1): 180, (-1, 0): -90}
    sy, sx = (y > 0) - (y < 0), (x > 0) - (x < 0)
    if (sy == 0) != (sx == 0):
        return Angle.from_degrees(Fraction(exact[(sy, sx)]))
    if abs(y) == abs(x):
        return Angle.from_degrees(Fraction({(1, 1): 45, (1, -1): 135, (-1, 1): -45, (-1, -1): -135}[(sy, sx)]))
    return Angle.from_radians(math.atan2(float(y), float(x)))
