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

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _cell(x, y, z, lo, res, shape):
    """Linear index (C order) of the cell holding (x, y, z), or -1 outside the bounds."""
    i = int(math.floor((x - lo[0]) / res))
    j = int(math.floor((y - lo[1]) / res))
    k = int(math.floor((z - lo[2]) / res))
    if i < 0 or j < 0 or k < 0 or i >= shape[0] or j >= shape[1] or k >= shape[2]:
        return -1
    return (i * shape[1] + j) * shape[2] + k


@njit(cache=True)
def _integrate(origin, directions, reach, hits, step, samples, lo, res, shape, flat, stamp,
               miss, hit, low, high):
    """One ping into the log-odds (float32, flat): every cell holding a return gets ``hit``,
    every other cell a beam sample crosses before ``reach`` gets ``miss``, once per ping
    (``stamp`` is zero outside this call). Returns the touched cells."""
    touched = np.empty(hits.shape[0] + directions.shape[0] * samples, np.int64)
    n = 0
    for h in range(hits.shape[0]):
        c = _cell(hits[h, 0], hits[h, 1], hits[h, 2], lo, res, shape)
        if c >= 0 and stamp[c] == 0:
            stamp[c] = 2
            touched[n] = c
            n += 1
    for b in range(directions.shape[0]):
        for k in range(samples):
            s = k * step
            if not s < reach[b]:
                break
            c = _cell(origin[0] + directions[b, 0] * s, origin[1] + directions[b, 1] * s,
                      origin[2] + directions[b, 2] * s, lo, res, shape)
            if c >= 0 and stamp[c] == 0:
                stamp[c] = 1
                touched[n] = c
                n += 1
    for q in range(n):
        c = touched[q]
        if stamp[c] == 2:
            flat[c] = min(flat[c] + hit, high)
        else:
            flat[c] = max(flat[c] + miss, low)
        stamp[c] = 0
    return touched[:n]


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
        self._stamp = np.zeros(cells, np.uint8)  # per-ping marks, zero between pings
        self._shape = np.array(self.shape, np.int64)
        self.hit, self.miss = float(hit), float(miss)
        self.clamp = (float(clamp[0]), float(clamp[1]))
        self.threshold = float(threshold)
        self._occupied_index = np.zeros(0, np.int64)  # sorted linear indices of occupied cells
        self._is_occupied = np.zeros(cells, bool)  # the same, as a mask
        self._occupied: np.ndarray | None = np.zeros((0, 3))

    def __getstate__(self):
        state = dict(self.__dict__)
        del state["_stamp"], state["_is_occupied"]  # zeros between pings; the index as a mask
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._stamp = np.zeros(self.log_odds.size, np.uint8)
        self._is_occupied = np.zeros(self.log_odds.size, bool)
        self._is_occupied[self._occupied_index] = True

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
        reach = np.where(np.isfinite(r), np.maximum(r - 0.5 * self.res, 0.0), ping.max_range)
        step = 0.5 * self.res  # samples along every beam, half a cell apart
        n = int(np.ceil(ping.max_range / step)) + 1
        flat = self.log_odds.reshape(-1)
        f32 = np.float32
        touched = _integrate(ping.origin, ping.directions, reach, ping.hits, step, n, self.lo,
                             self.res, self._shape, flat, self._stamp, f32(self.miss),
                             f32(self.hit), f32(self.clamp[0]), f32(self.clamp[1]))
        # only the touched cells can change state: the occupied index changes by those that did
        was, now = self._is_occupied[touched], flat[touched] > self.threshold
        flips = was != now
        if not flips.any():
            return
        self._is_occupied[touched] = now
        gone, new = touched[flips & was], touched[flips & now]
        kept = self._occupied_index
        if len(gone):
            kept = np.setdiff1d(kept, gone, assume_unique=True)
        self._occupied_index = np.union1d(kept, new) if len(new) else kept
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
