"""Ground models shared by the planner (height lookups) and the MuJoCo plant (geometry).

flat:   z = 0.
uneven: a smooth, seeded random height field: a sum of Gaussian bumps of the given amplitude and
        size (wavelength), sampled on a 1 cm grid. MuJoCo gets the same grid as an hfield; the
        planner interpolates it bilinearly (MuJoCo triangulates each cell: the two differ by under
        0.1 mm for these bump sizes).
steps:  square tiles of edge `wavelength` with seeded heights in [-amplitude, amplitude], as boxes.
step:   one step of height `amplitude` (negative: down) across the path, halfway along it: the ground
        beyond the line through ``centre`` normal to ``direction`` is raised, as one box.
"""

from __future__ import annotations

import math

import numpy as np

GRID = 0.01          # m, height-field resolution
HALF_EXTENT = 1.5    # m, the height field spans [-1.5, 1.5]^2 around the centre (unless given a longer x extent)
TILES = 1.5          # m, the step tiles span [-1.5, 1.5]^2 around the centre
GROUND_RGBA = "0.55 0.55 0.5 1"   # colour only (rendering)


class Terrain:
    def __init__(self, kind: str, amplitude: float = 0.0, wavelength: float = 0.3, seed: int = 0,
                 centre=(0.0, 0.0), direction=(1.0, 0.0), half_length: float = HALF_EXTENT):
        """half_length: the uneven field's half extent along x (m; y keeps HALF_EXTENT), for walks longer
        than the crawls' 3 m square (a 20 s trot)."""
        self.kind, self.amplitude, self.wavelength, self.seed = kind, amplitude, wavelength, seed
        self.hx, self.hy = max(float(half_length), HALF_EXTENT), HALF_EXTENT
        self.centre = np.array(centre, dtype=float)
        self.direction = np.array(direction, dtype=float) / max(float(np.hypot(*direction)), 1e-12)
        rng = np.random.default_rng(seed)
        if kind == "uneven":
            nx, ny = int(round(2 * self.hx / GRID)) + 1, int(round(2 * self.hy / GRID)) + 1
            X, Y = np.meshgrid(np.linspace(-self.hx, self.hx, nx), np.linspace(-self.hy, self.hy, ny))
            # rows along y, columns along x (MuJoCo's hfield layout)
            count = int((2 * self.hx / wavelength) * (2 * self.hy / wavelength) * 2)
            Z = np.zeros_like(X)
            for _ in range(count):
                if self.hx == HALF_EXTENT:
                    cx, cy = rng.uniform(-HALF_EXTENT, HALF_EXTENT, 2)
                else:
                    cx, cy = rng.uniform(-self.hx, self.hx), rng.uniform(-self.hy, self.hy)
                Z += rng.uniform(-1, 1) * np.exp(-((X - cx) ** 2 + (Y - cy) ** 2) / (2 * (0.35 * wavelength) ** 2))
            Z *= amplitude / max(np.abs(Z).max(), 1e-12)
            self.grid = Z
            self.n, self.nx = ny, nx
        elif kind == "steps":
            k = int(math.ceil(2 * TILES / wavelength))
            self.tiles = rng.uniform(-amplitude, amplitude, (k, k))
            self.k = k
        elif kind not in ("flat", "step"):
            raise ValueError(f"unknown terrain {kind!r}")

    def height(self, x: float, y: float) -> float:
        u, v = x - self.centre[0], y - self.centre[1]
        if self.kind == "flat":
            return 0.0
        if self.kind == "step":
            return float(self.amplitude) if u * self.direction[0] + v * self.direction[1] > 0 else 0.0
        if self.kind == "steps":
            i, j = int((v + TILES) // self.wavelength), int((u + TILES) // self.wavelength)
            if 0 <= i < self.k and 0 <= j < self.k:
                return float(self.tiles[i, j])
            return 0.0
        fx, fy = (u + self.hx) / GRID, (v + self.hy) / GRID
        if not (0 <= fx < self.nx - 1 and 0 <= fy < self.n - 1):
            return 0.0
        j, i = int(fx), int(fy)
        a, b = fx - j, fy - i
        Z = self.grid
        return float((1 - a) * (1 - b) * Z[i, j] + a * (1 - b) * Z[i, j + 1] + (1 - a) * b * Z[i + 1, j] + a * b * Z[i + 1, j + 1])

    def away_from_edges(self, x: float, y: float, clearance: float) -> tuple[float, float]:
        """The point nearest (x, y) at least ``clearance`` (m) from an edge -- inside its tile's edges on
        ``steps``, on its own side of the edge line on ``step`` -- so that a sphere foot lands on a top and
        not on a corner (a slanted contact normal that slips); other terrains: (x, y) unchanged."""
        if self.kind == "step":   # off the step's edge line, on the side the point is
            u = (x - self.centre[0]) * self.direction[0] + (y - self.centre[1]) * self.direction[1]
            shift = math.copysign(clearance, u if u != 0 else 1.0) - u if abs(u) < clearance else 0.0
            return x + shift * self.direction[0], y + shift * self.direction[1]
        if self.kind != "steps":
            return x, y
        w = self.wavelength
        c = min(clearance, 0.25 * w)
        out = []
        for value, origin in ((x, self.centre[0] - TILES), (y, self.centre[1] - TILES)):
            lo = origin + math.floor((value - origin) / w) * w
            out.append(min(max(value, lo + c), lo + w - c))
        return out[0], out[1]

    # -- MuJoCo geometry --
    def mjcf_asset(self) -> str:
        if self.kind != "uneven":
            return ""
        top = float(self.grid.max() - self.grid.min())
        return (f'<hfield name="terrain" nrow="{self.n}" ncol="{self.nx}" '
                f'size="{self.hx} {self.hy} {max(top, 1e-6)!r} 0.1"/>')

    def mjcf_ground(self) -> str:
        cx, cy = (float(c) for c in self.centre)
        if self.kind == "flat":
            return f'<geom name="floor" type="plane" size="10 10 0.1" rgba="{GROUND_RGBA}"/>'
        if self.kind == "uneven":
            return (f'<geom name="floor" type="hfield" hfield="terrain" pos="{cx!r} {cy!r} {float(self.grid.min())!r}" '
                    f'rgba="{GROUND_RGBA}"/>'
                    f'<geom name="floor_outside" type="plane" pos="0 0 -0.2" size="{max(10.0, 2 * self.hx + abs(cx))!r} 10 0.1"/>')
        if self.kind == "step":   # the low side is the plane at 0 (or the box's top when stepping down)
            low, high = min(0.0, float(self.amplitude)), max(0.0, float(self.amplitude))
            heading = math.degrees(math.atan2(float(self.direction[1]), float(self.direction[0])))
            ahead = [float(c) for c in self.centre + (1 if self.amplitude >= 0 else -1) * 5.0 * self.direction]
            return (f'<geom name="floor" type="plane" pos="0 0 {low!r}" size="20 20 0.1" rgba="{GROUND_RGBA}"/>'
                    f'<geom name="step" type="box" pos="{ahead[0]!r} {ahead[1]!r} {(low + high) / 2 - 0.05!r}" '
                    f'size="5 10 {(high - low) / 2 + 0.05!r}" euler="0 0 {heading!r}" rgba="{GROUND_RGBA}"/>')
        geoms = ['<geom name="floor" type="plane" pos="0 0 -0.2" size="10 10 0.1"/>']
        half = self.wavelength / 2
        for i in range(self.k):
            for j in range(self.k):
                x = cx - TILES + (j + 0.5) * self.wavelength
                y = cy - TILES + (i + 0.5) * self.wavelength
                top = float(self.tiles[i, j])
                depth = (top + 0.2) / 2
                geoms.append(f'<geom name="tile_{i}_{j}" type="box" pos="{x!r} {y!r} {top - depth!r}" '
                             f'size="{half!r} {half!r} {depth!r}" rgba="{GROUND_RGBA}"/>')
        return "".join(geoms)

    def hfield_data(self) -> np.ndarray | None:
        """Normalised [0, 1] heights, row-major, for model.hfield_data (uneven only)."""
        if self.kind != "uneven":
            return None
        span = float(self.grid.max() - self.grid.min())
        return ((self.grid - self.grid.min()) / max(span, 1e-12)).reshape(-1)
