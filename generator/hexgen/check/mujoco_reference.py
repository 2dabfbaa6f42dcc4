"""MuJoCo as an outside reference: the same robot exported to MJCF and evaluated by MuJoCo's C core.

Fixed-base model (platform welded to the world, contacts off): each leg is a fixed-base chain whose
M (mj_fullM), bias (qfrc_bias), foot site position and Jacobian (mj_jacSite) are compared leg by leg.
Floating-base model: mj_inverse with the platform orientation at identity (world = body axes) gives
the joint torques and the free-joint wrench for given accelerations and foot forces.
"""

from __future__ import annotations

import numpy as np

from ..description.model import Robot
from ..export.mjcf import robot_to_mjcf


def available() -> bool:
    try:
        import mujoco  # noqa: F401
    except ImportError:
        return False
    return True


class _MujocoModel:
    """The robot's MJCF loaded into MuJoCo with contacts off, and the ids of its foot sites."""

    fixed_base = False

    def __init__(self, robot: Robot):
        import mujoco
        self.mj = mujoco
        self.robot = robot
        self.model = mujoco.MjModel.from_xml_string(robot_to_mjcf(robot, fixed_base=self.fixed_base, contacts=False))
        self.data = mujoco.MjData(self.model)
        self.n = robot.leg_dof
        self.sites = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, f"{leg.name}_foot") for leg in robot.legs]


class MujocoFixedBase(_MujocoModel):
    fixed_base = True

    def evaluate(self, q, qd, g):
        """For every leg: (M, bias, foot position, foot Jacobian) at the whole-robot state (q, qd)."""
        mj, m, d = self.mj, self.model, self.data
        m.opt.gravity[:] = g
        d.qpos[:], d.qvel[:] = q, qd
        mj.mj_forward(m, d)
        N = m.nv
        M = np.zeros((N, N))
        mj.mj_fullM(m, d, M)
        out = []
        for j, sid in enumerate(self.sites):
            s = slice(j * self.n, (j + 1) * self.n)
            jac = np.zeros((3, N))
            mj.mj_jacSite(m, d, jac, None, sid)
            out.append((M[s, s].copy(), d.qfrc_bias[s].copy(), d.site_xpos[sid].copy(), jac[:, s].copy()))
        return out


class MujocoFloatingBase(_MujocoModel):
    fixed_base = False

    def inverse_dynamics(self, q, qd, qdd, f, g, omega, domega, accel, body_velocity=(0.0, 0.0, 0.0)):
        """(joint torques, residual wrench [force; moment about CoG]) with body axes = world axes."""
        m, d = self.model, self.data
        m.opt.gravity[:] = g
        d.qpos[:3] = (0.0, 0.0, 0.5)
        d.qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
        d.qpos[7:] = q
        d.qvel[:3], d.qvel[3:6], d.qvel[6:] = body_velocity, omega, qd
        d.qacc[:3], d.qacc[3:6], d.qacc[6:] = accel, domega, qdd
        gen = inverse_with_feet(m, d, self.sites, f)
        return gen[6:], gen[:6]


def inverse_with_feet(m, d, sites, f) -> np.ndarray:
    """mj_inverse's generalised forces at the state in ``d``, less J^T f for the force f[3j:3j+3] (world
    frame) on each foot site: what the joints and the free joint must still supply."""
    import mujoco
    mujoco.mj_inverse(m, d)
    gen = d.qfrc_inverse.copy()
    for j, sid in enumerate(sites):
        jac = np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jac, None, sid)
        gen -= jac.T @ f[3 * j:3 * j + 3]
    return gen
