"""A dynamic-gait scenario (TOML): a trot, pace or bound planned by the convex MPC (hx_mpc.h), driven by
piecewise velocity commands like a joystick's. `hexgen simulate ROBOT --scenario trot_a1.toml` runs it.

    format = 1
    [gait]        kind = "trot" | "pace" | "bound";  period = "0.3 s";  duty_factor = 0.5;  stand = "0.5 s"
    [[command]]   at = "0 s";  vx = "0.5 m/s";  vy = "0 m/s";  yaw_rate = "0 rad/s";  ramp = "1 s";  gait = "stand"
    [body]        stand = { "*.thigh_joint" = "0.8 rad", ... }
    [mpc]         horizon = 10; step = "30 ms"; replan = "10 ms"; weights = [13 numbers]; force_weight = 1e-5
                  mu = 0.6; pyramid_sides = 4; f_min = "5 N"; f_max = "250 N"; integral_gain = 2.0 (1/s)
                  torque_limits = true (the stance legs' joint limits as rows of the QP)
    [swing]       height = "7 cm"; kp = "500 N/m"; kd = "12 N*s/m"; capture_gain = 1.0
                  stance_width = "4 cm", stance_length = "10 cm" (footholds left/right of the centre line and
                  ahead/behind the CoM; default: under the hips -- a pace needs them narrow, a bound short)
    [control]     rate = "1 kHz"
    [terrain]     kind, amplitude, wavelength, seed (as the static scenarios)
    [simulation]  duration = "6 s"; timestep = "0.5 ms"; foot_radius = "2 cm"
    [[push]]      at = "3 s"; dv = { unit = "m/s", xyz = [0, 0.5, 0] }   (a change of the body's velocity)

A command holds from its `at` until the next one, reached from the previous command linearly over `ramp`;
gait = "stand" stops: every swing foot finishes its swing and the robot stands (the next command without it
starts the gait again). Validated into a frozen DynamicScenario; every problem is a DescriptionError naming the
file, the field and the fix.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, replace
from pathlib import Path

from .errors import DescriptionError
from .scenario import TERRAINS, SectionFields, read_scenario
from .scenario_gait import read_stand

DYNAMIC_GAITS = ("trot", "pace", "bound")
# Default state weights (roll, pitch, yaw, x, y, z, omega, v, -g): the prototype's, chosen on A1
WEIGHTS = (5.0, 5.0, 5.0, 2.0, 2.0, 50.0, 0.5, 0.5, 0.5, 10.0, 10.0, 1.0, 0.0)
MAX_DURATION = 600.0


@dataclass(frozen=True)
class Command:
    at: float                  # s, from the start of the run
    vx: float                  # m/s forward (yawed body frame)
    vy: float                  # m/s left
    yaw_rate: float            # rad/s
    ramp: float                # s, from the previous command to this one
    stand: bool                # True: stop the gait and stand


@dataclass(frozen=True)
class Push:
    at: float                  # s
    dv: tuple[float, float, float]   # m/s, world frame: the body's velocity changes by this much at once


@dataclass(frozen=True)
class DynamicScenario:
    source: str
    gait: str
    period: float
    duty_factor: float
    stand_time: float
    commands: tuple[Command, ...]
    stand: tuple
    horizon: int
    mpc_step: float
    replan: float
    weights: tuple[float, ...]
    force_weight: float
    mu_plan: float
    pyramid_sides: int
    f_min: float
    f_max: float
    swing_height: float
    swing_kp: float
    swing_kd: float
    capture_gain: float
    control_rate: float
    terrain: str
    terrain_amplitude: float
    terrain_wavelength: float
    seed: int
    duration: float
    timestep: float
    foot_radius: float
    pushes: tuple[Push, ...] = ()
    integral_gain: float = 2.0       # 1/s: the command the MPC is given gains the integral of the speed error
    torque_limits: bool = True       # the QP keeps the stance legs' torques within their limits (hx_mpc.h)
    stance_width: float | None = None   # m: footholds this far left and right of the body's centre line (None: under the hips)
    stance_length: float | None = None  # m: footholds this far ahead of and behind the CoM (None: under the hips)

    def with_overrides(self, **changes) -> "DynamicScenario":
        return replace(self, **{k: v for k, v in changes.items() if v is not None})

    def command_at(self, t: float) -> tuple[float, float, float, bool]:
        """(vx, vy, yaw_rate, stand) at time t: the command in force, ramped from the one before it."""
        prev = (0.0, 0.0, 0.0)
        now = (0.0, 0.0, 0.0, True)
        for c in self.commands:
            if c.at > t:
                break
            target = (c.vx, c.vy, c.yaw_rate)
            s = 1.0 if c.ramp <= 0 else min(1.0, (t - c.at) / c.ramp)
            now = (*(p + s * (q - p) for p, q in zip(prev, target)), c.stand)
            prev = target
        return now


_SECTIONS = {
    "gait": (("kind",), ("period", "duty_factor", "stand")),
    "body": ((), ("stand",)),
    "mpc": ((), ("horizon", "step", "replan", "weights", "force_weight", "mu", "pyramid_sides", "f_min", "f_max",
                 "integral_gain", "torque_limits")),
    "swing": ((), ("height", "kp", "kd", "capture_gain", "stance_width", "stance_length")),
    "control": ((), ("rate",)),
    "terrain": ((), ("kind", "amplitude", "wavelength", "seed")),
    "simulation": (("duration",), ("timestep", "foot_radius")),
}


def is_dynamic_scenario(path: str | Path) -> bool:
    """True when the scenario file's gait is one the MPC walks (trot, pace, bound); False for anything else,
    unreadable files included (the static loader then says what is wrong)."""
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return False
    gait = data.get("gait")
    return isinstance(gait, dict) and gait.get("kind") in DYNAMIC_GAITS


def load_dynamic_scenario(path: str | Path) -> DynamicScenario:
    path = Path(path)
    rd, data = read_scenario(path, "configs/trot_a1.toml", ("format", "gait", "command", "simulation"),
                             tuple(_SECTIONS) + ("push",))
    t = {name: rd.table(data.get(name, {}), name, req, opt) for name, (req, opt) in _SECTIONS.items()}
    fields = SectionFields(rd, t)
    f, number = fields.quantity, fields.number

    kind = t["gait"]["kind"]
    if kind not in DYNAMIC_GAITS:
        rd.fail("gait.kind", f"{kind!r} is not a dynamic gait", f"write one of {', '.join(DYNAMIC_GAITS)} (static gaits "
                "use the crawl scenarios' format, e.g. configs/crawl_a1.toml)")
    commands = _commands(rd, data["command"])
    pushes = _pushes(rd, data.get("push", []))
    weights = t["mpc"].get("weights", list(WEIGHTS))
    if not isinstance(weights, list) or len(weights) != 13:
        rd.fail("mpc.weights", f"expected 13 numbers, got {weights!r}",
                "write the weights of roll, pitch, yaw, x, y, z, the angular and linear velocities and 0 for gravity")
    weights = tuple(float(rd.number(w, f"mpc.weights[{i}]")) for i, w in enumerate(weights))
    if any(w < 0 for w in weights):
        rd.fail("mpc.weights", "a weight is negative", "write weights of zero or more")
    terrain = fields.choice("terrain", "kind", TERRAINS, "flat")
    sc = DynamicScenario(
        source=str(path), gait=kind, period=f("gait", "period", "time", 0.3, positive=True),
        duty_factor=number("gait", "duty_factor", 0.5, 0.2, 0.9),
        stand_time=f("gait", "stand", "time", 0.5, nonnegative=True), commands=commands, stand=read_stand(rd, t["body"]),
        horizon=number("mpc", "horizon", 10, 2, 10, integer=True), mpc_step=f("mpc", "step", "time", 0.03, positive=True),
        replan=f("mpc", "replan", "time", 0.01, positive=True), weights=weights,
        force_weight=number("mpc", "force_weight", 1e-5, 1e-9, 1.0), mu_plan=number("mpc", "mu", 0.6, 0.05, 5.0),
        pyramid_sides=number("mpc", "pyramid_sides", 4, 3, 8, integer=True),
        f_min=f("mpc", "f_min", "force", 5.0, nonnegative=True), f_max=f("mpc", "f_max", "force", 250.0, positive=True),
        swing_height=f("swing", "height", "length", 0.07, nonnegative=True),
        swing_kp=f("swing", "kp", "stiffness", 500.0, nonnegative=True),
        swing_kd=f("swing", "kd", "damping", 12.0, nonnegative=True),
        capture_gain=number("swing", "capture_gain", 1.0, 0.0, 5.0),
        control_rate=f("control", "rate", "frequency", 1000.0, positive=True), terrain=terrain,
        terrain_amplitude=f("terrain", "amplitude", "length", 0.01, nonnegative=True),
        terrain_wavelength=f("terrain", "wavelength", "length", 0.3, positive=True),
        seed=number("terrain", "seed", 0, 0, 2 ** 31 - 1, integer=True),
        duration=f("simulation", "duration", "time", positive=True),
        timestep=f("simulation", "timestep", "time", 0.0005, positive=True),
        foot_radius=f("simulation", "foot_radius", "length", 0.02, positive=True), pushes=pushes,
        integral_gain=number("mpc", "integral_gain", 2.0, 0.0, 50.0), torque_limits=_flag(rd, t["mpc"], "torque_limits", True),
        stance_width=f("swing", "stance_width", "length", None, nonnegative=True),
        stance_length=f("swing", "stance_length", "length", None, nonnegative=True))
    check_dynamic_scenario(sc)
    return sc


def _flag(rd, table: dict, key: str, default: bool) -> bool:
    v = table.get(key, default)
    if not isinstance(v, bool):
        rd.fail(f"mpc.{key}", f"expected true or false, got {v!r}", f"write {key} = true or {key} = false")
    return v


def _commands(rd, raw) -> tuple[Command, ...]:
    if not isinstance(raw, list) or not raw or not all(isinstance(c, dict) for c in raw):
        rd.fail("command", "expected one or more [[command]] tables", 'write [[command]] with at = "0 s" and vx = "0.5 m/s"')
    out = []
    for i, c in enumerate(raw):
        field = f"command[{i}]"
        rd.table(c, field, ("at",), ("vx", "vy", "yaw_rate", "ramp", "gait"))
        gait = c.get("gait", "")
        if gait not in ("", "stand"):
            rd.fail(f"{field}.gait", f"unknown value {gait!r}", 'write gait = "stand" to stop, or leave it out')

        def q(key, dim, default, nonnegative=False):
            if key not in c:
                return default
            return float(rd.quantity(c[key], f"{field}.{key}", dim, nonnegative=nonnegative))
        out.append(Command(q("at", "time", 0.0, nonnegative=True), q("vx", "velocity", 0.0), q("vy", "velocity", 0.0),
                           q("yaw_rate", "angular_velocity", 0.0), q("ramp", "time", 0.0, nonnegative=True), gait == "stand"))
    for i in range(1, len(out)):
        if out[i].at <= out[i - 1].at:
            rd.fail(f"command[{i}].at", f"{out[i].at:g} s does not come after command[{i - 1}]'s {out[i - 1].at:g} s",
                    "list the commands in time order")
    return tuple(out)


def _pushes(rd, raw) -> tuple[Push, ...]:
    if not isinstance(raw, list) or not all(isinstance(p, dict) for p in raw):
        rd.fail("push", "expected [[push]] tables", 'write [[push]] with at = "3 s" and dv = { unit = "m/s", xyz = [0, 0.5, 0] }')
    out = []
    for i, p in enumerate(raw):
        field = f"push[{i}]"
        rd.table(p, field, ("at", "dv"))
        dv = rd.table(p["dv"], f"{field}.dv", ("unit", "xyz"))
        factor = float(rd._unit(dv["unit"], f"{field}.dv.unit", "velocity"))
        if not isinstance(dv["xyz"], list) or len(dv["xyz"]) != 3:
            rd.fail(f"{field}.dv.xyz", f"expected 3 numbers, got {dv['xyz']!r}", "write xyz = [dvx, dvy, dvz]")
        out.append(Push(float(rd.quantity(p["at"], f"{field}.at", "time", nonnegative=True)),
                        tuple(float(rd.number(v, f"{field}.dv.xyz[{k}]")) * factor for k, v in enumerate(dv["xyz"]))))
    return tuple(out)


def check_dynamic_scenario(sc: DynamicScenario) -> None:
    """Range and cross-field checks, on the file's values and again after command-line overrides."""
    def fail(field, problem, fix):
        raise DescriptionError(sc.source, field, problem, fix)
    if not (math.isfinite(sc.duration) and 0 < sc.duration <= MAX_DURATION):
        fail("simulation.duration", f"{sc.duration!r} s is outside (0, {MAX_DURATION:g}] s",
             f"give a duration up to {MAX_DURATION:g} s (--duration on the command line too)")
    if isinstance(sc.seed, bool) or not isinstance(sc.seed, int) or not 0 <= sc.seed <= 2 ** 31 - 1:
        fail("terrain.seed", f"{sc.seed!r} is outside [0, 2^31 - 1]", "use a whole number from 0 to 2147483647 (--seed too)")
    if not sc.f_max > sc.f_min:
        fail("mpc.f_max", f"{sc.f_max:g} N is not above f_min = {sc.f_min:g} N", "give an f_max above f_min")
    period = 1.0 / sc.control_rate
    steps, periods = period / sc.timestep, sc.replan / period
    if steps < 1 - 1e-9 or abs(steps - round(steps)) > 1e-6:
        fail("simulation.timestep", f"{sc.timestep:g} s does not divide the control period {period:g} s",
             "pick a timestep that divides 1 / control.rate, e.g. 0.5 ms at 1 kHz")
    if periods < 1 - 1e-9 or abs(periods - round(periods)) > 1e-6:
        fail("mpc.replan", f"{sc.replan:g} s is not a whole number of control periods ({period:g} s)",
             "give a replan that is a multiple of 1 / control.rate, e.g. 10 ms at 1 kHz")
    if sc.duration / sc.timestep > 2_000_000:
        fail("simulation.timestep", f"{sc.duration / sc.timestep:.3g} steps (limit 2e6)", "use a longer timestep or a shorter duration")
    if sc.terrain != "flat" and sc.terrain_wavelength < 0.02:
        fail("terrain.wavelength", f"{sc.terrain_wavelength:g} m is below 0.02 m", "use a wavelength of at least 2 cm")
