"""The ctypes calls of hx_regressor.h, mixed into HexgenLibrary (runtime/library.py) (absent from folders generated
before it: then no method here is registered and max_base_parameters is 0)."""

from __future__ import annotations

import ctypes

import numpy as np

from .errors import HexgenStatusError


class RegressorCalls:
    """hx_leg_regressor / hx_robot_regressor and the base-parameter names and values."""

    def _register_regressors(self, info: dict) -> None:
        n, N = self.leg_dof, self.num_joints
        self.max_base_parameters: int = info.get("max_base_parameters", 0)
        self.robot_base_parameter_count: int = info.get("robot_base_parameters", 0)
        lib = self._lib
        if self.max_base_parameters:
            nb = self.max_base_parameters
            self._signatures["hx_leg_regressor"] = (True, (n, n, n, 3), (n * nb,))
            self._signatures["hx_leg_base_parameters"] = (True, (), (nb,))
            lib.hx_leg_base_parameter_count.restype = ctypes.c_int
            lib.hx_leg_base_parameter_count.argtypes = [ctypes.c_int]
            lib.hx_leg_base_parameter_name.restype = ctypes.c_char_p
            lib.hx_leg_base_parameter_name.argtypes = [ctypes.c_int, ctypes.c_int]
        if self.robot_base_parameter_count:
            nr = self.robot_base_parameter_count
            self._signatures["hx_robot_regressor"] = (False, (N, N, N, 3, 3, 3, 3), ((N + 6) * nr,))
            self._signatures["hx_robot_base_parameters"] = (False, (), (nr,))
            lib.hx_robot_base_parameter_name.restype = ctypes.c_char_p
            lib.hx_robot_base_parameter_name.argtypes = [ctypes.c_int]

    def leg_base_parameter_names(self, leg) -> list[str]:
        count = self._lib.hx_leg_base_parameter_count(int(leg))
        if count < 0:
            raise HexgenStatusError("hx_leg_base_parameter_count", -count, self.status_string(-count))
        return [self._lib.hx_leg_base_parameter_name(int(leg), k).decode() for k in range(count)]

    def leg_base_parameters(self, leg) -> np.ndarray:
        """The description's base parameters of the leg (hx_regressor.h), one per name."""
        nb = len(self.leg_base_parameter_names(leg))
        return self._checked("hx_leg_base_parameters", leg)[0][:nb]

    def leg_regressor(self, leg, q, qd, qdd, g) -> np.ndarray:
        """Y_b (n x nb): tau = Y_b pi_b on a fixed body, foot unloaded (hx_regressor.h)."""
        nb = len(self.leg_base_parameter_names(leg))
        Y = self._checked("hx_leg_regressor", leg, q, qd, qdd, g)[0].reshape(self.leg_dof, self.max_base_parameters)
        return Y[:, :nb]

    def robot_base_parameter_names(self) -> list[str]:
        return [self._lib.hx_robot_base_parameter_name(k).decode() for k in range(self.robot_base_parameter_count)]

    def robot_base_parameters(self) -> np.ndarray:
        """The description's full-robot base parameters (platform first), one per name."""
        return self._checked("hx_robot_base_parameters")[0]

    def robot_regressor(self, q, qd, qdd, g, omega, domega, accel) -> np.ndarray:
        """Y ((N + 6) x nr): [tau; W] = Y pi_r with every foot unloaded (hx_regressor.h)."""
        Y = self._checked("hx_robot_regressor", q, qd, qdd, g, omega, domega, accel)[0]
        return Y.reshape(self.num_joints + 6, self.robot_base_parameter_count)
