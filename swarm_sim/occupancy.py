"""A 3-D occupancy grid in log-odds, updated from sonar pings (Thrun, Burgard & Fox 2005,
*Probabilistic Robotics*, Table 9.1 with the inverse sensor model of Sec. 9.2).

Cells are cubes of ``resolution`` m over the axis-aligned ``bounds`` (world ENU). Each ping
lowers the log-odds of every cell a beam crosses before its return (or up to the sonar's range
when nothing returned) by ``miss`` and raises the cell holding the return by ``hit``; a cell is
updated at most once per ping (a return wins over a pass), and log-odds are clamped to
``clamp``. Cells whose log-odds exceed ``threshold`` are occupied; ``occupied_near`` gives their
centres within a radius, which is what a controller's obstacle potential sums over.
"""

from __future__ import annotations

import numpy as np


class OccupancyGrid:
    def __init__(self, bounds, resolution: float, hit: float, miss: float, clamp, threshold: float):
        """bounds ((3,), (3,)) m, resolution m, log-odds hit/miss/clamp/threshold; the defaults
        are those of the scenario schema's ``OccupancyConfig``."""
        lo, hi = (np.asarray(b, float) for b in bounds)
        if np.any(hi <= lo):
            raise ValueError("occupancy bounds: every max must exceed its min")
        self.lo, self.res = lo, float(resolution)
        self.shape = tuple(int(np.ceil(s)) for s in (hi - lo) / self.res)
        cells = int(np.prod(self.shape))
        if cells > 50_000_000:
            raise ValueError(f"occupancy grid of {cells} cells is too large; coarsen the resolution")
        self.hi = self.lo + self.res * np.asarray(self.shape)
        self.log_odds = np.zeros(self.shape, np.float32)
        self.hit, self.miss = float(hit), float(miss)
        self.clamp = (float(clamp[0]), float(clamp[1]))
        self.threshold = float(threshold)
        self._occupied_index = np.zeros(0, np.int64)  # sorted linear indices of occupied cells
        self._occupied: np.ndarray | None = np.zeros((0, 3))

    @classmethod
    def from_config(cls, o) -> OccupancyGrid:
        """The grid of a scenario's ``occupancy`` (an ``OccupancyConfig``)."""
        return cls(o.bounds, o.resolution, o.hit, o.miss, o.clamp, o.threshold)

    # -- geometry -----------------------------------------------------------------------------
    def cell_of(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Linear cell indices of points (n, 3) and a mask of those inside the bounds."""
        ijk = np.floor((np.asarray(points, float) - self.lo) / self.res).astype(np.int64)
        inside = np.all((ijk >= 0) & (ijk < np.asarray(self.shape)), axis=1)
        lin = np.ravel_multi_index(tuple(np.where(inside[:, None], ijk, 0).T), self.shape)
        return lin, inside

    def centres(self, linear: np.ndarray) -> np.ndarray:
        ijk = np.column_stack(np.unravel_index(linear, self.shape))
        return self.lo + (ijk + 0.5) * self.res

    # -- update ---------------------------------------------------------------------------------
    def update(self, ping) -> None:
        """Integrate one :class:`swarm_sim.sensors.sonar.SonarPing`."""
        r = ping.ranges
        hit = np.isfinite(r)
        reach = np.where(hit, np.maximum(r - 0.5 * self.res, 0.0), ping.max_range)
        step = 0.5 * self.res
        n = int(np.ceil(ping.max_range / step)) + 1
        s = np.arange(n) * step  # samples along every beam
        along = s[None, :] < reach[:, None]
        pts = ping.origin + ping.directions[:, None, :] * s[None, :, None]
        free_lin, free_in = self.cell_of(pts[along])
        occ_lin, occ_in = self.cell_of(ping.hits)
        occ = np.unique(occ_lin[occ_in])
        free = np.setdiff1d(np.unique(free_lin[free_in]), occ, assume_unique=True)
        flat = self.log_odds.reshape(-1)
        flat[free] = np.maximum(flat[free] + self.miss, self.clamp[0])
        flat[occ] = np.minimum(flat[occ] + self.hit, self.clamp[1])
        # only the touched cells can change state: update the occupied index incrementally
        touched = np.union1d(free, occ)
        now = touched[flat[touched] > self.threshold]
        kept = np.setdiff1d(self._occupied_index, touched, assume_unique=True)
        self._occupied_index = np.union1d(kept, now)
        self._occupied = None

    # -- queries --------------------------------------------------------------------------------
    def probability(self, points: np.ndarray) -> np.ndarray:
        """Occupancy probability at points (n, 3); 0.5 (unknown) outside the bounds."""
        lin, inside = self.cell_of(points)
        L = np.where(inside, self.log_odds.reshape(-1)[lin], 0.0)
        return 1.0 / (1.0 + np.exp(-L))

    def occupied(self) -> np.ndarray:
        """Centres (k, 3) of all occupied cells."""
        if self._occupied is None:
            self._occupied = self.centres(self._occupied_index)
        return self._occupied

    def occupied_near(self, point, radius: float) -> np.ndarray:
        """Centres (k, 3) of the occupied cells within ``radius`` m of point."""
        c = self.occupied()
        if not len(c):
            return c
        return c[np.sum((c - np.asarray(point, float)) ** 2, axis=1) < radius * radius]
