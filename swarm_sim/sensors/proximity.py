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
