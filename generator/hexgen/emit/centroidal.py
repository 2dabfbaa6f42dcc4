"""The whole robot as one rigid body at a fixed posture: what the convex MPC plans on (emitted into
hx_mpc.c as hx_mpc_stand_model at the description's stand posture; the locomotion controller plans on it at any posture).

The composite rigid-body inertia is the platform block of the floating-base mass matrix with the legs
frozen: the wrench the generated full-robot inverse dynamics (symbolic/functions.robot_function, paper
Eq. 27-28) asks of the platform for a unit platform acceleration, with no joint motion, no gravity, no
foot force and no angular velocity (then the map is linear: its columns ARE the block). Evaluated through
CasADi from the same symbolic program the C is generated from, so the MPC's model and the controller's
dynamics are one model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..description.model import Robot
from ..symbolic.functions import robot_function
from .casadi_bridge import to_casadi


@dataclass(frozen=True)
class CentroidalModel:
    """Body frame (the platform's: origin at the platform CoG, the description's axes), SI units."""
    mass: float              # kg, platform and every link
    com: np.ndarray          # (3,) the whole robot's centre of mass from the body-frame origin (m)
    inertia: np.ndarray      # (3, 3) about that centre of mass, body axes (kg*m^2), symmetric positive definite
    block: np.ndarray        # (6, 6) the platform block [[m I, -m [c]x], [m [c]x, I_origin]] about the origin
    q: np.ndarray            # (L * n,) the joint angles it holds for (rad, leg-major)


def stand_angles(robot: Robot) -> np.ndarray:
    """The description's stand posture (rad, leg-major)."""
    return np.array([jt.stand.radians for leg in robot.legs for jt in leg.model.joints], float)


def centroidal_model(robot: Robot, q=None, fn=None) -> CentroidalModel:
    """The single-rigid-body model of ``robot`` with its joints held at ``q`` (default: the stand posture).
    fn: the CasADi function of the unloaded robot inverse dynamics when the caller has it (generate does)."""
    q = stand_angles(robot) if q is None else np.asarray(q, float).reshape(-1)
    N = robot.num_legs * robot.leg_dof
    if q.shape != (N,) or not np.all(np.isfinite(q)):
        raise ValueError(f"centroidal_model: q must be {N} finite joint angles (rad)")
    if fn is None:
        fn = to_casadi(robot_function(robot, loaded=False), "robot_inverse_dynamics_unloaded")
    zeros = np.zeros(N)
    block = np.zeros((6, 6))
    for k in range(6):
        accel, domega = np.zeros(3), np.zeros(3)
        (accel if k < 3 else domega)[k % 3] = 1.0
        _, wrench = fn(np.concatenate([np.cos(q), np.sin(q)]), zeros, zeros, np.zeros(3), np.zeros(3), domega, accel)
        block[:, k] = np.asarray(wrench, float).reshape(-1)
    return from_block(block, q)


def from_block(block: np.ndarray, q) -> CentroidalModel:
    """Mass, centre of mass and central inertia out of a platform mass-matrix block about the origin."""
    block = 0.5 * (block + block.T)
    mass = float(np.trace(block[:3, :3]) / 3)
    skew_mc = block[3:, :3]                                  # m [c]x
    com = np.array([skew_mc[2, 1], skew_mc[0, 2], skew_mc[1, 0]]) / mass
    cx = np.array([[0, -com[2], com[1]], [com[2], 0, -com[0]], [-com[1], com[0], 0]])
    inertia = block[3:, 3:] + mass * cx @ cx                 # parallel axes: I_c = I_o - m [c]x^T [c]x
    return CentroidalModel(mass, com, 0.5 * (inertia + inertia.T), block, np.asarray(q, float))
