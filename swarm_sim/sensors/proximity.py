"""A proximity sensor: the nearest surface point of every obstacle and vehicle within range.

For vehicles that see their surroundings without mapping them (a drone's depth camera or lidar
returning the closest point of each nearby obstacle): at each control tick the observation's
``obstacles`` holds, for each obstacle whose surface is within ``range`` m of the vehicle, the
closest point of that surface (world ENU, m). It is computed from the obstacle's own distance
function d (:mod:`swarm_sim.obstacles`): x = p - d(p) grad d(p) / |grad d(p)|, the gradient by
central differences (exact for spheres, cylinders and boxes away from their edges, where the
closest point is still within the difference step). Noise: Gaussian on each point, ``noise`` m.
"""

from __future__ import annotations

import numpy as np

_H = 1e-4  # m, step of the central differences
_STEPS = np.vstack([np.eye(3), -np.eye(3)]) * _H


class OtherVehicles:
    """The other vehicles of a world as a proximity sensor sees them: ``()`` gives
    [(position, radius)] (m) of every vehicle but the one at world index ``index``, in world
    order, from the world's present state (picklable, for checkpoints)."""

    def __init__(self, world, radii, index: int):
        self.world, self.radii, self.index = world, np.asarray(radii, float), int(index)

    def positions(self) -> np.ndarray:
        """(M, 3) every vehicle's position now (m), world order."""
        return self.world.state_table()[:, :3]

    def __call__(self) -> list:
        pos = self.positions()
        return [(pos[j], float(r)) for j, r in enumerate(self.radii) if j != self.index]


class ProximitySensor:
    """others: a callable returning [(position, radius)] of the other vehicles (m), seen as
    spheres of their radius: their closest points within range join the obstacles'."""

    def __init__(self, obstacles: list, range_m: float, noise: float = 0.0,
                 rng: np.random.Generator | None = None, others=None):
        self.obstacles = list(obstacles)
        self.range = float(range_m)
        self.noise = float(noise)
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.others = others

    def nearest_points(self, position) -> np.ndarray:
        """(k, 3) closest surface points (m) of the obstacles within range of ``position``."""
        p = np.asarray(position, float)
        probes = p[None, :] + np.vstack([np.zeros((1, 3)), _STEPS])  # p and its six neighbours
        out = []
        for obstacle in self.obstacles:
            d = obstacle.distance(probes)
            if d[0] > self.range:
                continue
            grad = (d[1:4] - d[4:7]) / (2 * _H)
            norm = np.linalg.norm(grad)
            if norm < 1e-9:
                continue
            out.append(p - d[0] * grad / norm)
        return self._noisy(out)

    def nearest_vehicles(self, position) -> np.ndarray:
        """(k, 3) the near side of every other vehicle's sphere within range (m)."""
        p = np.asarray(position, float)
        out = []
        for q, radius in (self.others() if self.others is not None else ()):
            r = np.asarray(q, float) - p
            dist = float(np.linalg.norm(r))
            if 1e-9 < dist and dist - radius <= self.range:
                out.append(p + r * (dist - radius) / dist)
        return self._noisy(out)

    def _noisy(self, out) -> np.ndarray:
        points = np.array(out).reshape(-1, 3)
        if self.noise and len(points):
            points = points + self.rng.normal(0.0, self.noise, points.shape)
        return points


def sense_rows(sensors: list, positions: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """:meth:`ProximitySensor.nearest_points` and :meth:`~ProximitySensor.nearest_vehicles` of
    several sensors at their vehicles' true ``positions`` (n, 3), each obstacle's distance taken
    for all of them in one call: per sensor (points (k, 3), vehicles' near sides (j, 3)), m, the
    noise drawn from each sensor's own generator in the same order as one by one. The sensors
    share their obstacles; ``others`` must be :class:`OtherVehicles` of one world."""
    n = len(sensors)
    if n == 0:
        return []
    obstacles = sensors[0].obstacles
    probes = (positions[:, None, :] + np.vstack([np.zeros((1, 3)), _STEPS])[None]).reshape(-1, 3)
    ranges = np.array([s.range for s in sensors])
    found = np.zeros((n, len(obstacles)), bool)
    points = np.empty((n, len(obstacles), 3))
    for k, obstacle in enumerate(obstacles):
        d = obstacle.distance(probes).reshape(n, 7)
        grad = (d[:, 1:4] - d[:, 4:7]) / (2 * _H)
        norm = np.sqrt((grad * grad).sum(1))
        found[:, k] = (d[:, 0] <= ranges) & (norm >= 1e-9)
        with np.errstate(invalid="ignore", divide="ignore"):
            points[:, k] = positions - d[:, :1] * grad / norm[:, None]
    others = sensors[0].others
    everyone = others.positions()
    r = everyone[None, :, :] - positions[:, None, :]  # (n, M, 3)
    dist = np.sqrt((r * r).sum(2))
    gap = dist - others.radii[None, :]
    with np.errstate(invalid="ignore", divide="ignore"):
        sides = positions[:, None, :] + r * (gap / dist)[..., None]
    out = []
    for i, s in enumerate(sensors):
        near = (dist[i] > 1e-9) & (gap[i] <= s.range)
        near[s.others.index] = False
        out.append((s._noisy(points[i, found[i]]), s._noisy(sides[i, near])))
    return out
