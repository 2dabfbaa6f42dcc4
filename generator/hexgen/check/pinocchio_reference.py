"""Pinocchio reading the *original* URDF: the reference for imported robots.

Nothing here comes from hexgen's import: Pinocchio parses the URDF file itself, merges its fixed links
itself, and gives the platform's CoG (the body frame's origin) from its own root-body inertia. Only
the mapping is read from the description's ``[urdf]`` table: which URDF joints are leg j's (by name,
never by position), where the foot point is, and which joints are frozen.

Fixed-base model (root link welded to the world, axes = body axes): leg functions, leg by leg.
Free-flyer model (root link free, orientation identity): the full-robot inverse dynamics.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..description.model import Robot


def available() -> bool:
    try:
        import pinocchio  # noqa: F401
    except ImportError:
        return False
    return True


class PinocchioRobot:
    """The URDF in Pinocchio, fixed base and free flyer, with hexgen's legs mapped onto it by name."""

    def __init__(self, robot: Robot):
        import pinocchio as pin
        self.pin, self.robot, src = pin, robot, robot.urdf
        self.fixed = self._load(src, None)
        self.free = self._load(src, pin.JointModelFreeFlyer())
        root = self.free.inertias[1]
        self.body_mass, self.body_com, self.body_inertia = root.mass, np.array(root.lever), np.array(root.inertia)
        self.feet_fixed = [self._foot_frame(self.fixed, leg) for leg in robot.legs]
        self.feet_free = [self._foot_frame(self.free, leg) for leg in robot.legs]
        self.fixed_data, self.free_data = self.fixed.createData(), self.free.createData()   # after the foot frames
        self.q_fixed = [self._indices(self.fixed, leg) for leg in robot.legs]
        self.q_free = [self._indices(self.free, leg) for leg in robot.legs]

    def _load(self, src, root_joint):
        pin = self.pin
        model = pin.buildModelFromUrdf(src.file) if root_joint is None else pin.buildModelFromUrdf(src.file, root_joint)
        if src.frozen:
            lock = [model.getJointId(name) for name, _ in src.frozen]
            q_ref = pin.neutral(model)
            for name, value in src.frozen:
                jid = model.getJointId(name)
                self._set(model, q_ref, jid, value)
            model = pin.buildReducedModel(model, lock, q_ref)
        return model

    def _foot_frame(self, model, leg) -> int:
        pin = self.pin
        m = self.robot.urdf.leg(leg.name)
        parent = model.frames[model.getFrameId(m.foot_link)]
        offset = pin.SE3(np.eye(3), np.array([float(v) for v in m.foot_offset]))
        return model.addFrame(pin.Frame(f"hexgen_foot_{leg.name}", parent.parentJoint, model.getFrameId(m.foot_link),
                                        parent.placement * offset, pin.FrameType.OP_FRAME))

    def _indices(self, model, leg):
        """For each URDF joint of the leg, in leg order: (joint id, idx_q, nq, idx_v)."""
        out = []
        for name in self.robot.urdf.leg(leg.name).joints:
            if not model.existJointName(name):
                raise ValueError(f"Pinocchio finds no joint {name!r} in {self.robot.urdf.file}")
            jid = model.getJointId(name)
            out.append((jid, model.idx_qs[jid], model.nqs[jid], model.idx_vs[jid]))
        return out

    @staticmethod
    def _set(model, q, jid, angle):
        i, n = model.idx_qs[jid], model.nqs[jid]
        if n == 2:                       # continuous joint: (cos, sin)
            q[i:i + 2] = np.cos(angle), np.sin(angle)
        else:
            q[i] = angle

    def configuration(self, model, indices, Q, base=None):
        q = self.pin.neutral(model)
        if base is not None:
            q[:7] = base
        n = self.robot.leg_dof
        for j, leg_idx in enumerate(indices):
            for k, (jid, _, _, _) in enumerate(leg_idx):
                self._set(model, q, jid, Q[j * n + k])
        return q

    def velocity(self, model, indices, QD, base=None):
        v = np.zeros(model.nv)
        if base is not None:
            v[:6] = base
        n = self.robot.leg_dof
        for j, leg_idx in enumerate(indices):
            for k, (_, _, _, iv) in enumerate(leg_idx):
                v[iv] = QD[j * n + k]
        return v

    def _columns(self, j):
        return [iv for (_, _, _, iv) in self.q_fixed[j]]

    def legs(self, Q, QD, QDD, g, F):
        """Per leg, body fixed: dict of fk, jacobian, jdot_qd, mass_matrix, bias, inverse_dynamics,
        forward_dynamics (tau = that leg's inverse dynamics), kinetic_energy, all in hexgen's frames and order."""
        pin, m, d = self.pin, self.fixed, self.fixed_data
        m.gravity.linear = np.asarray(g, float)
        q, v = self.configuration(m, self.q_fixed, Q), self.velocity(m, self.q_fixed, QD)
        a = self.velocity(m, self.q_fixed, QDD)
        pin.forwardKinematics(m, d, q, v, np.zeros(m.nv))
        pin.updateFramePlacements(m, d)
        pin.computeJointJacobians(m, d, q)
        M = pin.crba(m, d, q)
        M = np.triu(M) + np.triu(M, 1).T
        out = []
        jac_t_f = np.zeros(m.nv)
        feet = []
        for j, fid in enumerate(self.feet_fixed):
            J = pin.getFrameJacobian(m, d, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
            acc = pin.getFrameClassicalAcceleration(m, d, fid, pin.LOCAL_WORLD_ALIGNED).linear
            feet.append((d.oMf[fid].translation - self.body_com, J, np.array(acc)))
            jac_t_f += J.T @ F[3 * j:3 * j + 3]
        bias = pin.rnea(m, d, q, v, np.zeros(m.nv)).copy()
        tau = pin.rnea(m, d, q, v, a).copy() - jac_t_f
        qdd = pin.aba(m, d, q, v, tau + jac_t_f).copy()
        for j, (p, J, acc) in enumerate(feet):
            cols = self._columns(j)
            vj = np.zeros(m.nv)
            vj[cols] = v[cols]
            energy = 0.5 * vj @ M @ vj
            out.append(dict(fk=p, jacobian=J[:, cols], jdot_qd=acc, mass_matrix=M[np.ix_(cols, cols)], bias=bias[cols],
                            inverse_dynamics=tau[cols], forward_dynamics=(tau[cols], qdd[cols]), kinetic_energy=energy))
        return out

    def foot_positions(self, Q):
        """Every foot point in the body frame at joint angles Q (for the IK round trip)."""
        pin, m, d = self.pin, self.fixed, self.fixed_data
        pin.framesForwardKinematics(m, d, self.configuration(m, self.q_fixed, Q))
        return [d.oMf[fid].translation - self.body_com for fid in self.feet_fixed]

    def free_inputs(self, Q, QD, QDD, omega, domega, accel, body_velocity=(0.0, 0.0, 0.0)):
        """Pinocchio's (q, v, a) of the free-flyer model for hexgen's robot state: body axes = world axes;
        ``accel`` is the CoG's classical acceleration, Pinocchio's base is the root link's origin and its
        ``a`` a spatial acceleration (classical minus omega x v)."""
        c = self.body_com
        w, dw = np.asarray(omega, float), np.asarray(domega, float)
        v_origin = np.asarray(body_velocity, float) + np.cross(w, -c)
        a_origin = np.asarray(accel, float) + np.cross(dw, -c) + np.cross(w, np.cross(w, -c))
        base_q = np.array([0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0])
        m = self.free
        q = self.configuration(m, self.q_free, Q, base_q)
        v = self.velocity(m, self.q_free, QD, np.concatenate([v_origin, w]))
        a = self.velocity(m, self.q_free, QDD, np.concatenate([a_origin - np.cross(w, v_origin), dw]))
        return q, v, a

    def robot_inverse_dynamics(self, Q, QD, QDD, F, g, omega, domega, accel, body_velocity):
        """(tau, wrench [force; moment about the CoG]) as hx_robot_inverse_dynamics defines them."""
        pin, m, d = self.pin, self.free, self.free_data
        m.gravity.linear = np.asarray(g, float)
        q, v, a = self.free_inputs(Q, QD, QDD, omega, domega, accel, body_velocity)
        gen = pin.rnea(m, d, q, v, a).copy()
        pin.computeJointJacobians(m, d, q)
        pin.updateFramePlacements(m, d)
        for j, fid in enumerate(self.feet_free):
            J = pin.getFrameJacobian(m, d, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
            gen -= J.T @ F[3 * j:3 * j + 3]
        tau = np.array([gen[iv] for leg in self.q_free for (_, _, _, iv) in leg])
        c = self.body_com
        force, moment = gen[:3], gen[3:6] - np.cross(c, gen[:3])
        return tau, np.concatenate([force, moment])


def source_problem(robot: Robot) -> str | None:
    """Why the original URDF cannot serve as reference (None when it can)."""
    import hashlib
    path = Path(robot.urdf.file)
    if not path.is_file():
        return f"the original URDF {path} is not there (the description's [urdf] file)"
    if hashlib.sha256(path.read_bytes()).hexdigest() != robot.urdf.sha256:
        return f"{path} changed since it was imported (sha256 differs): re-run hexgen import"
    return None
