"""The MPC's model layer (issue 26, first part): the whole robot as one rigid body, the convex-MPC
linearisation and its discretisation, and the condensed horizon QP -- each against a reference that shares
no code with it: the NumPy Newton-Euler (hexapod) and Pinocchio's CRBA on the ORIGINAL URDF (A1, Solo12)
for the composite inertia; the matrix exponential and finite differences of the nonlinear rigid-body
equations written here for the dynamics; the uncondensed problem (states as unknowns) solved by clarabel
for the QP."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from hexgen.check.reference import RobotReference
from hexgen.emit.centroidal import centroidal_model, from_block, stand_angles
from hexgen.check.mpc_reference import continuous, discrete, rot_z
from hexgen.check.mpc_reference import Command, horizon_qp, reference_trajectory

from conftest import QUADRUPED


def test_composite_inertia_of_the_hexapod_against_the_numpy_newton_euler(paper):
    robot = paper[0]
    model = centroidal_model(robot)
    ref, q, N = RobotReference(robot), stand_angles(robot), robot.num_legs * robot.leg_dof
    block = np.column_stack([ref.inverse_dynamics(q, np.zeros(N), np.zeros(N), np.zeros(3 * robot.num_legs), np.zeros(3),
                                                  np.zeros(3), np.eye(3)[k - 3] if k >= 3 else np.zeros(3),
                                                  np.eye(3)[k] if k < 3 else np.zeros(3))[1] for k in range(6)])
    assert np.abs(model.block - block).max() <= 1e-10 * np.abs(block).max()
    links = sum(float(jt.link.mass) for leg in robot.legs for jt in leg.model.joints)
    assert model.mass == pytest.approx(float(robot.body.mass) + links, rel=1e-12)
    assert np.all(np.linalg.eigvalsh(model.inertia) > 0)
    # legs included: the composite inertia is not the platform's
    assert np.abs(model.inertia - np.array([[float(x) for x in r] for r in robot.body.inertia])).max() > 0.05 * np.abs(model.inertia).max()


@pytest.mark.parametrize("name", ["a1", "solo12"])
def test_composite_inertia_against_pinocchio_crba_on_the_original_urdf(name, request):
    import pinocchio as pin
    from hexgen.check.pinocchio_reference import PinocchioRobot
    robot = request.getfixturevalue(name)[0]
    q = stand_angles(robot) + np.random.default_rng(1).uniform(-0.2, 0.2, robot.num_legs * robot.leg_dof)
    model = centroidal_model(robot, q)
    p = PinocchioRobot(robot)
    config = p.configuration(p.free, p.q_free, q, np.array([0, 0, 0.5, 0, 0, 0, 1.0]))
    M = pin.crba(p.free, p.free.createData(), config)
    M = np.triu(M) + np.triu(M, 1).T
    want = from_block(M[:6, :6], q)                     # about the root link's origin, its axes
    assert model.mass == pytest.approx(want.mass, rel=1e-12)
    assert np.abs(model.com - (want.com - p.body_com)).max() <= 1e-12   # ours from the body origin (root CoG)
    assert np.abs(model.inertia - want.inertia).max() <= 1e-10 * np.abs(want.inertia).max()


def test_discretisation_is_the_exact_zero_order_hold():
    rng = np.random.default_rng(2)
    I = np.array([[0.12, 0.01, -0.004], [0.01, 0.35, 0.002], [-0.004, 0.002, 0.4]])
    feet = rng.uniform(-0.3, 0.3, (3, 3))
    for yaw, dt in [(0.0, 0.03), (1.1, 0.03), (-2.5, 0.01)]:
        A, B = continuous(yaw, 12.5, I, feet)
        n, m = A.shape[0], B.shape[1]
        big = scipy.linalg.expm(np.block([[A, B], [np.zeros((m, n)), np.zeros((m, m))]]) * dt)
        Ad, Bd = discrete(yaw, 12.5, I, feet, dt)
        assert np.abs(Ad - big[:n, :n]).max() <= 1e-13 and np.abs(Bd - big[:n, n:]).max() <= 1e-13


def _rigid_body_rates(x, u, mass, inertia, feet):
    """The nonlinear single-rigid-body equations (Z-Y-X Euler angles, world angular velocity), written out
    here: d/dt of (roll, pitch, yaw, p, omega, v, c) under foot forces u."""
    roll, pitch, yaw = x[0:3]
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    R = Rz @ Ry @ Rx
    E = np.column_stack([Rz @ Ry @ [1, 0, 0], Rz @ [0, 1, 0], [0, 0, 1]])     # omega = E (roll, pitch, yaw)'
    omega, Iw = x[6:9], R @ inertia @ R.T
    f = u.reshape(-1, 3)
    torque = sum(np.cross(r, fi) for r, fi in zip(feet, f))
    out = np.zeros(13)
    out[0:3] = np.linalg.solve(E, omega)
    out[3:6] = x[9:12]
    out[6:9] = np.linalg.solve(Iw, torque - np.cross(omega, Iw @ omega))
    out[9:12] = f.sum(axis=0) / mass + np.array([0, 0, x[12]])
    return out


def test_linearisation_against_finite_differences_of_the_rigid_body():
    """At the convex MPC's operating point -- level, not turning, the feet's forces without net moment -- the
    linear model is the Jacobian of the nonlinear equations (what it drops, omega x I omega and the tilt of
    the inertia, vanishes there), at any yaw."""
    mass, I = 12.5, np.array([[0.12, 0.01, -0.004], [0.01, 0.35, 0.002], [-0.004, 0.002, 0.4]])
    feet = np.array([[0.19, 0.13, -0.3], [0.19, -0.13, -0.3], [-0.19, 0.13, -0.3], [-0.19, -0.13, -0.3]])
    u = np.tile([0.0, 0.0, mass * 9.81 / 4], 4)
    for yaw in (0.0, 0.7, -2.9):
        x = np.concatenate([[0, 0, yaw], [0.1, -0.2, 0.3], [0, 0, 0], [0.4, 0.1, 0.0], [-9.81]])
        A, B = continuous(yaw, mass, I, feet)
        h = 1e-6
        fx = np.column_stack([(_rigid_body_rates(x + h * e, u, mass, I, feet) - _rigid_body_rates(x - h * e, u, mass, I, feet)) / (2 * h)
                              for e in np.eye(13)])
        fu = np.column_stack([(_rigid_body_rates(x, u + h * e, mass, I, feet) - _rigid_body_rates(x, u - h * e, mass, I, feet)) / (2 * h)
                              for e in np.eye(12)])
        assert np.abs(A - fx).max() <= 1e-6 and np.abs(B - fu).max() <= 1e-6 * np.abs(B).max()


@pytest.fixture(scope="module")
def quadruped_srb():
    from hexgen.description import load_robot
    return centroidal_model(load_robot(QUADRUPED))


def _trot(N=10, half=5):
    """Diagonal pairs (0, 3) and (1, 2) alternating every `half` steps."""
    stance = np.zeros((N, 4), bool)
    for k in range(N):
        stance[k, [0, 3] if (k // half) % 2 == 0 else [1, 2]] = True
    return stance


def _uncondensed_forces(model, x0, ref, stance, feet, dt, weights, force_weight, mu, f_min, f_max, sides=4,
                        torque=None):
    """(N, L, 3): the optimum of the problem with every state an unknown and the dynamics as equalities
    (rows written here, not hexgen.check.mpc_reference's), swing forces fixed at 0, solved by clarabel at 1e-11.
    torque: (J_w (L, 3, dof), tau_offset, tau_max) adds -tau_max <= tau_offset - J_w^T f <= tau_max per stance
    foot and step."""
    import qpsolvers
    opts = {"tol_gap_abs": 1e-11, "tol_gap_rel": 1e-11, "tol_feas": 1e-11, "tol_ktratio": 1e-9}
    N, L = stance.shape
    nx, nu = 13 * N, 3 * L * N
    P = np.zeros((nx + nu, nx + nu))
    P[:nx, :nx] = np.diag(np.tile(weights, N))
    P[nx:, nx:] = force_weight * np.eye(nu)
    q = np.concatenate([-np.tile(weights, N) * ref.reshape(-1), np.zeros(nu)])
    Aeq, beq = [], []
    for k in range(N):
        Ad, Bd = discrete(ref[k, 2], model.mass, model.inertia, feet[k], dt)   # every foot: swing columns unused
        row = np.zeros((13, nx + nu))
        row[:, 13 * k:13 * k + 13] = np.eye(13)
        if k > 0:
            row[:, 13 * (k - 1):13 * k] = -Ad
        row[:, nx + 3 * L * k:nx + 3 * L * (k + 1)] = -Bd
        Aeq.append(row)
        beq.append(Ad @ x0 if k == 0 else np.zeros(13))
        for i in range(L):
            if not stance[k, i]:
                r = np.zeros((3, nx + nu))
                r[:, nx + 3 * L * k + 3 * i:nx + 3 * L * k + 3 * i + 3] = np.eye(3)
                Aeq.append(r)
                beq.append(np.zeros(3))
    G, h = [], []
    angles = 2 * np.pi * np.arange(sides) / sides
    for k in range(N):
        for i in range(L):
            if stance[k, i]:
                c = nx + 3 * L * k + 3 * i
                for a in angles:                            # cos a fx + sin a fy <= mu cos(pi/k) fz
                    r = np.zeros(nx + nu)
                    r[c:c + 3] = [np.cos(a), np.sin(a), -mu * np.cos(np.pi / sides)]
                    G.append(r), h.append(0.0)
                for sign, bound in ((-1, -f_min), (1, f_max)):
                    r = np.zeros(nx + nu)
                    r[c + 2] = sign
                    G.append(r), h.append(bound)
                if torque is not None and torque[0] is not None:     # J_w^T f within offset -+ limit
                    J, offset, limit = (np.asarray(a, float) for a in torque)
                    dof = J.shape[2]
                    for col in range(dof):
                        joint = dof * i + col
                        for sign in (1, -1):
                            r = np.zeros(nx + nu)
                            r[c:c + 3] = sign * J[i][:, col]
                            G.append(r), h.append(limit[joint] + sign * offset[joint])
    z = qpsolvers.solve_qp(P, q, np.array(G) if G else None, np.array(h) if h else None, np.vstack(Aeq),
                           np.concatenate(beq), solver="clarabel", **opts)
    return z[nx:].reshape(N, L, 3)


def test_condensed_qp_equals_the_uncondensed_problem(quadruped_srb):
    """The condensed QP against the problem with every state an unknown and the dynamics as equalities,
    both solved by clarabel; and its prediction against a step-by-step rollout."""
    import qpsolvers
    model, N, dt, mu = quadruped_srb, 10, 0.03, 0.6
    x0 = np.concatenate([[0.02, -0.01, 0.3], [0, 0, 0.28], [0.05, 0, 0.1], [0.3, 0, 0], [-9.81]])
    ref = reference_trajectory(x0, Command(0.8, 0.1, 0.3, 0.3), N, dt)
    stance = _trot(N)
    base = np.array([[0.2, 0.15, -0.28], [0.2, -0.15, -0.28], [-0.2, 0.15, -0.28], [-0.2, -0.15, -0.28]])
    feet = np.array([base - [0.024 * k, 0, 0] for k in range(N)])
    weights = np.array([25, 25, 10, 1, 1, 50, 0, 0, 0.3, 0.2, 0.2, 0.1, 0])
    qp = horizon_qp(model, x0, ref, stance, feet, dt, weights, 1e-6, mu, 5.0, 300.0)
    opts = {"tol_gap_abs": 1e-11, "tol_gap_rel": 1e-11, "tol_feas": 1e-11, "tol_ktratio": 1e-9}
    U = qpsolvers.solve_qp(qp.H, qp.g, -qp.C, -qp.d, solver="clarabel", **opts)
    want = _uncondensed_forces(model, x0, ref, stance, feet, dt, weights, 1e-6, mu, 5.0, 300.0)
    got = qp.forces(U, 4)
    assert np.abs(got - want).max() <= 1e-6 * np.abs(want).max(), np.abs(got - want).max()
    assert np.all(got[~stance] == 0)
    assert got[..., 2][stance].min() >= 5.0 - 1e-6                   # the normal-force bound holds
    # prediction against the rollout of the discrete model
    x, roll = x0.copy(), []
    for k in range(N):
        on = stance[k]
        Ad, Bd = discrete(ref[k, 2], model.mass, model.inertia, feet[k][on], dt)
        x = Ad @ x + Bd @ got[k][on].reshape(-1)
        roll.append(x)
    assert np.abs(qp.predict(x0, U) - np.array(roll)).max() <= 1e-9
    # and it tracks: the predicted end height and forward speed near the command
    assert abs(roll[-1][5] - 0.3) < 0.02 and abs(roll[-1][9] - ref[-1][9]) < 0.1


def test_reference_trajectory_integrates_the_command():
    x0 = np.concatenate([[0, 0, 0.4], [1.0, 2.0, 0.3], np.zeros(6), [-9.81]])
    ref = reference_trajectory(x0, Command(1.0, 0.0, 0.5, 0.32), 40, 0.025)
    assert ref[-1, 2] == pytest.approx(0.4 + 0.5 * 1.0)
    # a turn at constant speed: the arc of radius v / yaw_rate
    centre = np.array([1.0, 2.0]) + 2.0 * np.array([-np.sin(0.4), np.cos(0.4)])
    assert np.abs(np.linalg.norm(ref[:, 3:5] - centre, axis=1) - 2.0).max() <= 1e-4
    assert np.allclose(ref[:, 5], 0.32) and np.allclose(ref[:, 12], -9.81)
    assert np.allclose(ref[:, 9:11], np.column_stack([np.cos(ref[:, 2]), np.sin(ref[:, 2])]))


def test_horizon_qp_refuses_what_it_cannot_mean(quadruped_srb):
    x0 = np.zeros(13)
    ref = np.zeros((4, 13))
    stance, feet = np.ones((4, 4), bool), np.zeros((4, 4, 3))
    w = np.ones(13)
    for kw in ({"dt": 0.0}, {"mu": -1.0}, {"f_min": 10.0, "f_max": 5.0}, {"sides": 2}):
        args = dict(dt=0.03, weights=w, force_weight=1e-6, mu=0.5, f_min=0.0, f_max=100.0) | kw
        with pytest.raises(ValueError):
            horizon_qp(quadruped_srb, x0, ref, stance, feet, **args)
    with pytest.raises(ValueError):
        horizon_qp(quadruped_srb, x0, ref[:3], stance, feet, 0.03, w, 1e-6, 0.5, 0.0, 100.0)
    for bad in (np.nan, np.inf):
        for which in ("x0", "ref", "feet", "w"):
            args = {"x0": x0.copy(), "ref": ref.copy(), "feet": feet.copy(), "w": w.copy()}
            args[which].flat[3] = bad
            with pytest.raises(ValueError, match="finite|weights"):
                horizon_qp(quadruped_srb, args["x0"], args["ref"], stance, args["feet"], 0.03, args["w"], 1e-6, 0.5, 0.0, 100.0)
    with pytest.raises(ValueError, match="weights"):
        horizon_qp(quadruped_srb, x0, ref, stance, feet, 0.03, -w, 1e-6, 0.5, 0.0, 100.0)


def test_a_schedule_without_stance_and_an_unreachable_height(quadruped_srb):
    """Degenerate horizons: no foot down for a step (a flight phase) leaves that step without unknowns and
    the QP still well posed; a normal-force ceiling below the weight makes the height unreachable, and the
    optimum then holds every f_z at that ceiling (clarabel agrees)."""
    import qpsolvers
    model, N, dt = quadruped_srb, 6, 0.03
    x0 = np.concatenate([np.zeros(3), [0, 0, 0.3], np.zeros(6), [-9.81]])
    ref = reference_trajectory(x0, Command(0.0, 0.0, 0.0, 0.3), N, dt)
    feet = np.tile(np.array([[0.2, 0.15, -0.3], [0.2, -0.15, -0.3], [-0.2, 0.15, -0.3], [-0.2, -0.15, -0.3]]), (N, 1, 1))
    stance = np.ones((N, 4), bool)
    stance[2] = False                                            # flight
    w = np.array([1, 1, 1, 0, 0, 50, 0, 0, 0, 0, 0, 1, 0], float)
    qp = horizon_qp(model, x0, ref, stance, feet, dt, w, 1e-6, 0.6, 1.0, 500.0)
    assert len(qp.g) == 3 * 4 * (N - 1) and all(k != 2 for k, _ in qp.blocks)
    assert np.all(np.linalg.eigvalsh(qp.H) > 0)
    ceiling = 0.2 * model.mass * 9.81                            # four feet can carry 80 % of the weight
    low = horizon_qp(model, x0, ref, np.ones((N, 4), bool), feet, dt, w, 1e-6, 0.6, 1.0, ceiling)
    U = qpsolvers.solve_qp(low.H, low.g, -low.C, -low.d, solver="clarabel")
    assert np.allclose(low.forces(U, 4)[..., 2], ceiling, rtol=1e-4)


def test_gaits_schedule_the_feet_as_named():
    from hexgen.locomotion.gait import quadruped_gait
    feet = np.array([[0.2, 0.13, -0.3], [0.2, -0.13, -0.3], [-0.2, 0.13, -0.3], [-0.2, -0.13, -0.3]])  # FL FR RL RR
    ts = np.linspace(0, 0.6, 601)
    for name, together in (("trot", [(0, 3), (1, 2)]), ("pace", [(0, 2), (1, 3)]), ("bound", [(0, 1), (2, 3)])):
        g = quadruped_gait(name, feet, 0.3)
        on = np.array([g.stance(t) for t in ts])
        for a, b in together:
            assert np.array_equal(on[:, a], on[:, b]), name            # the pair moves together
        assert not np.any(on[:, together[0][0]] & on[:, together[1][0]]), name   # the pairs alternate
        assert abs(on.mean() - 0.5) < 0.01                              # duty 0.5
    flight = quadruped_gait("bound", feet, 0.3, duty=0.4)
    on = np.array([flight.stance(t) for t in ts])
    assert np.any(~on.any(axis=1)) and abs(on.mean() - 0.4) < 0.01      # flight phases
    sched = quadruped_gait("trot", feet, 0.3).schedule(0.0, 10, 0.03)
    assert sched.shape == (10, 4) and sched[:5, 0].all() and not sched[5:, 0].any()
    with pytest.raises(ValueError):
        quadruped_gait("gallop", feet)
    with pytest.raises(ValueError):
        quadruped_gait("trot", feet[:3])


def test_swing_trajectory_and_foothold():
    from hexgen.locomotion.gait import raibert_foothold, swing_point
    a, b = np.array([0.1, 0.2, 0.0]), np.array([0.3, 0.15, 0.02])
    s = np.linspace(0, 1, 2001)
    pts = np.array([swing_point(a, b, x, 0.08)[0] for x in s])
    der = np.array([swing_point(a, b, x, 0.08)[1] for x in s])
    assert np.allclose(pts[0], a) and np.allclose(pts[-1], b)
    assert np.allclose(der[0, :2], 0) and np.allclose(der[-1, :2], 0)          # no horizontal speed at the ends
    assert abs(pts[:, 2].max() - (0.01 + 0.08)) < 1e-3                          # lifted by the height at mid-swing
    fd = np.gradient(pts, s, axis=0)
    assert np.abs(fd[5:-5] - der[5:-5]).max() < 1e-4                            # derivative against differences
    hip = np.array([1.0, 0.1, 0.3])
    assert np.allclose(raibert_foothold(hip, [1.0, 0, 0], [1.0, 0, 0], 0.15, 0.3), [1.075, 0.1, 0.0])
    pushed = raibert_foothold(hip, [1.0, 0.5, 0], [1.0, 0, 0], 0.15, 0.3)
    assert pushed[1] > 0.1 + 0.5 * 0.075                                        # steps into a sideways push
