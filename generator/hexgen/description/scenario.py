"""A walking scenario (TOML): path, gait timing, gains, force distribution settings, terrain, plant.

Validated on load into a frozen :class:`Scenario` (floats in SI units); every problem is a
DescriptionError naming the file, the field and the fix, like the robot description.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, replace
from pathlib import Path

from .errors import DescriptionError
from .loader import _Reader, read_text_file
from .scenario_gait import read_gait, read_stand

TERRAINS = ("flat", "uneven", "steps", "step")
TRANSFERS = ("cosine", "linear")


@dataclass(frozen=True)
class Scenario:
    """Everything a closed-loop run needs beyond the robot. World frame: z up, origin at the start."""
    source: str
    start: tuple[float, float]            # body CoG start in the ground plane (m)
    end: tuple[float, float]              # body CoG end (m); the paper's case lies on Y = 3X
    duration: float                       # s; the whole crawl, zero velocity at both ends
    cycles: int                           # gait cycles (each: two steps, one per tripod)
    six_support_fraction: float           # gait.transfer_fraction: share of every step / slot with all feet down
    transfer: str                         # s(t) shape: "cosine" or "linear"
    step_height: float                    # m, cycloid apex above the higher of the two footholds
    body_height: float                    # m, CoG above the mean height of the footholds
    control_rate: float                   # Hz
    natural_frequency: float              # rad/s, omega_n of Eq. 36 (swing legs)
    stance_natural_frequency: float       # rad/s, omega_n for supporting legs (they carry the body)
    damping_ratio: float                  # xi of Eq. 36
    mu_plan: float                        # friction coefficient the force distribution plans with
    pyramid_sides: int
    f_min: float                          # N, least normal force on a supporting foot
    terrain: str                          # flat, uneven (smooth height field), steps (tiles) or step (one, across the path)
    terrain_amplitude: float              # m, peak height of the bumps / tiles
    terrain_wavelength: float             # m, bump size / tile edge
    seed: int
    timestep: float                       # s, MuJoCo step (and the model plant's substep)
    foot_radius: float                    # m, sphere at the contact point in the MuJoCo model
    initial_joint_error: float            # rad, largest initial joint error (model plant, seeded)
    mass_mismatch: float                  # relative error of the plant's link and body masses (model plant)
    length_mismatch: float                # relative error of the plant's link lengths (model plant)
    max_tilt: float                       # rad, the run stops as "fallen" beyond this body tilt
    gait: str = "tripod"                  # tripod, wave, ripple, crawl or custom (scenario_gait.py)
    duty_factor: float | None = None      # custom gaits: share of the cycle on the ground
    phases: tuple = ()                    # custom gaits: ((leg name, lift fraction), ...)
    stability_margin: float = 0.0         # m, least planned CoG / ZMP distance inside the support polygon
    stand: tuple = ()                     # (("LEG.JOINT" pattern, rad), ...) standing posture overrides
    yaw: float = 0.0                      # rad, the body's heading change from start to end (about world z)
    posture_natural_frequency: float = 10.0   # rad/s, null-space pull to the stand posture (legs of > 3 joints)

    @property
    def kp_kv(self) -> tuple[float, float, float, float]:
        """(kp, kv) for swing and stance legs: kp = omega_n^2, kv = 2 xi omega_n (paper Sec. 5.1)."""
        w, ws, xi = self.natural_frequency, self.stance_natural_frequency, self.damping_ratio
        return w * w, 2 * xi * w, ws * ws, 2 * xi * ws

    def with_overrides(self, **changes) -> "Scenario":
        return replace(self, **{k: v for k, v in changes.items() if v is not None})


_SECTIONS = {
    "path": (("start", "end"), ("yaw",)),
    "gait": (("duration", "cycles"), ("six_support_fraction", "transfer", "step_height", "kind", "transfer_fraction",
                                      "duty_factor", "phases", "stability_margin")),
    "body": (("height",), ("stand",)),
    "control": (("rate", "natural_frequency", "damping_ratio"), ("stance_natural_frequency", "posture_natural_frequency")),
    "force_distribution": (("mu",), ("pyramid_sides", "f_min")),
    "terrain": (("kind",), ("amplitude", "wavelength", "seed")),
    "simulation": (("timestep",), ("foot_radius", "initial_joint_error", "mass_mismatch", "length_mismatch", "max_tilt")),
}


class SectionFields:
    """The typed values of a scenario's section tables t (name -> dict), each error naming its field."""

    def __init__(self, rd: _Reader, t: dict):
        self.rd, self.t = rd, t

    def quantity(self, section, key, dim, default=None, positive=False, nonnegative=False):
        """A float in SI units of `dim`, or default when the key is absent."""
        if key not in self.t[section]:
            return default
        return float(self.rd.quantity(self.t[section][key], f"{section}.{key}", dim, positive=positive,
                                      nonnegative=nonnegative))

    def number(self, section, key, default, lo=None, hi=None, integer=False):
        """A plain number within [lo, hi] (either bound may be None); a whole one with `integer`."""
        field = f"{section}.{key}"
        v = self.t[section].get(key, default)
        if integer and (isinstance(v, bool) or not isinstance(v, int)):
            self.rd.fail(field, f"expected a whole number, got {v!r}", f"write {key} = {default}")
        x = float(self.rd.number(v, field))
        if (lo is not None and x < lo) or (hi is not None and x > hi):
            self.rd.fail(field, f"{x:g} is outside [{lo:g}, {hi:g}]", f"write a value between {lo:g} and {hi:g}")
        return int(x) if integer else x

    def choice(self, section, key, options, default):
        v = self.t[section].get(key, default)
        if v not in options:
            self.rd.fail(f"{section}.{key}", f"unknown value {v!r}", f"write one of {', '.join(options)}")
        return v


def read_scenario(path: Path, example: str, required: tuple, optional: tuple) -> tuple[_Reader, dict]:
    """(reader, data) of a scenario TOML file: read, parsed, its top-level keys checked and format = 1."""
    rd = _Reader(path)
    text = read_text_file(path, f"a scenario TOML file (e.g. {example})")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        rd.fail("(file)", f"not valid TOML: {e}", "fix the TOML syntax at the position given")
    rd.table(data, "", required, optional)
    if type(data["format"]) is not int or data["format"] != 1:
        rd.fail("format", f"unsupported format {data['format']!r}", "write format = 1")
    return rd, data


def load_scenario(path: str | Path) -> Scenario:
    path = Path(path)
    rd, data = read_scenario(path, "configs/crawl_paper.toml", ("format",) + tuple(_SECTIONS), ())
    t = {name: rd.table(data[name], name, req, opt) for name, (req, opt) in _SECTIONS.items()}
    fields = SectionFields(rd, t)
    f, number, choice = fields.quantity, fields.number, fields.choice

    def point(key):
        v = t["path"][key]
        tab = rd.table(v, f"path.{key}", ("unit", "xy"))
        factor = float(rd._unit(tab["unit"], f"path.{key}.unit", "length"))
        if not isinstance(tab["xy"], list) or len(tab["xy"]) != 2:
            rd.fail(f"path.{key}.xy", f"expected 2 numbers, got {tab['xy']!r}", "write xy = [x, y]")
        return tuple(float(rd.number(c, f"path.{key}.xy[{i}]")) * factor for i, c in enumerate(tab["xy"]))

    omega = f("control", "natural_frequency", "angular_velocity", positive=True)
    sc = Scenario(
        source=str(path), start=point("start"), end=point("end"),
        yaw=float(rd.angle(t["path"].get("yaw", "0 deg"), "path.yaw").radians),
        duration=f("gait", "duration", "time", positive=True), cycles=number("gait", "cycles", 2, 1, 100, integer=True),
        **read_gait(rd, t["gait"], number), stand=read_stand(rd, t["body"]),
        transfer=choice("gait", "transfer", TRANSFERS, "cosine"),
        step_height=f("gait", "step_height", "length", 0.05, nonnegative=True),
        body_height=f("body", "height", "length", positive=True),
        control_rate=f("control", "rate", "frequency", positive=True),
        natural_frequency=omega,
        stance_natural_frequency=f("control", "stance_natural_frequency", "angular_velocity", omega, positive=True),
        damping_ratio=number("control", "damping_ratio", 1.0, 0.1, 10.0),
        posture_natural_frequency=f("control", "posture_natural_frequency", "angular_velocity", 10.0, nonnegative=True),
        mu_plan=number("force_distribution", "mu", 0.5, 0.01, 10.0),
        pyramid_sides=number("force_distribution", "pyramid_sides", 4, 3, 8, integer=True),
        f_min=f("force_distribution", "f_min", "force", 0.0, nonnegative=True),
        terrain=choice("terrain", "kind", TERRAINS, "flat"),
        terrain_amplitude=f("terrain", "amplitude", "length", 0.01, nonnegative=True),
        terrain_wavelength=f("terrain", "wavelength", "length", 0.3, positive=True),
        seed=number("terrain", "seed", 0, 0, 2**31 - 1, integer=True),
        timestep=f("simulation", "timestep", "time", positive=True),
        foot_radius=f("simulation", "foot_radius", "length", 0.01, positive=True),
        initial_joint_error=float(rd.angle(t["simulation"].get("initial_joint_error", "0 deg"),
                                           "simulation.initial_joint_error").radians),
        mass_mismatch=number("simulation", "mass_mismatch", 0.0, -0.5, 0.5),
        length_mismatch=number("simulation", "length_mismatch", 0.0, -0.2, 0.2),
        max_tilt=float(rd.angle(t["simulation"].get("max_tilt", "30 deg"), "simulation.max_tilt").radians),
    )
    check_scenario(sc)
    return sc


# Sizes a scenario may ask for: beyond them a run takes hours or the terrain millions of bumps.
MAX_DURATION = 600.0          # s
MAX_STEPS = 2_000_000         # simulation timesteps in one run
MIN_WAVELENGTH = 0.02         # m
MAX_PATH = 100.0              # m


def check_scenario(sc: Scenario) -> None:
    """Range and cross-field checks, run on the file's values and again after command-line overrides."""
    def fail(field, problem, fix):
        raise DescriptionError(sc.source, field, problem, fix)
    if not (isinstance(sc.duration, float) and math.isfinite(sc.duration) and 0 < sc.duration <= MAX_DURATION):
        fail("gait.duration", f"{sc.duration!r} s is outside (0, {MAX_DURATION:g}] s",
             f"give a duration between a few seconds and {MAX_DURATION:g} s (--duration on the command line too)")
    if isinstance(sc.seed, bool) or not isinstance(sc.seed, int) or not 0 <= sc.seed <= 2**31 - 1:
        fail("terrain.seed", f"{sc.seed!r} is outside [0, 2^31 - 1]", "use a whole number from 0 to 2147483647 (--seed too)")
    if not 0 < sc.max_tilt <= math.pi / 2:
        fail("simulation.max_tilt", f"{math.degrees(sc.max_tilt):g} deg is outside (0, 90] deg",
             'give the tilt beyond which the body counts as fallen, e.g. "30 deg"')
    if not 0 <= sc.initial_joint_error <= math.radians(10):
        fail("simulation.initial_joint_error", f"{math.degrees(sc.initial_joint_error):g} deg is outside [0, 10] deg",
             'give the largest initial joint error of the model plant, e.g. "2 deg"')
    if sc.duration / sc.timestep > MAX_STEPS:
        fail("simulation.timestep", f"{sc.duration:g} s at {sc.timestep:g} s steps is {sc.duration / sc.timestep:.3g} steps "
             f"(limit {MAX_STEPS:g})", "use a longer timestep or a shorter duration")
    if sc.terrain != "flat" and sc.terrain_wavelength < MIN_WAVELENGTH:
        fail("terrain.wavelength", f"{sc.terrain_wavelength:g} m is below {MIN_WAVELENGTH:g} m",
             f"use a wavelength of at least {MIN_WAVELENGTH * 100:g} cm (finer terrain than a foot is noise)")
    length = math.hypot(sc.end[0] - sc.start[0], sc.end[1] - sc.start[1])
    if not length > 0:
        fail("path.end", "the end equals the start", "make path.end differ from path.start (the crawl needs a direction)")
    if not abs(sc.yaw) <= math.pi:
        fail("path.yaw", f"{math.degrees(sc.yaw):g} deg is more than half a turn", "turn by at most 180 deg in one run")
    if length > MAX_PATH:
        fail("path.end", f"the path is {length:g} m long (limit {MAX_PATH:g} m)", "plan a shorter crawl")
    period = 1.0 / sc.control_rate
    if sc.timestep > period * (1 + 1e-9):
        fail("simulation.timestep", f"{sc.timestep:g} s is longer than the control period {period:g} s",
             "use a timestep no longer than 1 / control.rate")
    ratio = period / sc.timestep
    if abs(ratio - round(ratio)) > 1e-6:
        fail("simulation.timestep", f"the control period {period:g} s is not a whole number of timesteps",
             "pick a timestep that divides 1 / control.rate, e.g. 0.5 ms at 1 kHz")
    nyquist = math.pi * sc.control_rate
    for key, w in (("natural_frequency", sc.natural_frequency), ("stance_natural_frequency", sc.stance_natural_frequency),
                   ("posture_natural_frequency", sc.posture_natural_frequency)):
        if w > 0.2 * nyquist:
            fail(f"control.{key}", f"{w:g} rad/s is too fast for a {sc.control_rate:g} Hz loop",
                 f"keep omega_n below {0.2 * nyquist:.0f} rad/s (a fifth of the loop's Nyquist frequency)")
    step = sc.duration / (2 * sc.cycles)
    if sc.gait == "tripod" and step * (1 - sc.six_support_fraction) < 5 * period:   # other gaits: setup.make_schedule
        fail("gait.duration", f"a swing of {step * (1 - sc.six_support_fraction):g} s is too short",
             "give each step at least a few control periods: longer duration or fewer cycles")
