"""Units of the description file, converted to SI in this one place.

Scalars are written as strings "<number> <unit>" (e.g. "0.05 m", "-90 deg", "0.1 kg");
vectors and tensors as tables with a ``unit`` key. Numbers are parsed exactly (as fractions)
so that angles like -90 deg stay exact multiples of pi/2 in the symbolic stage.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction

# unit -> (dimension, factor to SI as an exact fraction)
UNITS: dict[str, tuple[str, Fraction]] = {
    "m": ("length", Fraction(1)),
    "cm": ("length", Fraction(1, 100)),
    "mm": ("length", Fraction(1, 1000)),
    "kg": ("mass", Fraction(1)),
    "g": ("mass", Fraction(1, 1000)),
    "kg*m^2": ("inertia", Fraction(1)),
    "kg*cm^2": ("inertia", Fraction(1, 10_000)),
    "kg*mm^2": ("inertia", Fraction(1, 1_000_000)),
    "g*cm^2": ("inertia", Fraction(1, 10_000_000)),
    "deg": ("angle", Fraction(1)),  # angles are kept in degrees (exact); see Angle
    "rad": ("angle", Fraction(1)),
    "N*m": ("torque", Fraction(1)),
    "N*m*s/rad": ("viscous friction", Fraction(1)),
    "N*m*s": ("viscous friction", Fraction(1)),
    "N": ("force", Fraction(1)),
    "m/s^2": ("acceleration", Fraction(1)),
    "rad/s": ("angular_velocity", Fraction(1)),
    "m/s": ("velocity", Fraction(1)),
    "cm/s": ("velocity", Fraction(1, 100)),
    "N/m": ("stiffness", Fraction(1)),
    "N*s/m": ("damping", Fraction(1)),
    "s": ("time", Fraction(1)),
    "ms": ("time", Fraction(1, 1000)),
    "Hz": ("frequency", Fraction(1)),
    "kHz": ("frequency", Fraction(1000)),
    "1": ("dimensionless", Fraction(1)),
}

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_QUANTITY = re.compile(rf"^\s*({_NUMBER})\s*([A-Za-z][A-Za-z0-9*/^]*)\s*$")


class UnitError(ValueError):
    """Raised with a message the loader turns into a DescriptionError (it adds file and field)."""

    def __init__(self, problem: str, fix: str):
        super().__init__(problem)
        self.problem, self.fix = problem, fix


def exact_number(value) -> Fraction:
    """A TOML number (int, float or numeric string) as an exact fraction; rejects NaN/inf/bool."""
    if isinstance(value, bool):
        raise UnitError(f"expected a number, got {value!r}", "write a finite number")
    if isinstance(value, int):
        return Fraction(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise UnitError(f"{value} is not a finite number", "write a finite number")
        return Fraction(repr(value))  # the decimal the user wrote, not the binary float
    if isinstance(value, str) and re.fullmatch(_NUMBER, value.strip()):
        return bounded_fraction(value.strip())
    raise UnitError(f"expected a number, got {value!r}", "write a finite number")


# Every number of a description is below these magnitudes (SI, or as written for plain numbers):
# beyond them a float overflows in the generated C, and an exact Fraction of a huge exponent takes
# minutes to build. Dimensions with a tighter physical range are bounded in RANGES. Tiny values are
# fine (CAD writes products of inertia of 1e-20), except where a field must be positive: there a value
# below MIN_MAGNITUDE is refused, since it is 0 in practice (the loader checks that).
MAX_EXPONENT = 60
MAX_MAGNITUDE = Fraction(10) ** 12
MIN_MAGNITUDE = Fraction(1, 10 ** 15)
RANGES: dict[str, Fraction] = {
    "length": Fraction(1000), "mass": Fraction(10 ** 5), "inertia": Fraction(10 ** 5), "angle": Fraction(36000),
    "torque": Fraction(10 ** 6), "force": Fraction(10 ** 7), "acceleration": Fraction(10 ** 4),
    "angular_velocity": Fraction(10 ** 4), "time": Fraction(10 ** 5), "frequency": Fraction(10 ** 6),
    "viscous friction": Fraction(10 ** 6), "velocity": Fraction(100), "stiffness": Fraction(10 ** 7),
    "damping": Fraction(10 ** 6),
}


def bounded_fraction(text: str, dimension: str = "", unit: str = "") -> Fraction:
    """Fraction(text) for a decimal number of at most MAX_MAGNITUDE with an exponent within +-MAX_EXPONENT,
    checked before the Fraction is built, so "1e-100000000" is refused at once."""
    m = re.fullmatch(r"[+-]?(\d*)\.?(\d*)(?:[eE]([+-]?\d+))?", text)
    if m is None:
        raise UnitError(f"cannot read {text!r} as a number", "write a finite number")
    exponent_digits = (m.group(3) or "0").lstrip("+-")
    digits = len((m.group(1) + m.group(2)).lstrip("0"))
    shown = f"{text} {unit}".strip()
    if len(exponent_digits) > 4 or abs(int(m.group(3) or 0)) > MAX_EXPONENT or digits > 40:
        raise UnitError(f"{shown} is outside the supported range", _range_fix(dimension))
    value = Fraction(text)
    if abs(value) > MAX_MAGNITUDE:
        raise UnitError(f"{shown} is outside the supported range", _range_fix(dimension))
    return value


def _range_fix(dimension: str) -> str:
    if dimension in RANGES:
        unit = "deg" if dimension == "angle" else f"{_example(dimension)} (SI)"
        return f"write a magnitude of at most {float(RANGES[dimension]):g} {unit}, exponents within +-{MAX_EXPONENT}"
    return f"write a magnitude of at most 1e12, exponents within +-{MAX_EXPONENT}"


def check_range(value: Fraction, dimension: str, shown: str) -> Fraction:
    """An SI value of `dimension` within RANGES."""
    if abs(value) > RANGES.get(dimension, MAX_MAGNITUDE):
        raise UnitError(f"{shown} is outside the supported range", _range_fix(dimension))
    return value


# radians: how close (per quarter turn) a value must be to a multiple of pi/2 to be taken as exactly that
RIGHT_ANGLE_SNAP = 1e-12


class Angle:
    """An exact angle. ``degrees`` is a Fraction when written in degrees, else None; ``radians`` a float."""

    __slots__ = ("degrees", "radians")

    def __init__(self, degrees: Fraction | None, radians: float):
        self.degrees, self.radians = degrees, radians

    @classmethod
    def from_degrees(cls, deg: Fraction) -> "Angle":
        return cls(Fraction(deg), float(deg) * math.pi / 180.0)

    @classmethod
    def from_radians(cls, rad: float) -> "Angle":
        """A radian value within RIGHT_ANGLE_SNAP of a multiple of 90 deg is that multiple, exactly: "3.141592653589793
        rad" is 180 deg (so structural tests and exact zeros see the value, not how it was written)."""
        quarter = round(float(rad) / (math.pi / 2))
        if abs(float(rad) - quarter * (math.pi / 2)) <= RIGHT_ANGLE_SNAP * max(1, abs(quarter)):
            return cls.from_degrees(Fraction(90 * quarter))
        return cls(None, float(rad))

    def __repr__(self) -> str:
        return f"Angle({self.degrees} deg)" if self.degrees is not None else f"Angle({self.radians} rad)"

    def __eq__(self, other) -> bool:
        return isinstance(other, Angle) and (self.degrees, self.radians) == (other.degrees, other.radians)

    def __hash__(self) -> int:
        return hash((self.degrees, self.radians))


def parse_quantity(value, dimension: str) -> Fraction:
    """Parse "<number> <unit>" of the given dimension to an exact SI fraction.

    A bare number is refused: a unit-less mass or length is the commonest description bug.
    """
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        example = _example(dimension)
        raise UnitError(f"{value!r} has no unit", f"write it with its unit, e.g. \"{value} {example}\"")
    if not isinstance(value, str):
        raise UnitError(f"expected a string like \"1.0 {_example(dimension)}\", got {value!r}",
                        f"write \"<number> <unit>\", e.g. \"1.0 {_example(dimension)}\"")
    m = _QUANTITY.match(value)
    if not m:
        raise UnitError(f"cannot read {value!r} as \"<number> <unit>\"",
                        f"write e.g. \"1.0 {_example(dimension)}\"")
    number, unit = bounded_fraction(m.group(1), dimension, m.group(2)), m.group(2)
    return check_range(number * unit_factor(unit, dimension), dimension, value.strip())


def unit_factor(unit: str, dimension: str) -> Fraction:
    """SI factor of a unit, checking that it measures ``dimension``."""
    if unit not in UNITS:
        raise UnitError(f"unknown unit {unit!r}", f"use one of {', '.join(u for u, (d, _) in UNITS.items() if d == dimension)}")
    dim, factor = UNITS[unit]
    if dim != dimension:
        raise UnitError(f"unit {unit!r} measures {dim}, but this field is a {dimension}",
                        f"use one of {', '.join(u for u, (d, _) in UNITS.items() if d == dimension)}")
    return factor


def parse_angle(value) -> Angle:
    """Parse "<number> deg" (kept exact) or "<number> rad"."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        raise UnitError(f"{value!r} has no unit", f"write it with its unit, e.g. \"{value} deg\" or \"{value} rad\"")
    if not isinstance(value, str) or not _QUANTITY.match(value):
        raise UnitError(f"cannot read {value!r} as an angle", "write e.g. \"-90 deg\" or \"0.5 rad\"")
    m = _QUANTITY.match(value)
    number, unit = bounded_fraction(m.group(1), "angle", m.group(2)), m.group(2)
    unit_factor(unit, "angle")
    check_range(number if unit == "deg" else number * 180 / Fraction(math.pi), "angle", value.strip())
    return Angle.from_degrees(number) if unit == "deg" else Angle.from_radians(float(number))


def example_unit(dimension: str) -> str:
    """The SI unit of a dimension, as written in messages."""
    return _example(dimension)


def _example(dimension: str) -> str:
    return {"length": "m", "mass": "kg", "inertia": "kg*m^2", "angle": "deg", "torque": "N*m",
            "force": "N", "acceleration": "m/s^2", "angular_velocity": "rad/s", "time": "s", "frequency": "Hz",
            "viscous friction": "N*m*s/rad", "velocity": "m/s", "stiffness": "N/m", "damping": "N*s/m"}.get(dimension, "1")
