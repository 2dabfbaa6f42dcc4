"""What the walking tests share: scenarios from configs/, torque limits from the description and from
the original URDF, and the issue's targets computed from a MuJoCo log with the tests' own code."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from lxml import etree

from hexgen.description.scenario import load_scenario

from conftest import CONFIGS


def scenario_of(name, **changes):
    return replace(load_scenario(CONFIGS / name), **changes)


def tau_max_of(robot):
    return np.array([float(jt.torque_max) for leg in robot.legs for jt in leg.model.joints])


def urdf_efforts(robot):
    """Effort limits read straight from the original URDF by joint name."""
    root = etree.parse(robot.urdf.file).getroot()
    effort = {j.get("name"): float(j.find("limit").get("effort")) for j in root.findall("joint") if j.find("limit") is not None}
    return np.array([effort[name] for leg in robot.legs for name in robot.urdf.leg(leg.name).joints])


def walk_figures(result, robot, sc):
    """The issue's targets from the MuJoCo log, computed here."""
    log = result.log
    t = log["t"]
    start, end = np.array(sc.start), np.array(sc.end)
    u = (end - start) / np.linalg.norm(end - start)
    normal = np.array([-u[1], u[0]])
    lateral = (log["body_p"][:, :2] - log["body_p_d"][:, :2]) @ normal
    slips, dz, ref = [], [], []
    period = 1.0 / sc.control_rate
    for j, stances in enumerate(result.info["stances"]):
        for (t0, t1) in stances:
            idx = np.nonzero((t >= t0 + (0.05 if t0 > 0 else 0)) & (t < t1))[0]
            if len(idx) == 0:
                continue
            slid = np.cumsum(log["sliding_v"][idx, j, :2], axis=0) * period
            slips.append(np.linalg.norm(slid, axis=1).max())
            dz.append(log["f_meas"][idx, j, 2] - log["f_plan"][idx, j, 2])
            ref.append(log["f_plan"][idx, j, 2])
    dz, ref = np.concatenate(dz), np.concatenate(ref)
    return dict(cross_track=float(np.sqrt(np.mean(lateral ** 2))), slip=float(max(slips)),
                force=float(np.sqrt(np.mean(dz ** 2)) / np.sqrt(np.mean(ref ** 2))),
                peak=np.abs(log["tau"]).max(axis=0), tilt=float(np.degrees(np.arccos(log["body_R"][:, 2, 2].min()))))
