"""The ctypes runtime: a built libhexgen.so driven from Python with numpy arrays.

    model = HexgenLibrary("build/libhexgen.so", "generated/hexgen.json")
    p = model.leg_fk(0, q)                      # raises HexgenStatusError on a non-zero status
    status, (p,) = model.call("hx_leg_fk", 0, q) # raw status, no exception

Layers: ``errors`` (the status exception) <- ``regressor``, ``warm`` and ``mpc`` (call groups of hx_regressor.h,
of the warm-started force distribution and of hx_mpc.h, mixed in) <- ``library`` (HexgenLibrary: loading, signatures, the
leg, robot, force-distribution and control calls). Frames, units and signs are those of hexgen.h.
"""

from .errors import HexgenStatusError
from .library import ControlResult, FdpResult, HexgenLibrary

__all__ = ["ControlResult", "FdpResult", "HexgenLibrary", "HexgenStatusError"]
