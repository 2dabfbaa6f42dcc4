"""A MuJoCo test bench for identification: the platform welded to the world, every leg in the air
following its exciting trajectory, the plant built from the TRUE robot -- an imported robot's ORIGINAL
URDF compiled by MuJoCo (its damping and friction zeroed: the rigid body is the truth), else hexgen's MJCF
export (the description's masses, inertias and rotor inertias as armature) --, the controller a computed torque
with the PRIOR model (``prior_inverse_dynamics``, e.g. the prior's generated hx_leg_inverse_dynamics)
plus PD. The log holds what a robot
records -- time, joint angles and the applied joint torques, optionally with sensor noise -- and the
format `hexgen identify` reads (log.py). Used by the tests and the figures; a real robot's log replaces it.
"""

from __future__ import annotations

import numpy as np

from ..export.mjcf import robot_to_mjcf

G_LEVEL = np.array([0.0, 0.0, -9.81])


def _bench_model(robot, timestep: float):
    """(MjModel with one motor per leg joint in description order, qpos and dof addresses of those joints).

    Joint friction, where the description gives it, is the truth's too: MuJoCo's damping (viscous, FV) and
    frictionloss (dry friction, a constraint bounded by FC) on every leg joint."""
    model, qadr, dadr = _rigid_bench_model(robot, timestep)
    friction = [leg.model.has_friction for leg in robot.legs]
    if any(friction):
        joints = [jt for leg in robot.legs for jt in leg.model.joints]
        model.dof_damping[dadr] = [float(jt.viscous_friction or 0) for jt in joints]
        model.dof_frictionloss[dadr] = [float(jt.coulomb_friction or 0) for jt in joints]
        # MuJoCo's dry friction is a soft constraint: with its default time constant (20 ms) it acts like a
        # stiff damper for a while after each reversal; 4 steps is the sharpest its solver takes
        model.dof_solref[dadr] = [4 * timestep, 1.0]
    return model, qadr, dadr


def _rigid_bench_model(robot, timestep: float):
    import mujoco
    if robot.urdf is None:
        model = mujoco.MjModel.from_xml_string(robot_to_mjcf(robot, fixed_base=True, contacts=False, timestep=timestep))
        return model, np.arange(model.nq), np.arange(model.nv)
    from lxml import etree
    from ..check.mujoco_urdf import stripped_urdf
    root = stripped_urdf(robot)
    extension = etree.SubElement(root, "mujoco")
    etree.SubElement(extension, "compiler", fusestatic="true", discardvisual="true", balanceinertia="false")
    spec = mujoco.MjSpec.from_string(etree.tostring(root).decode())   # the root link stays welded to the world
    names = [name for leg in robot.legs for name in robot.urdf.leg(leg.name).joints]
    for joint in spec.joints:
        joint.damping = np.zeros_like(joint.damping)
        joint.frictionloss, joint.armature = 0.0, 0.0
    for name in names:
        spec.add_actuator(name=f"motor_{name}", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
    spec.option.timestep = timestep
    model = spec.compile()
    # no contacts and, without friction (a constraint in MuJoCo), no joint-limit forces either; the planned
    # motion stays inside the limits: every other torque on a joint is its motor's, which the log records
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    if not any(leg.model.has_friction for leg in robot.legs):
        model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name) for name in names]
    return model, np.array([model.jnt_qposadr[i] for i in ids]), np.array([model.jnt_dofadr[i] for i in ids])


def bench_log(true_robot, prior_inverse_dynamics, trajectories, duration: float, rate: float = 1000.0, substeps: int = 2,
              q_noise: float = 0.0, tau_noise: float = 0.0, seed: int = 0, kp: float = 400.0, kv: float = 40.0) -> dict:
    """{"t", "q", "tau", "joint_names"}: (T,), (T, N) rad, (T, N) N*m. trajectories: one Excitation per leg;
    prior_inverse_dynamics(leg, q, qd, qdd, g) -> tau of the model the controller believes.

    q_noise (rad) and tau_noise (N*m): standard deviations of white noise added to the logged values."""
    import mujoco
    model, qadr, dadr = _bench_model(true_robot, 1.0 / (rate * substeps))
    data = mujoco.MjData(model)
    n, L = true_robot.leg_dof, true_robot.num_legs
    g = np.array([0.0, 0.0, -float(true_robot.gravity)])
    desired = [traj.at(0.0) for traj in trajectories]
    data.qpos[qadr] = np.concatenate([d[0][0] for d in desired])
    data.qvel[dadr] = np.concatenate([d[1][0] for d in desired])
    mujoco.mj_forward(model, data)
    steps = int(round(duration * rate))
    t_log, q_log, tau_log = np.zeros(steps), np.zeros((steps, n * L)), np.zeros((steps, n * L))
    for k in range(steps):
        t = k / rate
        q, qd = data.qpos[qadr].copy(), data.qvel[dadr].copy()
        tau = np.zeros(n * L)
        for j, traj in enumerate(trajectories):
            s = slice(n * j, n * j + n)
            qr, qdr, qddr = (x[0] for x in traj.at(t))
            a = qddr + kv * (qdr - qd[s]) + kp * (qr - q[s])
            tau[s] = prior_inverse_dynamics(j, q[s], qd[s], a, g)
        data.ctrl[:] = tau
        for _ in range(substeps):
            mujoco.mj_step(model, data)
        t_log[k], q_log[k], tau_log[k] = t, q, data.actuator_force.copy()   # what the motors applied (clamped)
    rng = np.random.default_rng(seed)
    q_log += rng.normal(scale=q_noise, size=q_log.shape) if q_noise > 0 else 0.0
    tau_log += rng.normal(scale=tau_noise, size=tau_log.shape) if tau_noise > 0 else 0.0
    names = [f"{leg.name}.{jt.name}" for leg in true_robot.legs for jt in leg.model.joints]
    return {"t": t_log, "q": q_log, "tau": tau_log, "joint_names": np.array(names)}


def perturbed_description(text: str, robot, seed: int = 0, mass: float = 0.2, com: float = 0.01,
                          inertia: float = 0.3, motor: float = 0.5, friction: float = 0.5) -> str:
    """The description text with every link's mass x(1 +- mass), centre of mass +- com (m), inertia
    x(1 +- inertia) (one factor per link, so it stays a rigid body), rotor inertia x(1 +- motor) and joint
    friction, where described, x(1 +- friction), uniformly at random: a prior as far off as CAD data."""
    from .write import updated_text
    rng = np.random.default_rng(seed)
    values = {m.name: [{"mass": float(jt.link.mass) * (1 + rng.uniform(-mass, mass)),
                        "com": np.array([float(c) for c in jt.link.com]) + rng.uniform(-com, com, 3),
                        "inertia": np.array([[float(x) for x in r] for r in jt.link.inertia]) * (1 + rng.uniform(-inertia, inertia)),
                        "motor_inertia": float(jt.motor_inertia) * (1 + rng.uniform(-motor, motor))} for jt in m.joints]
              for m in robot.leg_models}
    for m in robot.leg_models:   # drawn after the rest, so that a description without friction keeps its prior
        if m.has_friction:
            for v, jt in zip(values[m.name], m.joints):
                v.update(viscous_friction=float(jt.viscous_friction or 0) * (1 + rng.uniform(-friction, friction)),
                         coulomb_friction=float(jt.coulomb_friction or 0) * (1 + rng.uniform(-friction, friction)))
    return updated_text(text, values, [f"perturbed copy of {robot.name} (seed {seed}): masses +-{100 * mass:g} %, "
                                       f"centres of mass +-{100 * com:g} cm, inertias +-{100 * inertia:g} %, "
                                       f"rotor inertias +-{100 * motor:g} %"
                                       + (f", joint friction +-{100 * friction:g} %" if any(m.has_friction for m in robot.leg_models) else "")])
