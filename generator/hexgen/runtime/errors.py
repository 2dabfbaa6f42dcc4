"""What every call group of the runtime raises: a C entry point's non-zero status."""

from __future__ import annotations


class HexgenStatusError(RuntimeError):
    """``function`` returned ``status`` (an HX_ERR_* code of hexgen.h); the message is hx_status_string's."""

    def __init__(self, function: str, status: int, message: str):
        self.function, self.status = function, status
        super().__init__(f"{function} returned {status}: {message}")
