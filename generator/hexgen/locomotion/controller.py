"""One control period of the MPC walk: the plan re-made every `replan` by the generated hx_mpc_* C, the legs
driven by hx_mpc_legs_step. What stays in Python is the bookkeeping between periods (the lift-off points, the
footholds, the last plan), a few small arrays.

The plan's inputs each replan:
  x0      the measured single-rigid-body state: Z-Y-X Euler angles of the body, the CoM (the body origin plus
          R com), the world angular velocity, the CoM velocity, -g;
  x_ref   hx_mpc_reference of the command (yaw and position from x0, the commanded CoM height);
  stance  the contact schedule over the horizon (ContactSchedule.plan);
  torques (with [mpc] torque_limits) each leg's Jacobian in world axes at the measured posture and its own
          torque (weight and motion, no foot force): the QP keeps tau_offset - J^T f within the limits;
  feet    per step, each stance foot relative to the reference CoM of that step: where it stands now if it
          stays down from now to that step, else its foothold (hx_mpc_foothold: under the hip at mid-stance,
          plus the capture-point term), on the ground.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .gait import Gait, quadruped_gait
from .schedule import ContactSchedule, gait_intervals

HX_OK = 0


def euler_zyx(R) -> np.ndarray:
    """(roll, pitch, yaw) of a body -> world rotation R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return np.array([math.atan2(R[2, 1], R[2, 2]), -math.asin(max(-1.0, min(1.0, R[2, 0]))), math.atan2(R[1, 0], R[0, 0])])


def dynamic_gait(kind: str, feet_body, groups, period: float, duty: float) -> Gait:
    """The gait of `kind` for this robot: a quadruped's trot, pace or bound by where its feet stand; a hexapod's
    "trot" is its tripod (the description's two gait groups half a period apart)."""
    feet = np.asarray(feet_body, float).reshape(-1, 3)
    if len(feet) == 4:
        return quadruped_gait(kind, feet, period, duty)
    if kind != "trot" or groups is None:
        raise ValueError(f"a {len(feet)}-legged robot trots with its two tripods only (gait.kind = \"trot\")")
    offsets = [0.0 if j in groups[0] else 0.5 for j in range(len(feet))]
    return Gait("tripod", period, duty, tuple(offsets))


@dataclass
class Plan:
    status: int
    f_world: np.ndarray        # (L, 3) the first step's forces
    horizon: np.ndarray        # (N, L, 3)
    stance: np.ndarray         # (N, L)
    iterations: int


class MpcController:
    """srb: (mass, com (body frame, from the body origin), inertia) at the stand posture; feet_body: the stand
    posture's feet (body frame, the description's contact points); height: the body origin's stand height
    above the ground (m)."""

    def __init__(self, lib, scenario, srb, feet_body, height: float, gravity: float, terrain, groups=None,
                 record: list | None = None, tau_max=None):
        """record: a list that receives every plan's inputs (dicts of x0, x_ref, stance, feet, torque: the
        torque rows' (J_w, tau_offset, tau_max) or Nones) and its result (f: the horizon's forces, status) -- the
        recorded QPs of benchmarks/mpc_qp_bench.py and tests/test_trot.py."""
        self.lib, self.sc, self.srb = lib, scenario, srb
        self.record = record
        self.tau_max = None if tau_max is None else np.asarray(tau_max, float)
        self.L = len(feet_body)
        self.feet_body = np.asarray(feet_body, float)
        self.hips = self.feet_body.copy()
        self.hips[:, 2] = 0.0                       # above the foot, at the body origin's height
        # a pace's feet near the centre line, a bound's near the CoM: a one-sided support's roll (pitch) impulse
        # is m g x lever x stance time, which no force can balance with the feet under the hips (docs/mpc.md)
        if scenario.stance_width is not None:
            self.hips[:, 1] = np.sign(self.hips[:, 1]) * scenario.stance_width
        if scenario.stance_length is not None:
            com_x = float(srb[1][0])
            self.hips[:, 0] = com_x + np.sign(self.hips[:, 0] - com_x) * scenario.stance_length
        self.g, self.terrain = float(gravity), terrain
        self.com_height = height + float(srb[1][2])  # the CoM above the ground at the stand posture
        gait = dynamic_gait(scenario.gait, feet_body, groups, scenario.period, scenario.duty_factor)
        self.schedule = ContactSchedule(gait, gait_intervals(scenario.stand_time, scenario.commands))
        self.gait = gait
        self.replan_every = int(round(scenario.replan * scenario.control_rate))
        self.period = 1.0 / scenario.control_rate
        self.liftoff = np.zeros((self.L, 3))
        self.foothold = np.zeros((self.L, 3))
        self.was_stance = np.ones(self.L, bool)
        self.plan = Plan(HX_OK, np.zeros((self.L, 3)), np.zeros((0, self.L, 3)), np.zeros((0, self.L), bool), 0)
        self.count = 0
        self.plans = self.failures = 0
        self.bias = np.zeros(3)                     # (vx, vy, yaw rate) added to the command: the error's integral

    def _ground(self, x: float, y: float) -> float:
        return float(self.terrain.height(x, y))

    def _foothold(self, j, com, R, v, v_cmd):
        hip = com + R @ (self.hips[j] - self.srb[1])
        status, p = self.lib.mpc_foothold(hip, v, v_cmd, self.gait.stance_time(), self.com_height, self.g,
                                          self.sc.capture_gain, 0.0)
        if status != HX_OK:
            raise RuntimeError(f"hx_mpc_foothold: {self.lib.status_string(status)}")
        p[2] = self._ground(p[0], p[1])
        return p

    def step(self, t: float, s):
        """Torques (N*m) for the period starting at t from the plant state s (PlantState); returns
        (tau, planned forces (L, 3) world, stance (L,), legs result)."""
        R = s.body_R
        rpy = euler_zyx(R)
        com = s.body_p + R @ self.srb[1]
        w = R @ s.body_omega
        v = s.body_v + np.cross(w, R @ self.srb[1])
        vx, vy, yaw_rate, _ = self.sc.command_at(t)
        c, sn = math.cos(rpy[2]), math.sin(rpy[2])
        v_cmd = np.array([c * vx - sn * vy, sn * vx + c * vy, 0.0])
        on = self.schedule.stance(t)
        ground_feet = s.feet - [0.0, 0.0, self.sc.foot_radius]      # contact points on the ground
        for j in range(self.L):
            if self.was_stance[j] and not on[j]:
                self.liftoff[j] = ground_feet[j]
            if not on[j]:
                self.foothold[j] = self._foothold(j, com, R, v, v_cmd)
        self.was_stance = on
        self._integrate(t, (vx, vy, yaw_rate), v, w, c, sn)
        if self.count % self.replan_every == 0:
            cmd = (vx + self.bias[0], vy + self.bias[1], yaw_rate + self.bias[2])
            self._replan(t, rpy, com, w, v, cmd, v_cmd, on, ground_feet, R, s)
        self.count += 1
        swing_start = self.liftoff + [0.0, 0.0, self.sc.foot_radius]     # the description's foot point: the sphere's centre
        swing_end = self.foothold + [0.0, 0.0, self.sc.foot_radius]
        legs = self.lib.mpc_legs_step(s.q, s.qd, R, s.body_p, s.body_v, w, self.plan.f_world, on, swing_start, swing_end,
                                      self.schedule.swing_progress(t), self.gait.swing_time(), self.sc.swing_height,
                                      self.sc.swing_kp, self.sc.swing_kd, self.g)
        if legs.status != HX_OK:
            raise RuntimeError(f"hx_mpc_legs_step: {self.lib.status_string(legs.status)}")
        return legs.tau, self.plan.f_world, on, legs

    def _integrate(self, t, cmd, v, w, c, sn):
        """Integral action on the speed: the MPC's single rigid body does not know the legs' swing or the
        plant's compliance, and a trot driven by the command alone settles ~12 % slow (A1 at 1 m/s); the
        command it is given gains ki * integral(command - measured), bounded to half the command + 0.2 (m/s,
        rad/s), and forgotten while the robot stands."""
        ki = self.sc.integral_gain
        if ki <= 0 or self.schedule.phase(t).max() < 0:
            self.bias[:] = 0.0
            return
        measured = np.array([c * v[0] + sn * v[1], -sn * v[0] + c * v[1], w[2]])
        self.bias += ki * (np.asarray(cmd) - measured) * self.period
        bound = 0.5 * np.abs(cmd) + 0.2
        self.bias = np.clip(self.bias, -bound, bound)

    def _torque_rows(self, s, R):
        """(J_w per leg (L, 3, dof) in world axes, tau_offset (the legs' own torques: their weight and motion,
        the generated inverse dynamics with no foot force), tau_max) for the QP's torque-limit rows."""
        n = len(s.q) // self.L
        g_b = R.T @ [0.0, 0.0, -self.g]
        J = np.array([R @ self.lib.leg_jacobian(j, s.q[n * j:n * j + n]) for j in range(self.L)])
        offset = np.concatenate([self.lib.leg_inverse_dynamics(j, s.q[n * j:n * j + n], s.qd[n * j:n * j + n], np.zeros(n),
                                                               g_b, np.zeros(3)) for j in range(self.L)])
        return J, offset, self.tau_max

    def _replan(self, t, rpy, com, w, v, cmd, v_cmd, on, ground_feet, R, s):
        sc, N, dt = self.sc, self.sc.horizon, self.sc.mpc_step
        x0 = np.concatenate([rpy, com, w, v, [-self.g]])
        status, ref = self.lib.mpc_reference(np.concatenate([[0.0, 0.0, rpy[2]], com, np.zeros(7)]),
                                             (*cmd, self.com_height), N, dt, self.g)
        if status != HX_OK:
            raise RuntimeError(f"hx_mpc_reference: {self.lib.status_string(status)}")
        ref[:, 5] += np.mean([self._ground(*ref[k, 3:5]) for k in range(N)]) if self.sc.terrain != "flat" else 0.0
        sched = self.schedule.plan(t, N, dt)
        feet = np.zeros((N, self.L, 3))
        for j in range(self.L):
            stays = on[j]
            for k in range(N):
                stays = stays and sched[k, j]
                if sched[k, j]:
                    feet[k, j] = (ground_feet[j] if stays else self.foothold_ahead(j, k, t, com, R, v, v_cmd)) - ref[k, 3:6]
        torque = self._torque_rows(s, R) if sc.torque_limits else (None, None, None)
        r = self.lib.mpc_plan(self.srb, x0, ref, sched, feet, dt, sc.weights, sc.force_weight, sc.mu_plan, sc.f_min,
                              sc.f_max, sc.pyramid_sides, *torque, warm_start=True)   # from the last plan's active set
        if self.record is not None:
            self.record.append({"x0": x0, "x_ref": ref, "stance": sched, "feet": feet, "torque": torque,
                                "f": r.horizon, "status": r.status, "warm": r.warm})
        self.plans += 1
        if r.status == HX_OK:
            self.plan = Plan(r.status, r.f, r.horizon, sched, r.iterations)
        else:
            self.failures += 1           # keep the last plan's first forces (logged as a failed iteration)
            self.plan = Plan(r.status, self.plan.f_world, self.plan.horizon, self.plan.stance, 0)

    def foothold_ahead(self, j, k, t, com, R, v, v_cmd):
        """Where foot j will stand during horizon step k when it is not down now: its foothold (a swing foot's
        current target, or, for a foot that lifts and lands within the horizon, the foothold from the CoM the
        command moves it to by then)."""
        if not self.was_stance[j]:
            return self.foothold[j]
        ahead = com + v_cmd * (k + 0.5) * self.sc.mpc_step
        return self._foothold(j, ahead, R, v_cmd, v_cmd)
