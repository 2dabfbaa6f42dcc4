"""The two plants a closed-loop run can drive: the project's own model, and MuJoCo.

Both take joint torques for one control period and return a PlantState. World frame z up.

ModelPlant (paper-style, as the paper's Matlab simulation): the platform follows the plan exactly
(level, yaw 0); every leg is integrated with the *plant's* generated forward dynamics
qdd = M^-1 (tau + J^T f - H), classical RK4 with the torque held over the period, gravity replaced by
g - a_body (the platform's acceleration, body frame) and f the planned ground reaction on
supporting feet (contact is not simulated). Model mismatch: the plant library is generated from the
robot with masses and link lengths scaled; the controller keeps the nominal model.

MujocoPlant: the robot exported to MJCF (floating platform, 18 torque motors clamped at the torque
limits, sphere feet with Coulomb friction) on the scenario's terrain, stepped by MuJoCo (its default
semi-implicit Euler integrator) at the scenario's timestep; contact forces are read per foot.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class PlantState:
    t: float
    q: np.ndarray            # (N,) joint angles (rad)
    qd: np.ndarray           # (N,) (rad/s)
    body_p: np.ndarray       # (3,) CoG position, world (m)
    body_R: np.ndarray       # (3, 3) body -> world rotation
    body_v: np.ndarray       # (3,) CoG velocity, world (m/s)
    body_omega: np.ndarray   # (3,) angular velocity, body frame (rad/s)
    feet: np.ndarray         # (L, 3) foot (sphere centre) positions, world (m)
    contact_f: np.ndarray | None   # (L, 3) measured ground reaction ON each foot, world (N); None: not simulated
    sliding_v: np.ndarray | None   # (L, 3) velocity of the foot's material point at its contact, world (m/s);
                                   # zero without contact; None: not simulated. Rolling of the sphere is not sliding.


class ModelPlant:
    name = "model"

    def __init__(self, plant_lib, plan, gravity: float, dt: float):
        self.lib, self.plan, self.dt = plant_lib, plan, dt
        self.n, self.L = plant_lib.leg_dof, plant_lib.num_legs
        self.g = np.array([0.0, 0.0, -gravity])
        self.t = 0.0
        self.failure = ""   # why the state became non-finite, when the plant knows

    def reset(self, q0, qd0):
        self.q, self.qd, self.t = np.array(q0, dtype=float), np.array(qd0, dtype=float), 0.0

    def _qdd(self, t, q, qd, tau, f):
        bp, bv, ba = self.plan.body(t)
        g_eff = self.g - ba
        n = self.n
        out = np.empty_like(q)
        for j in range(self.L):
            s = slice(n * j, n * j + n)
            status, (qdd,) = self.lib.call("hx_leg_forward_dynamics", j, q[s], qd[s], tau[s], g_eff, f[3 * j:3 * j + 3])
            if status != 0:   # the state runs away (e.g. torques far beyond any balance): the run ends "diverged"
                self.failure = self.failure or f"plant forward dynamics of leg {j}: {self.lib.status_string(status)}"
                qdd = np.full(n, np.nan)
            out[s] = qdd
        return out

    def apply(self, tau, f_planned, period: float):
        """Advance by one control period with torques tau and ground reactions f_planned (body frame)."""
        steps = max(1, int(round(period / self.dt)))
        h = period / steps
        for _ in range(steps):
            t, q, v = self.t, self.q, self.qd
            k1q, k1v = v, self._qdd(t, q, v, tau, f_planned)
            k2q, k2v = v + 0.5 * h * k1v, self._qdd(t + 0.5 * h, q + 0.5 * h * k1q, v + 0.5 * h * k1v, tau, f_planned)
            k3q, k3v = v + 0.5 * h * k2v, self._qdd(t + 0.5 * h, q + 0.5 * h * k2q, v + 0.5 * h * k2v, tau, f_planned)
            k4q, k4v = v + h * k3v, self._qdd(t + h, q + h * k3q, v + h * k3v, tau, f_planned)
            self.q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
            self.qd = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
            self.t = t + h

    def state(self) -> PlantState:
        bp, bv, _ = self.plan.body(self.t)
        n = self.n
        feet = np.array([bp + self.lib.call("hx_leg_fk", j, self.q[n * j:n * j + n])[1][0] for j in range(self.L)])
        return PlantState(self.t, self.q.copy(), self.qd.copy(), bp, np.eye(3), bv, np.zeros(3), feet, None, None)


class MujocoPlant:
    name = "mujoco"

    def __init__(self, robot, terrain, timestep: float, foot_radius: float):
        import mujoco
        from ..export.mjcf import robot_to_mjcf
        self.mj = mujoco
        xml = robot_to_mjcf(robot, fixed_base=False, foot_radius=foot_radius, timestep=timestep,
                            ground=terrain.mjcf_ground(), asset=terrain.mjcf_asset(), contact_solref="0.004 1",
                            options='cone="elliptic" impratio="10"', visuals=True)
        self._compile(robot, xml, terrain)
        obj = mujoco.mjtObj
        self.foot_geoms = [mujoco.mj_name2id(self.model, obj.mjOBJ_GEOM, f"{leg.name}_foot") for leg in robot.legs]
        self.foot_sites = [mujoco.mj_name2id(self.model, obj.mjOBJ_SITE, f"{leg.name}_foot") for leg in robot.legs]
        self.body_id = mujoco.mj_name2id(self.model, obj.mjOBJ_BODY, "body")
        self._geom_to_leg = {g: j for j, g in enumerate(self.foot_geoms)}

    def _compile(self, robot, xml: str, terrain) -> None:
        """Model and data from the MJCF text, the terrain's heights filled in."""
        self.xml = xml
        self.model = self.mj.MjModel.from_xml_string(xml)
        data = terrain.hfield_data()
        if data is not None:
            self.model.hfield_data[:] = data
        self.data = self.mj.MjData(self.model)
        self.L, self.n = robot.num_legs, robot.leg_dof
        self.mu = float(robot.friction)

    def renderer(self, width: int = 400, height: int = 300):
        """An off-screen renderer and a camera that follows the body (needs MUJOCO_GL=osmesa or egl)."""
        r = self.mj.Renderer(self.model, height, width)
        cam = self.mj.MjvCamera()
        cam.type = self.mj.mjtCamera.mjCAMERA_TRACKING
        cam.trackbodyid = self.body_id
        cam.distance, cam.azimuth, cam.elevation = 1.8, 120.0, -25.0
        return r, cam

    def renderer_or_note(self, fps: float):
        """(renderer, note): an off-screen renderer for `fps` frames per simulated second, or None and why not
        (no off-screen GL on this machine: the run goes on without frames). Close it with close_renderer."""
        try:
            return self.renderer(), f"{fps:g} frames per simulated second"
        except Exception as e:
            return None, f"not rendered: {e} (set MUJOCO_GL=osmesa and install libosmesa6)"

    @staticmethod
    def close_renderer(renderer) -> None:
        """Free it now, while its GL context exists (at exit its finaliser fails on OSMesa, with a traceback)."""
        if renderer is not None:
            renderer[0].close()

    def frame(self, renderer) -> np.ndarray:
        r, cam = renderer
        r.update_scene(self.data, camera=cam)
        return r.render().copy()

    def reset(self, q0, body_p):
        d = self.data
        self.mj.mj_resetData(self.model, d)
        d.qpos[:3] = body_p
        d.qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
        d.qpos[7:] = q0
        self.mj.mj_forward(self.model, d)

    def apply(self, tau, f_planned, period: float):
        d = self.data
        d.ctrl[:] = tau
        for _ in range(max(1, int(round(period / self.model.opt.timestep)))):
            self.mj.mj_step(self.model, d)

    def contacts(self) -> tuple[np.ndarray, np.ndarray]:
        """(ground reaction ON each foot, world (N), summed over its contacts; sliding velocity of the
        foot's material point at the (last) contact point, world (m/s))."""
        m, d = self.model, self.data
        out = np.zeros((self.L, 3))
        slide = np.zeros((self.L, 3))
        buf = np.zeros(6)
        vel = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            if c.geom1 in self._geom_to_leg:
                leg, sign = self._geom_to_leg[c.geom1], -1.0   # the normal points from geom1 to geom2
            elif c.geom2 in self._geom_to_leg:
                leg, sign = self._geom_to_leg[c.geom2], 1.0
            else:
                continue
            self.mj.mj_contactForce(m, d, i, buf)
            frame = np.array(c.frame).reshape(3, 3)   # rows: normal, tangent 1, tangent 2 (world)
            out[leg] += sign * (frame.T @ buf[:3])
            geom = self.foot_geoms[leg]
            self.mj.mj_objectVelocity(m, d, self.mj.mjtObj.mjOBJ_GEOM, geom, vel, 0)   # (angular, linear) at the geom centre
            w, r = vel[:3], np.asarray(c.pos) - d.geom_xpos[geom]   # v + w x r, written out: np.cross costs ~20 us
            slide[leg] = (vel[3] + w[1] * r[2] - w[2] * r[1], vel[4] + w[2] * r[0] - w[0] * r[2],
                          vel[5] + w[0] * r[1] - w[1] * r[0])
        return out, slide

    def state(self) -> PlantState:
        d = self.data
        R = d.xmat[self.body_id].reshape(3, 3).copy()
        feet = np.array([d.site_xpos[s].copy() for s in self.foot_sites])
        forces, slide = self.contacts()
        return PlantState(float(d.time), d.qpos[7:].copy(), d.qvel[6:].copy(), d.qpos[:3].copy(), R,
                          d.qvel[:3].copy(), d.qvel[3:6].copy(), feet, forces, slide)
