"""The optional ``[urdf]`` table of a description: where an imported robot came from.

It is what lets `hexgen verify` load the *original* URDF in Pinocchio and MuJoCo and map each leg's
joints to it by name. The file path is relative to the description's folder (or absolute).
"""

from __future__ import annotations

from pathlib import Path

from ..model import Leg, UrdfLeg, UrdfSource

INERTIALS = ("urdf", "identified")   # whose inertial parameters the legs have (verify compares accordingly)


def read_urdf_table(rd, value, legs: list[Leg]) -> UrdfSource:
    """``rd`` is the loader's field reader (it names the file and field in every error)."""
    t = rd.table(value, "urdf", ("file", "sha256", "base_link", "body_origin", "legs"), ("frozen", "inertials"))
    inertials = t.get("inertials", "urdf")
    if inertials not in INERTIALS:
        rd.fail("urdf.inertials", f"{inertials!r} is not one of {', '.join(INERTIALS)}",
                'write inertials = "identified" when the legs\' inertial parameters are no longer the URDF\'s')
    for key in ("file", "sha256", "base_link"):
        if not isinstance(t[key], str) or not t[key]:
            rd.fail(f"urdf.{key}", f"expected a non-empty string, got {t[key]!r}", "re-run hexgen import, or write it in quotes")
    file = Path(t["file"])
    if not file.is_absolute():
        file = Path(rd.path).resolve().parent / file
    origin = rd.vector(t["body_origin"], "urdf.body_origin", "length")
    frozen = t.get("frozen", {})
    if not isinstance(frozen, dict):
        rd.fail("urdf.frozen", "expected a table joint = \"angle\"", "write frozen = { joint_name = \"0 rad\" }")
    frozen_values = tuple((str(k), rd.angle(v, f"urdf.frozen.{k}").radians) for k, v in sorted(frozen.items()))
    legs_t = t["legs"]
    if not isinstance(legs_t, dict):
        rd.fail("urdf.legs", "expected one [urdf.legs.NAME] table per leg", "re-run hexgen import")
    by_name = {leg.name: leg for leg in legs}
    mapped = []
    for name, leg_t in legs_t.items():
        f = f"urdf.legs.{name}"
        if name not in by_name:
            rd.fail(f, f"no leg named {name!r}", f"use the names of the [[legs]] entries: {', '.join(by_name)}")
        lt = rd.table(leg_t, f, ("joints", "foot_link", "foot_offset"))
        joints = lt["joints"]
        if not isinstance(joints, list) or len(joints) != by_name[name].model.dof or not all(isinstance(j, str) and j for j in joints):
            rd.fail(f"{f}.joints", f"expected the {by_name[name].model.dof} URDF joint names of this leg, got {joints!r}",
                    "list the leg's URDF joints from the body outwards")
        if not isinstance(lt["foot_link"], str) or not lt["foot_link"]:
            rd.fail(f"{f}.foot_link", "expected a URDF link name", "write the link the foot point is fixed to")
        mapped.append((name, UrdfLeg(tuple(joints), lt["foot_link"], rd.vector(lt["foot_offset"], f"{f}.foot_offset", "length"))))
    missing = [leg.name for leg in legs if leg.name not in legs_t]
    if missing:
        rd.fail(f"urdf.legs.{missing[0]}", "missing", "every leg needs its URDF joint names: re-run hexgen import")
    return UrdfSource(str(file.resolve()), t["sha256"], t["base_link"], origin, frozen_values, tuple(mapped), inertials)
