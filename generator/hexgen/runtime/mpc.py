"""The convex MPC of hx_mpc.h (hx_mpc_reference, hx_mpc_setup, hx_mpc_solve) for the ctypes harness,
mixed into HexgenLibrary (runtime/library.py) (MpcCalls). World frame, SI units, the state and force
conventions of hx_mpc.h."""

from __future__ import annotations

import ctypes
from dataclasses import dataclass

import numpy as np

STATE = 13
MAX_STEPS = 10    # HX_MPC_MAX_STEPS


@dataclass(frozen=True)
class MpcResult:
    """hx_mpc_setup's then hx_mpc_solve's status (the first that is not HX_OK), and the solve's outputs
    (zeros unless status is 0): the first step's forces f (L, 3), every step's (N, L, 3), the predicted
    states (N, 13), the QP's objective, size and active-set steps."""
    status: int
    f: np.ndarray
    horizon: np.ndarray
    predicted: np.ndarray
    objective: float
    unknowns: int
    rows: int
    iterations: int
    warm: int = 0     # 1: the warm start's guess (the previous solve's active set, repaired) was the optimum


def _structs(legs: int, real):
    ptr = ctypes.POINTER(real)

    class Model(ctypes.Structure):
        _fields_ = [("mass", real), ("com", real * 3), ("inertia", real * 9)]

    class Command(ctypes.Structure):
        _fields_ = [("vx", real), ("vy", real), ("yaw_rate", real), ("height", real)]

    class Input(ctypes.Structure):
        _fields_ = [("steps", ctypes.c_int), ("dt", real), ("x0", ptr), ("x_ref", ptr),
                    ("stance", ctypes.POINTER(ctypes.c_ubyte)), ("feet", ptr), ("weights", ptr),
                    ("force_weight", real), ("mu", real), ("sides", ctypes.c_int), ("f_min", real), ("f_max", real),
                    ("torque_jacobians", ptr), ("tau_offset", ptr), ("tau_max", ptr), ("warm_start", ctypes.c_int)]

    class Output(ctypes.Structure):
        _fields_ = [("f", real * (3 * legs)), ("horizon", real * (MAX_STEPS * legs * 3)),
                    ("predicted", real * (MAX_STEPS * STATE)), ("objective", real),
                    ("unknowns", ctypes.c_int), ("rows", ctypes.c_int), ("iterations", ctypes.c_int),
                    ("warm", ctypes.c_int)]
    class LegsInput(ctypes.Structure):
        _fields_ = [("q", ptr), ("qd", ptr), ("body_R", ptr), ("body_p", ptr), ("body_v", ptr), ("body_omega", ptr),
                    ("f_world", ptr), ("stance_mask", ctypes.c_uint), ("swing_start", ptr), ("swing_end", ptr),
                    ("swing_phase", ptr), ("swing_time", real), ("swing_height", real), ("kp", real), ("kd", real),
                    ("gravity", real), ("tau_max", ptr)]

    return Model, Command, Input, Output, LegsInput


def _legs_output(legs: int, joints: int, real):
    class LegsOutput(ctypes.Structure):
        _fields_ = [("tau", real * joints), ("foot_target", real * (3 * legs)), ("saturated_mask", ctypes.c_uint)]
    return LegsOutput


@dataclass(frozen=True)
class LegsResult:
    """hx_mpc_legs_step's status, torques (N*m), swing targets (body frame, m) and saturated legs (mask)."""
    status: int
    tau: np.ndarray
    foot_target: np.ndarray
    saturated_mask: int


class MpcCalls:
    """Mixed into HexgenLibrary: the MPC calls (present in folders generated since 2026-12-18)."""

    def _register_mpc(self, real) -> None:
        self.has_mpc = hasattr(self._lib, "hx_mpc_solve")
        if not self.has_mpc:
            return
        (self._mpc_model, self._mpc_command, self._mpc_input, self._mpc_output,
         self._legs_input) = _structs(self.num_legs, real)
        self._legs_output = _legs_output(self.num_legs, self.num_joints, real)
        for name in ("hx_mpc_workspace_bytes", "hx_mpc_output_bytes"):
            getattr(self._lib, name).restype = ctypes.c_ulong
        if ctypes.sizeof(self._mpc_output) != self._lib.hx_mpc_output_bytes():
            raise RuntimeError("hx_mpc_output's layout differs from the harness's: regenerate and rebuild")
        self._mpc_work = ctypes.create_string_buffer(self._lib.hx_mpc_workspace_bytes())
        for name in ("hx_mpc_reference", "hx_mpc_setup", "hx_mpc_solve", "hx_mpc_legs_step", "hx_mpc_swing_point",
                     "hx_mpc_foothold"):
            getattr(self._lib, name).restype = ctypes.c_int

    def _need_mpc(self):
        if not self.has_mpc:
            raise RuntimeError("this build has no hx_mpc_* (generated before 2026-12-18): regenerate it")

    def mpc_stand_model(self) -> tuple[float, np.ndarray, np.ndarray]:
        """hx_mpc_stand_model: (mass (kg), CoM from the platform CoG (3,), central inertia (3, 3))."""
        self._need_mpc()
        m = self._mpc_model.in_dll(self._lib, "hx_mpc_stand_model")
        return float(m.mass), np.array(m.com[:]), np.array(m.inertia[:]).reshape(3, 3)

    def mpc_reference(self, x0, command, steps: int, dt: float, gravity: float = 9.81):
        """hx_mpc_reference: (status, x_ref (steps, 13)); command = (vx, vy, yaw_rate, height)."""
        self._need_mpc()
        x0 = self._vector(x0, STATE)
        cmd = self._mpc_command(*[float(c) for c in command])
        out = np.full(max(int(steps), 1) * STATE, np.nan, dtype=self._dtype)
        status = self._lib.hx_mpc_reference(x0.ctypes.data_as(self._ptr), ctypes.byref(cmd), ctypes.c_int(int(steps)),
                                            self._real(dt), self._real(gravity), out.ctypes.data_as(self._ptr))
        return status, out.reshape(-1, STATE)

    def mpc_plan(self, model, x0, x_ref, stance, feet, dt: float, weights, force_weight: float, mu: float,
                 f_min: float, f_max: float, sides: int = 4, torque_jacobians=None, tau_offset=None,
                 tau_max=None, warm_start: bool = False) -> MpcResult:
        """hx_mpc_setup then hx_mpc_solve. model: (mass, com, inertia) as mpc_stand_model returns it;
        x_ref (N, 13); stance (N, L) of 0/1; feet (N, L, 3) relative to the CoM, world axes; torque_jacobians
        (L, 3, dof) world axes for the torque-limit rows (None: none), tau_offset, tau_max (L * dof);
        warm_start: start from the active set of this library's last successful plan (hx_mpc_solve)."""
        self._need_mpc()
        mass, com, inertia = model
        L = self.num_legs
        x_ref = np.asarray(x_ref, float).reshape(-1, STATE)
        N = len(x_ref)
        c_model = self._mpc_model(float(mass), (self._real * 3)(*np.asarray(com, float).reshape(3)),
                                  (self._real * 9)(*np.asarray(inertia, float).reshape(9)))
        arrays = {"x0": self._vector(x0, STATE), "x_ref": self._vector(x_ref, N * STATE),
                  "feet": self._vector(feet, N * L * 3), "weights": self._vector(weights, STATE)}
        torque = [self._vector(v, size) for v, size in ((torque_jacobians, L * 3 * self.leg_dof),
                                                         (tau_offset, self.num_joints), (tau_max, self.num_joints))]
        on = np.ascontiguousarray(np.asarray(stance, dtype=np.uint8).reshape(-1))
        if on.size != N * L:
            raise ValueError(f"stance: expected {N * L} values, got {on.size}")
        ptr = {k: v.ctypes.data_as(self._ptr) for k, v in arrays.items()}
        inp = self._mpc_input(N, float(dt), ptr["x0"], ptr["x_ref"], on.ctypes.data_as(ctypes.POINTER(ctypes.c_ubyte)),
                              ptr["feet"], ptr["weights"], float(force_weight), float(mu), int(sides), float(f_min),
                              float(f_max), *[None if a is None else a.ctypes.data_as(self._ptr) for a in torque],
                              int(bool(warm_start)))
        out = self._mpc_output()
        status = self._lib.hx_mpc_setup(ctypes.byref(c_model), ctypes.byref(inp), self._mpc_work)
        if status == 0:
            status = self._lib.hx_mpc_solve(self._mpc_work, ctypes.byref(out))
        steps = max(min(N, MAX_STEPS), 0)
        return MpcResult(status, np.array(out.f[:]).reshape(L, 3),
                         np.array(out.horizon[:]).reshape(MAX_STEPS, L, 3)[:steps],
                         np.array(out.predicted[:]).reshape(MAX_STEPS, STATE)[:steps], float(out.objective),
                         int(out.unknowns), int(out.rows), int(out.iterations), int(out.warm))

    def mpc_legs_step(self, q, qd, body_R, body_p, body_v, body_omega, f_world, stance, swing_start, swing_end,
                      swing_phase, swing_time: float, swing_height: float, kp: float, kd: float, gravity: float = 9.81,
                      tau_max=None) -> LegsResult:
        """hx_mpc_legs_step (hx_mpc_legs.h): world frame; stance an iterable of L booleans; body_omega world axes."""
        self._need_mpc()
        L, N = self.num_legs, self.num_joints
        arrays = [self._vector(v, size) for v, size in ((q, N), (qd, N), (body_R, 9), (body_p, 3), (body_v, 3),
                                                         (body_omega, 3), (f_world, 3 * L), (swing_start, 3 * L),
                                                         (swing_end, 3 * L), (swing_phase, L), (tau_max, N))]
        ptrs = [None if a is None else a.ctypes.data_as(self._ptr) for a in arrays]
        mask = sum(1 << j for j, on in enumerate(stance) if on)
        inp = self._legs_input(*ptrs[:7], mask, *ptrs[7:10], float(swing_time), float(swing_height), float(kp),
                               float(kd), float(gravity), ptrs[10])
        out = self._legs_output()
        status = self._lib.hx_mpc_legs_step(ctypes.byref(inp), ctypes.byref(out))
        return LegsResult(status, np.array(out.tau[:]), np.array(out.foot_target[:]).reshape(L, 3), int(out.saturated_mask))

    def mpc_swing_point(self, start, end, s: float, height: float):
        """hx_mpc_swing_point: (status, p (3,), dp/ds (3,)), world (m)."""
        self._need_mpc()
        a, b = self._vector(start, 3), self._vector(end, 3)
        p, dp = np.full(3, np.nan, self._dtype), np.full(3, np.nan, self._dtype)
        status = self._lib.hx_mpc_swing_point(a.ctypes.data_as(self._ptr), b.ctypes.data_as(self._ptr), self._real(s),
                                              self._real(height), p.ctypes.data_as(self._ptr), dp.ctypes.data_as(self._ptr))
        return status, p, dp

    def mpc_foothold(self, hip, v, v_command, stance_time: float, height: float, gravity: float = 9.81,
                     k_capture: float = 1.0, ground_z: float = 0.0):
        """hx_mpc_foothold: (status, p (3,)), world (m)."""
        self._need_mpc()
        a, b, c = self._vector(hip, 3), self._vector(v, 3), self._vector(v_command, 3)
        p = np.full(3, np.nan, self._dtype)
        status = self._lib.hx_mpc_foothold(a.ctypes.data_as(self._ptr), b.ctypes.data_as(self._ptr),
                                           c.ctypes.data_as(self._ptr), self._real(stance_time), self._real(height),
                                           self._real(gravity), self._real(k_capture), self._real(ground_z),
                                           p.ctypes.data_as(self._ptr))
        return status, p
