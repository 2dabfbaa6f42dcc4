"""`hexgen import`: a URDF file -> a hexgen description (TOML text), in four plain steps.

read (urdf_read: parse and check) -> find the legs (urdf_legs: merge fixed links, find the serial
chains and the feet) -> MDH rows (urdf_mdh: frames and inertias) -> TOML text (urdf_toml). The text is
then loaded by the ordinary loader, so an imported robot passes exactly the checks a hand-written one does.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .urdf_legs import find_legs
from .urdf_mdh import legs_to_mdh
from .urdf_read import read_urdf
from .urdf_toml import description_text


@dataclass(frozen=True)
class ImportResult:
    text: str                  # the description
    summary: tuple[str, ...]   # what was found, one line each
    seconds: float


def import_urdf(path: str | Path, *, legs: tuple[str, ...] = (), freeze: dict[str, float] | None = None,
                foot_offset: np.ndarray | None = None, toml_dir: Path | None = None,
                command: str = "hexgen import") -> ImportResult:
    """Import ``path``. ``toml_dir``: the folder the text will be written to (relative URDF path);
    None writes the absolute path (an in-memory import, e.g. `hexgen generate ROBOT.urdf`)."""
    start = time.perf_counter()
    urdf = read_urdf(path)
    layout = find_legs(urdf, legs, freeze, foot_offset)
    origin, mdh = legs_to_mdh(layout)
    text = description_text(urdf, layout, origin, mdh, toml_dir, command)
    summary = [f"{urdf.path.name}: robot {urdf.name!r}, root link {urdf.root!r}, {len(urdf.links)} links, {len(urdf.joints)} joints",
               f"platform: {layout.base.mass:.4g} kg" + (f" ({len(layout.base.merged)} fixed links merged)" if layout.base.merged else ""),
               f"{len(layout.legs)} legs of {len(layout.legs[0].joints)} joints: " + ", ".join(c.name for c in layout.legs)]
    summary += [f"  {c.name}: {' -> '.join(j.name for j in c.joints)}; foot: {c.foot_choice}" for c in layout.legs]
    if layout.frozen:
        summary.append("frozen: " + ", ".join(f"{k} = {v:g} rad" for k, v in sorted(layout.frozen.items())))
    return ImportResult(text, tuple(summary), time.perf_counter() - start)
