"""The warm-start memory of hx_fdp_solve_warm / hx_control_step_warm (hx_fdp.h) for the ctypes harness."""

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
