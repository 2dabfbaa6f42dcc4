"""The operational-space plan: body path, footholds and swing-foot trajectories, sampled at any time.

Body: a straight line from start to end in the ground plane with a minimum-jerk profile over the whole
run (zero velocity and acceleration at both ends), plus, for the phase-table gaits, the sway that keeps
CoG and ZMP inside the support polygon (control/stability.py); its height follows the terrain as the
mean foothold height plus the configured body height, blended with minimum jerk between step
boundaries. The body stays level; its yaw turns from 0 to ``yaw`` with the same minimum-jerk profile
as the path (a turn while walking: the path's ends fix where the CoG goes, the yaw where it faces).
Footholds: where the body will be halfway through the foot's coming stance, plus the foot's nominal
offset (its standing position in the body frame, turned by the body's yaw then), moved by ``place`` if
given (e.g. off a step's edge), at the terrain height (+ the foot radius: positions
are those of the foot sphere's centre). Swing: a cycloid from foothold to foothold with the step
height above the line joining them. Support feet stay where they landed (world frame).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .gait import GaitSchedule, Phase
from .stability import convex_hull, loaded_legs, margin, plan_sway, zmp
from .trajectory import cycloid, min_jerk, quintic_blend


@dataclass(frozen=True)
class Reference:
    """What the controller tracks at one instant (world frame unless said otherwise)."""
    t: float
    phase: Phase
    transfer: float                 # s(t) for the leaving tripod
    body_p: np.ndarray              # (3,) CoG position (m)
    body_v: np.ndarray              # (3,) (m/s)
    body_a: np.ndarray              # (3,) (m/s^2)
    foot_p: np.ndarray              # (L, 3) foot positions (m)
    foot_v: np.ndarray              # (L, 3)
    foot_a: np.ndarray              # (L, 3)
    body_yaw: tuple = (0.0, 0.0, 0.0)   # (yaw (rad, about world z), its rate (rad/s), its acceleration (rad/s^2))

    def in_body(self):
        """(x_d, xd_d, xdd_d), flat leg-major: foot minus body in the planned body frame (level, turned by the
        yaw), and the first two time derivatives of those body-frame coordinates (what the legs track)."""
        psi, w, dw = self.body_yaw
        R = yaw_matrix(psi)
        r = (self.foot_p - self.body_p) @ R
        v = (self.foot_v - self.body_v) @ R - _z_cross(w, r)
        a = (self.foot_a - self.body_a) @ R - 2 * _z_cross(w, v) - _z_cross(dw, r) - _z_cross(w, _z_cross(w, r))
        return r.reshape(-1), v.reshape(-1), a.reshape(-1)


def _z_cross(w: float, r: np.ndarray) -> np.ndarray:
    """(0, 0, w) x r for every row of r (L, 3): (-w r_y, w r_x, 0)."""
    out = np.zeros_like(r)
    out[:, 0], out[:, 1] = -w * r[:, 1], w * r[:, 0]
    return out


def yaw_matrix(psi: float) -> np.ndarray:
    """Rotation about world z by psi (rad): body -> world for a level body."""
    c, s = np.cos(psi), np.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class Plan:
    def __init__(self, schedule: GaitSchedule, start, end, body_height: float, step_height: float,
                 nominal: np.ndarray, height: Callable[[float, float], float], foot_radius: float,
                 sway_margin: float | None = None, gravity: float = 9.81, com_offset=None, yaw: float = 0.0,
                 place: Callable[[float, float], tuple[float, float]] | None = None):
        self.schedule = schedule
        self.place = place   # (x, y) -> the foothold actually chosen near it (e.g. away from step edges)
        self.yaw_total = float(yaw)
        self.start = np.array([start[0], start[1]], dtype=float)
        self.end = np.array([end[0], end[1]], dtype=float)
        self.duration = schedule.duration
        self.body_height, self.step_height = body_height, step_height
        self.nominal = np.asarray(nominal, dtype=float)[:, :2]
        self.num_legs = len(self.nominal)
        self.height, self.foot_radius = height, foot_radius
        # per leg: stance intervals and their footholds (world, sphere centre)
        self.stances = [schedule.stance_intervals(j) for j in range(self.num_legs)]
        self.footholds = [[self._foothold(j, t0, t1) for (t0, t1) in self.stances[j]] for j in range(self.num_legs)]
        self.knots = list(schedule.knots)
        self.knot_z = [body_height + float(np.mean([self._holding(j, t)[2] for j in range(self.num_legs)]))
                       for t in self.knots]
        self.gravity = gravity
        # whole-robot CoG minus the platform's, body frame, from the feet in the body frame (None: legs massless)
        self.com_offset = com_offset
        self.sway = None
        if sway_margin is not None:
            self.sway = plan_sway(schedule.phases, self._centre, lambda j, t: self._holding(j, t)[:2], sway_margin,
                                  body_height, gravity)

    def _legs_offset(self, t: float, body_xy) -> np.ndarray:
        if self.com_offset is None:
            return np.zeros(2)
        z = self.body(t)[0][2]
        R = yaw_matrix(self.yaw(t)[0])
        feet = (np.array([self.foot(j, t)[0] for j in range(self.num_legs)]) - np.array([body_xy[0], body_xy[1], z])) @ R
        return (R @ np.asarray(self.com_offset(feet.reshape(-1)), float))[:2]

    def _centre(self, t: float, d):
        """(whole-robot CoG xy without the sway d itself, with the legs placed as under sway d; body acceleration)."""
        p, _, a = self.nominal_xy(t)
        return p + self._legs_offset(t, p + d), np.append(a, 0.0)

    def body_xy(self, t: float):
        p, v, a = self.nominal_xy(t)
        if self.sway is not None:
            d, dd, ddd = self.sway(t)
            p, v, a = p + d, v + dd, a + ddd
        return p, v, a

    def stability(self, t: float) -> tuple[float, float]:
        """(CoG margin, ZMP margin) in m of the planned whole-robot CoG at t against the polygon of its loaded feet."""
        phase = self.schedule.phase_at(t)
        hull = convex_hull([self._holding(j, t)[:2] for j in loaded_legs(phase)])
        p, _, a = self.body(t)
        c = p[:2] + self._legs_offset(t, p)
        return margin(c, hull), margin(zmp(c, a, self.body_height, self.gravity), hull)

    def nominal_xy(self, t: float):
        s, ds, dds = min_jerk(t / self.duration)
        d = self.end - self.start
        T = self.duration
        return self.start + d * s, d * ds / T, d * dds / (T * T)

    def yaw(self, t: float) -> tuple[float, float, float]:
        """(yaw (rad), rate (rad/s), acceleration (rad/s^2)) of the body at t."""
        s, ds, dds = min_jerk(t / self.duration)
        T = self.duration
        return self.yaw_total * s, self.yaw_total * ds / T, self.yaw_total * dds / (T * T)

    def _foothold(self, leg: int, t0: float, t1: float) -> np.ndarray:
        tm = 0.0 if t0 == 0.0 else 0.5 * (t0 + t1)
        xy = self.nominal_xy(tm)[0] + yaw_matrix(self.yaw(tm)[0])[:2, :2] @ self.nominal[leg]
        if self.place is not None:
            xy = self.place(float(xy[0]), float(xy[1]))
        return np.array([xy[0], xy[1], self.height(xy[0], xy[1]) + self.foot_radius])

    def _holding(self, leg: int, t: float) -> np.ndarray:
        """The foothold a leg stands on at t (the next one if it is in the air)."""
        for (t0, t1), p in zip(self.stances[leg], self.footholds[leg]):
            if t < t1 or t1 >= self.duration:
                return p
        return self.footholds[leg][-1]

    def body(self, t: float):
        p, v, a = self.body_xy(t)
        k = min(max(int(np.searchsorted(self.knots, t, side="right")) - 1, 0), len(self.knots) - 2)
        z, dz, ddz = quintic_blend(t, self.knots[k], self.knots[k + 1], self.knot_z[k], self.knot_z[k + 1])
        return np.array([p[0], p[1], z]), np.array([v[0], v[1], dz]), np.array([a[0], a[1], ddz])

    def foot(self, leg: int, t: float):
        zero = np.zeros(3)
        stances, holds = self.stances[leg], self.footholds[leg]
        for k, ((t0, t1), p) in enumerate(zip(stances, holds)):
            if t < t0:   # in the air between stance k-1 and stance k
                a, b = holds[k - 1], p
                T = t0 - stances[k - 1][1]
                phi, dphi, ddphi, lift, dlift, ddlift = cycloid((t - stances[k - 1][1]) / T)
                d = b - a
                up = np.array([0.0, 0.0, self.step_height])
                return (a + d * phi + up * lift, (d * dphi + up * dlift) / T, (d * ddphi + up * ddlift) / (T * T))
            if t <= t1 or k == len(stances) - 1:
                return p.copy(), zero, zero
        return holds[-1].copy(), zero, zero

    def at(self, t: float) -> Reference:
        phase = self.schedule.phase_at(t)
        bp, bv, ba = self.body(t)
        feet = [self.foot(j, t) for j in range(self.num_legs)]
        return Reference(t, phase, self.schedule.transfer(t, phase), bp, bv, ba,
                         np.array([f[0] for f in feet]), np.array([f[1] for f in feet]), np.array([f[2] for f in feet]),
                         self.yaw(t))
