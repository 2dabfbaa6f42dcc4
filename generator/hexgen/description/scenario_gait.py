"""The gait and standing-posture fields of a scenario (its [gait] and [body] tables beyond timing).

[gait]
  kind = "tripod" | "wave" | "ripple" | "crawl" | "custom"           [tripod]
  transfer_fraction = 0.25     share of each step (tripod) / lift slot (others) with every foot down
                               (the paper's six-support phase; six_support_fraction is the old name)
  duty_factor = 0.75           custom only: the fraction of the cycle each foot is on the ground
  phases = { LEG = 0.25, ...}  custom only: per leg name, where in the cycle (0..1) it lifts
  stability_margin = "2 cm"    least distance of the planned CoG and ZMP inside the support polygon
[body]
  stand = { "F*.HFE" = "0.8 rad", "*.KFE" = "-1.6 rad" }   standing joint angles by LEG.JOINT pattern
                               (fnmatch), overriding the description's stand angles
"""

from __future__ import annotations

GAITS = ("tripod", "wave", "ripple", "crawl", "custom")


def read_gait(rd, t: dict, number) -> dict:
    """The gait fields of the [gait] table ``t`` as Scenario keyword arguments."""
    kind = t.get("kind", "tripod")
    if kind not in GAITS:
        rd.fail("gait.kind", f"unknown gait {kind!r}", f"write one of {', '.join(GAITS)}")
    if "six_support_fraction" in t and "transfer_fraction" in t:
        rd.fail("gait.six_support_fraction", "given together with transfer_fraction (its new name)",
                "keep only transfer_fraction")
    key = "six_support_fraction" if "six_support_fraction" in t else "transfer_fraction"
    transfer_fraction = number("gait", key, 0.25 if kind == "tripod" else 0.5, 0.05, 0.95)
    phases, duty = (), None
    if kind == "custom":
        if "phases" not in t or "duty_factor" not in t:
            rd.fail("gait.phases" if "phases" not in t else "gait.duty_factor", "missing for kind = \"custom\"",
                    "give phases = { LEG = lift fraction, ... } and duty_factor = 0.75 (say)")
        if not isinstance(t["phases"], dict) or not t["phases"]:
            rd.fail("gait.phases", "expected a table leg name = lift fraction", "write phases = { LF = 0.0, RH = 0.5, ... }")
        items = []
        for leg, v in t["phases"].items():
            x = float(rd.number(v, f"gait.phases.{leg}"))
            if not 0.0 <= x < 1.0:
                rd.fail(f"gait.phases.{leg}", f"{x:g} is outside [0, 1)", "give the lift phase as a fraction of the cycle")
            items.append((str(leg), x))
        phases = tuple(items)
        duty = number("gait", "duty_factor", 0.75, 0.05, 0.99)
    else:
        for extra in ("phases", "duty_factor"):
            if extra in t:
                rd.fail(f"gait.{extra}", f"only used with kind = \"custom\" (kind is {kind!r})",
                        f"remove {extra}, or set kind = \"custom\"")
    margin = float(rd.quantity(t.get("stability_margin", "0 m"), "gait.stability_margin", "length", nonnegative=True))
    return dict(gait=kind, six_support_fraction=transfer_fraction, duty_factor=duty, phases=phases,
                stability_margin=margin)


def read_stand(rd, t: dict) -> tuple[tuple[str, float], ...]:
    """[body].stand: ((pattern, radians), ...) in file order."""
    v = t.get("stand", {})
    if not isinstance(v, dict):
        rd.fail("body.stand", "expected a table \"LEG.JOINT\" = angle", "write stand = { \"*.knee\" = \"-90 deg\" }")
    out = []
    for pattern, angle in v.items():
        if "." not in pattern:
            rd.fail(f"body.stand.{pattern}", "expected LEG.JOINT (patterns allowed)",
                    f"write \"*.{pattern}\" for that joint of every leg")
        out.append((pattern, float(rd.angle(angle, f"body.stand.{pattern}").radians)))
    return tuple(out)
