"""The warm-start memory of hx_fdp_solve_warm / hx_control_step_warm (hx_fdp.h) for the ctypes harness,
mixed into HexgenLibrary (runtime/library.py) (WarmStartCalls)."""

from __future__ import annotations

import ctypes


class FdpWarmStart:
    """One hx_fdp_warm, zeroed: pass it to HexgenLibrary.fdp_solve / control_step as ``warm=`` every call
    of one problem sequence. ``hits``: calls the remembered active set solved; ``misses``: solved cold."""

    def __init__(self, lib, max_rows: int):
        class State(ctypes.Structure):
            _fields_ = [("key", ctypes.c_uint), ("count", ctypes.c_int), ("rows", ctypes.c_int * max_rows),
                        ("hits", ctypes.c_long), ("misses", ctypes.c_long)]
        lib.hx_fdp_warm_bytes.restype = ctypes.c_ulong
        if ctypes.sizeof(State) != lib.hx_fdp_warm_bytes():
            raise RuntimeError("hx_fdp_warm's layout differs from the harness's: regenerate and rebuild")
        self.state = State()

    @property
    def hits(self) -> int:
        return self.state.hits

    @property
    def misses(self) -> int:
        return self.state.misses

    @property
    def active_rows(self) -> list[int]:
        return list(self.state.rows[:self.state.count])


class WarmStartCalls:
    """Mixed into HexgenLibrary (runtime/library.py): a fresh warm-start memory for its fdp_solve / control_step."""

    def fdp_warm_start(self) -> FdpWarmStart:
        """A zeroed hx_fdp_warm for fdp_solve(warm=...) / control_step(warm=...)."""
        L, n = self.num_legs, self.leg_dof
        return FdpWarmStart(self._lib, 6 + L * (8 + 1 + 2 * n))   # HX_QP_MAX_M with HX_FDP_MAX_SIDES = 8
