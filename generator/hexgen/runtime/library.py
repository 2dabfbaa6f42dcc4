"""The library loader: load a built libhexgen.so and call every public function with numpy arrays.

    model = HexgenLibrary("build/libhexgen.so", "generated/hexgen.json")
    p = model.leg_fk(0, q)                      # raises HexgenStatusError on a non-zero status
    status, (p,) = model.call("hx_leg_fk", 0, q) # raw status, no exception

Frames, units and signs are those of hexgen.h. Double and float builds are both driven (the manifest says which).
"""

from __future__ import annotations

import ctypes
import json
from pathlib import Path

import numpy as np

from .errors import HexgenStatusError
from .mpc import MpcCalls
from .regressor import RegressorCalls
from .warm import WarmStartCalls


class FdpResult:
    """Output of hx_fdp_solve (see hx_fdp.h): status, forces f (L x 3), tau, cone margins, objective, residual."""

    def __init__(self, status, f, tau, cone_margin, objective, residual, iterations):
        self.status, self.f, self.tau, self.cone_margin = status, f, tau, cone_margin
        self.objective, self.residual, self.iterations = objective, residual, iterations


def _fdp_structs(num_legs: int, num_joints: int, real):
    ptr = ctypes.POINTER(real)

    class Input(ctypes.Structure):
        _fields_ = [("contact_mask", ctypes.c_uint), ("fixed_mask", ctypes.c_uint), ("transfer", real),
                    ("f_prev", ptr), ("foot", ptr), ("q", ptr), ("jacobians", ptr), ("wrench", ptr), ("mu", real),
                    ("tau_max", ptr), ("tau_offset", ptr), ("objective", ctypes.c_int), ("weights", ptr),
                    ("sides", ctypes.c_int), ("f_min", real)]

    class Output(ctypes.Structure):
        _fields_ = [("f", real * (3 * num_legs)), ("tau", real * num_joints),
                    ("cone_margin", real * num_legs), ("objective", real),
                    ("residual", real), ("iterations", ctypes.c_int)]
    return Input, Output


OBJECTIVES = {"force": 0, "torque": 1}


def _control_structs(num_legs: int, num_joints: int, real):
    ptr = ctypes.POINTER(real)

    class Input(ctypes.Structure):
        _fields_ = [("q", ptr), ("qd", ptr), ("x_d", ptr), ("xd_d", ptr), ("xdd_d", ptr), ("gravity", ptr),
                    ("omega", ptr), ("domega", ptr), ("accel", ptr), ("wrench_ext", ptr), ("kp", ptr), ("kv", ptr),
                    ("contact_mask", ctypes.c_uint), ("fixed_mask", ctypes.c_uint), ("transfer", real),
                    ("f_prev", ptr), ("mu", real), ("tau_max", ptr), ("sides", ctypes.c_int), ("f_min", real),
                    ("damping", real), ("platform_servo", ctypes.c_int), ("q_posture", ptr),
                    ("posture_kp", real), ("posture_kv", real)]

    class Output(ctypes.Structure):
        _fields_ = [("tau", real * num_joints), ("f", real * (3 * num_legs)), ("x", real * (3 * num_legs)),
                    ("xd", real * (3 * num_legs)), ("qdd", real * num_joints), ("platform_accel", real * 3),
                    ("platform_domega", real * 3), ("wrench", real * 6),
                    ("cone_margin", real * num_legs), ("residual", real), ("saturated_mask", ctypes.c_uint),
                    ("singular_mask", ctypes.c_uint), ("fdp_status", ctypes.c_int), ("fdp_iterations", ctypes.c_int)]
    return Input, Output


class ControlResult:
    """Output of hx_control_step (see hx_control.h); arrays leg-major, body frame, SI."""

    def __init__(self, status: int, out):
        self.status = status
        self.tau = np.array(out.tau)
        self.f = np.array(out.f)
        self.x = np.array(out.x)
        self.xd = np.array(out.xd)
        self.qdd = np.array(out.qdd)
        self.platform_accel = np.array(out.platform_accel)
        self.platform_domega = np.array(out.platform_domega)
        self.wrench = np.array(out.wrench)
        self.cone_margin = np.array(out.cone_margin)
        self.residual = float(out.residual)
        self.saturated_mask = int(out.saturated_mask)
        self.singular_mask = int(out.singular_mask)
        self.fdp_status = int(out.fdp_status)
        self.fdp_iterations = int(out.fdp_iterations)


class HexgenLibrary(RegressorCalls, WarmStartCalls, MpcCalls):
    """One loaded build of a generated model."""

    def __init__(self, library: str | Path, manifest: str | Path):
        info = json.loads(Path(manifest).read_text())
        self.precision: str = info.get("real", "double")
        real = {"double": ctypes.c_double, "float": ctypes.c_float}[self.precision]
        self._dtype = np.float64 if self.precision == "double" else np.float32
        self._ptr = ctypes.POINTER(real)
        self._real = real
        self.num_legs: int = info["num_legs"]
        self.leg_dof: int = info["leg_dof"]
        self.leg_names: list[str] = info["legs"]
        self.num_joints = self.num_legs * self.leg_dof
        self._lib = ctypes.CDLL(str(Path(library).resolve()))
        self._lib.hx_status_string.restype = ctypes.c_char_p
        self._lib.hx_status_string.argtypes = [ctypes.c_int]
        n, L = self.leg_dof, self.num_legs
        self._kinematics_size = 3 + 3 * n + 3            # hx_leg_kinematics_t: p, J, jdot_qd
        self._model_size = self._kinematics_size + n * n + n     # hx_leg_model_t: p, J, jdot_qd, M, h
        # name -> (takes leg index, input sizes, output sizes)
        self._signatures = {
            "hx_leg_fk": (True, (n,), (3,)),
            "hx_leg_jacobian": (True, (n,), (3 * n,)),
            "hx_leg_jdot_qd": (True, (n, n), (3,)),
            "hx_leg_mass_matrix": (True, (n,), (n * n,)),
            "hx_leg_kinetic_energy": (True, (n, n), (1,)),
            "hx_leg_bias": (True, (n, n, 3), (n,)),
            "hx_leg_inverse_dynamics": (True, (n, n, n, 3, 3), (n,)),
            "hx_leg_forward_dynamics": (True, (n, n, n, 3, 3), (n,)),
            "hx_leg_ik": (True, (3,), (n,)),
            "hx_robot_inverse_dynamics": (False, (n * L, n * L, n * L, 3 * L, 3, 3, 3, 3), (n * L, 6)),
            "hx_robot_inverse_dynamics_unloaded": (False, (n * L, n * L, n * L, 3, 3, 3, 3), (n * L, 6)),
            "hx_leg_kinematics": (True, (n, n), (self._kinematics_size,)),
            "hx_robot_kinematics": (False, (n * L, n * L), (self._kinematics_size * L,)),
            "hx_leg_model": (True, (n, n, 3), (self._model_size,)),
            "hx_robot_model": (False, (n * L, n * L, 3), (self._model_size * L,)),
        }
        if hasattr(self._lib, "hx_leg_inverse_dynamics_derivatives"):   # generated since 2026-12-18 (issue 27)
            self._signatures["hx_leg_inverse_dynamics_derivatives"] = (True, (n, n, n, 3, 3), (n * n, n * n, 3 * n))
            self._signatures["hx_leg_forward_dynamics_derivatives"] = (True, (n, n, n, 3, 3), (n * n, n * n, n * n))
        if hasattr(self._lib, "hx_legs_inverse_dynamics"):   # absent from folders generated before 2026-12-15
            self._signatures["hx_legs_inverse_dynamics"] = (False, (n * L, n * L, n * L, 3, 3 * L), (n * L,))
        self._register_regressors(info)
        self._fdp_input, self._fdp_output = _fdp_structs(L, n * L, real)
        self._lib.hx_fdp_workspace_bytes.restype = ctypes.c_ulong
        self._fdp_work = ctypes.create_string_buffer(self._lib.hx_fdp_workspace_bytes())
        self._lib.hx_fdp_solve.restype = ctypes.c_int
        self._control_input, self._control_output = _control_structs(L, n * L, real)
        self._lib.hx_control_workspace_bytes.restype = ctypes.c_ulong
        self._control_work = ctypes.create_string_buffer(self._lib.hx_control_workspace_bytes())
        self._lib.hx_control_step.restype = ctypes.c_int
        self._register_mpc(real)
        for name, (has_leg, ins, outs) in self._signatures.items():
            fn = getattr(self._lib, name)
            fn.restype = ctypes.c_int
            fn.argtypes = ([ctypes.c_int] if has_leg else []) + [self._ptr] * (len(ins) + len(outs))

    def status_string(self, status: int) -> str:
        return self._lib.hx_status_string(status).decode()

    def call(self, name: str, *args, null: tuple[int, ...] = ()):
        """Raw call: returns (status, outputs). ``null`` lists argument positions to pass as NULL."""
        has_leg, ins, outs = self._signatures[name]
        c_args: list = []
        if has_leg:
            c_args.append(int(args[0]))
            args = args[1:]
        if len(args) != len(ins):
            raise TypeError(f"{name} takes {len(ins)} arrays, got {len(args)}")
        keep = []
        for k, (a, size) in enumerate(zip(args, ins)):
            arr = np.ascontiguousarray(np.asarray(a, dtype=self._dtype).reshape(-1))
            if arr.size != size:
                raise ValueError(f"{name}: argument {k} has {arr.size} values, expected {size}")
            keep.append(arr)
            c_args.append(None if k in null else arr.ctypes.data_as(self._ptr))
        results = [np.full(size, np.nan, dtype=self._dtype) for size in outs]   # the C side must overwrite every entry
        for k, r in enumerate(results):
            c_args.append(None if (len(ins) + k) in null else r.ctypes.data_as(self._ptr))
        status = getattr(self._lib, name)(*c_args)
        return status, results

    def _checked(self, name: str, *args):
        status, results = self.call(name, *args)
        if status != 0:
            raise HexgenStatusError(name, status, self.status_string(status))
        return results

    # -- typed conveniences (body frame, SI; see hexgen.h) --
    def leg_fk(self, leg, q):
        return self._checked("hx_leg_fk", leg, q)[0]

    def leg_jacobian(self, leg, q):
        return self._checked("hx_leg_jacobian", leg, q)[0].reshape(3, self.leg_dof)

    def leg_jdot_qd(self, leg, q, qd):
        return self._checked("hx_leg_jdot_qd", leg, q, qd)[0]

    def leg_mass_matrix(self, leg, q):
        return self._checked("hx_leg_mass_matrix", leg, q)[0].reshape(self.leg_dof, self.leg_dof)

    def leg_kinetic_energy(self, leg, q, qd):
        return float(self._checked("hx_leg_kinetic_energy", leg, q, qd)[0][0])

    def leg_bias(self, leg, q, qd, g):
        return self._checked("hx_leg_bias", leg, q, qd, g)[0]

    def leg_inverse_dynamics(self, leg, q, qd, qdd, g, f):
        return self._checked("hx_leg_inverse_dynamics", leg, q, qd, qdd, g, f)[0]

    def leg_forward_dynamics(self, leg, q, qd, tau, g, f):
        return self._checked("hx_leg_forward_dynamics", leg, q, qd, tau, g, f)[0]

    def _split_model(self, flat):
        """Flat hx_leg_model_t (or its leading hx_leg_kinematics_t part) -> dict of named arrays."""
        n = self.leg_dof
        cuts = np.cumsum([3, 3 * n, 3, n * n])
        p, J, a, M, h = np.split(flat, cuts)
        parts = {"p": p, "J": J.reshape(3, n), "jdot_qd": a}
        if flat.size == self._model_size:
            parts.update(M=M.reshape(n, n), h=h)
        return parts

    def leg_kinematics(self, leg, q, qd):
        """hx_leg_kinematics: dict with p, J, jdot_qd (body frame)."""
        return self._split_model(self._checked("hx_leg_kinematics", leg, q, qd)[0])

    def robot_kinematics(self, q, qd):
        """hx_robot_kinematics: one dict per leg."""
        flat = self._checked("hx_robot_kinematics", q, qd)[0]
        return [self._split_model(chunk) for chunk in np.split(flat, self.num_legs)]

    def leg_model(self, leg, q, qd, g):
        """hx_leg_model: dict with p, J, jdot_qd, M, h (body frame)."""
        return self._split_model(self._checked("hx_leg_model", leg, q, qd, g)[0])

    def robot_model(self, q, qd, g):
        """hx_robot_model: one dict per leg."""
        flat = self._checked("hx_robot_model", q, qd, g)[0]
        return [self._split_model(chunk) for chunk in np.split(flat, self.num_legs)]

    def leg_ik(self, leg, p):
        return self._checked("hx_leg_ik", leg, p)[0]

    def robot_inverse_dynamics(self, q, qd, qdd, f, g, omega, domega, accel):
        tau, wrench = self._checked("hx_robot_inverse_dynamics", q, qd, qdd, f, g, omega, domega, accel)
        return tau, wrench

    def _vector(self, v, size):
        if v is None:
            return None
        a = np.ascontiguousarray(np.asarray(v, dtype=self._dtype).reshape(-1))
        if a.size != size:
            raise ValueError(f"expected {size} values, got {a.size}")
        return a

    def control_step(self, q, qd, x_d, xd_d, xdd_d, gravity, kp, kv, contact, mu, *, omega=(0, 0, 0),
                     domega=(0, 0, 0), accel=(0, 0, 0), wrench_ext=None, fixed=(), transfer=1.0, f_prev=None,
                     tau_max=None, sides=0, f_min=0.0, damping=0.0, platform_servo=True, q_posture=None,
                     posture_kp=0.0, posture_kv=0.0, warm=None) -> ControlResult:
        """hx_control_step (hx_control.h). ``contact``/``fixed``: leg indices or int masks; kp, kv scalars or
        one per foot axis; warm: a fdp_warm_start() (hx_control_step_warm). Returns a ControlResult whatever
        the status."""
        L, N = self.num_legs, self.num_joints

        def mask(v):
            return int(v) if isinstance(v, (int, np.integer)) else sum(1 << int(j) for j in v)
        keep = {k: self._vector(v, size) for k, v, size in (
            ("q", q, N), ("qd", qd, N), ("x_d", x_d, 3 * L), ("xd_d", xd_d, 3 * L), ("xdd_d", xdd_d, 3 * L),
            ("gravity", gravity, 3), ("omega", omega, 3), ("domega", domega, 3), ("accel", accel, 3),
            ("wrench_ext", wrench_ext, 6), ("kp", np.broadcast_to(kp, (3 * L,)), 3 * L),
            ("kv", np.broadcast_to(kv, (3 * L,)), 3 * L), ("f_prev", f_prev, 3 * L), ("tau_max", tau_max, N),
            ("q_posture", q_posture, N))}
        ptr = {k: (None if v is None else v.ctypes.data_as(self._ptr)) for k, v in keep.items()}
        inp = self._control_input(ptr["q"], ptr["qd"], ptr["x_d"], ptr["xd_d"], ptr["xdd_d"], ptr["gravity"],
                                  ptr["omega"], ptr["domega"], ptr["accel"], ptr["wrench_ext"], ptr["kp"], ptr["kv"],
                                  mask(contact), mask(fixed), float(transfer), ptr["f_prev"], float(mu),
                                  ptr["tau_max"], int(sides), float(f_min), float(damping), int(platform_servo),
                                  ptr["q_posture"], float(posture_kp), float(posture_kv))
        out = self._control_output()
        status = (self._lib.hx_control_step_warm(ctypes.byref(inp), ctypes.byref(out), self._control_work,
                                                 ctypes.byref(warm.state)) if warm is not None else
                  self._lib.hx_control_step(ctypes.byref(inp), ctypes.byref(out), self._control_work))
        return ControlResult(status, out)

    def fdp_solve(self, contact, foot, q, wrench, mu, *, fixed=(), transfer=1.0, f_prev=None, tau_max=None,
                  tau_offset=None, objective="force", weights=None, sides=0, f_min=0.0, jacobians=None,
                  warm=None) -> FdpResult:
        """Force distribution (hx_fdp.h). ``contact``/``fixed``: iterables of leg indices (or int masks);
        warm: a fdp_warm_start() carried from call to call (hx_fdp_solve_warm).

        Returns an FdpResult whatever the status (outputs are as the C leaves them: zeros on error,
        the fallback on HX_ERR_INFEASIBLE).
        """
        L, N = self.num_legs, self.num_joints

        def mask(v):
            return int(v) if isinstance(v, (int, np.integer)) else sum(1 << int(j) for j in v)

        keep = {k: self._vector(v, size) for k, v, size in (("f_prev", f_prev, 3 * L), ("foot", foot, 3 * L), ("q", q, N),
                                                    ("wrench", wrench, 6), ("tau_max", tau_max, N),
                                                    ("tau_offset", tau_offset, N), ("weights", weights, 3 * L),
                                                    ("jacobians", jacobians, 3 * N))}
        ptr = {k: (None if v is None else v.ctypes.data_as(self._ptr)) for k, v in keep.items()}
        inp = self._fdp_input(mask(contact), mask(fixed), float(transfer), ptr["f_prev"], ptr["foot"], ptr["q"],
                              ptr["jacobians"], ptr["wrench"], float(mu), ptr["tau_max"], ptr["tau_offset"],
                              OBJECTIVES.get(objective, objective) if isinstance(objective, str) else int(objective),
                              ptr["weights"], int(sides), float(f_min))
        out = self._fdp_output()
        status = (self._lib.hx_fdp_solve_warm(ctypes.byref(inp), ctypes.byref(out), self._fdp_work,
                                              ctypes.byref(warm.state)) if warm is not None else
                  self._lib.hx_fdp_solve(ctypes.byref(inp), ctypes.byref(out), self._fdp_work))
        return FdpResult(status, np.array(out.f).reshape(L, 3), np.array(out.tau), np.array(out.cone_margin),
                         out.objective, out.residual, out.iterations)
