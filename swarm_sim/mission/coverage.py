"""Coverage grids: square cells over the mission area, each holding the time (s) a sensor first
saw it. A camera sees the cells whose centres lie in its footprint; a sonar the cells its returns
fall in. The covered fraction at time t is the share of cells first seen by t."""

from __future__ import annotations

import numpy as np

from swarm_sim.mission.camera import inside


class CoverageGrid:
    def __init__(self, area, cell: float):
        (x0, y0), (x1, y1) = area
        self.x0, self.y0, self.cell = float(x0), float(y0), float(cell)
        self.nx = max(1, int(np.ceil((x1 - x0) / cell - 1e-9)))
        self.ny = max(1, int(np.ceil((y1 - y0) / cell - 1e-9)))
        self.first = np.full((self.ny, self.nx), np.inf)  # rows along y
        xs = self.x0 + (np.arange(self.nx) + 0.5) * cell
        ys = self.y0 + (np.arange(self.ny) + 0.5) * cell
        self.centres = np.stack(np.meshgrid(xs, ys, indexing="xy"), axis=-1)  # (ny, nx, 2)

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """x_min, x_max, y_min, y_max (m) of the grid."""
        return self.x0, self.x0 + self.nx * self.cell, self.y0, self.y0 + self.ny * self.cell

    def _index_box(self, lo, hi):
        i0 = max(int(np.floor((lo[0] - self.x0) / self.cell)), 0)
        i1 = min(int(np.ceil((hi[0] - self.x0) / self.cell)), self.nx)
        j0 = max(int(np.floor((lo[1] - self.y0) / self.cell)), 0)
        j1 = min(int(np.ceil((hi[1] - self.y0) / self.cell)), self.ny)
        return i0, i1, j0, j1

    def mark_polygon(self, t: float, poly: np.ndarray) -> None:
        """The cells whose centres lie in the convex polygon (k, 2) are seen at t (s)."""
        i0, i1, j0, j1 = self._index_box(poly.min(0), poly.max(0))
        if i1 <= i0 or j1 <= j0:
            return
        c = self.centres[j0:j1, i0:i1].reshape(-1, 2)
        hit = inside(poly, c).reshape(j1 - j0, i1 - i0)
        block = self.first[j0:j1, i0:i1]
        block[hit] = np.minimum(block[hit], t)

    def mark_points(self, t: float, points: np.ndarray) -> None:
        """The cells the points (k, 2) fall in are seen at t (s)."""
        if len(points) == 0:
            return
        i = np.floor((points[:, 0] - self.x0) / self.cell).astype(int)
        j = np.floor((points[:, 1] - self.y0) / self.cell).astype(int)
        ok = (i >= 0) & (i < self.nx) & (j >= 0) & (j < self.ny)
        np.minimum.at(self.first, (j[ok], i[ok]), t)

    def fraction(self) -> float:
        """The share of cells seen so far."""
        return float(np.isfinite(self.first).mean())

    def map(self) -> np.ndarray:
        """(ny, nx) time each cell was first seen (s), NaN where never."""
        return np.where(np.isfinite(self.first), self.first, np.nan)

    @staticmethod
    def union(grids: list) -> np.ndarray:
        """(ny, nx) the first time any of the grids (one shape) saw each cell, NaN where none."""
        first = np.min([g.first for g in grids], axis=0)
        return np.where(np.isfinite(first), first, np.nan)
