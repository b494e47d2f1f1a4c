"""A proximity sensor in compiled code (:class:`swarm_sim.sensors.proximity.ProximitySensor`
without noise): the closest surface point of every obstacle within range, and the near side of
every other vehicle's sphere within range, as :func:`~swarm_sim.sensors.proximity.sense_rows`
computes them, with its operations in its order (so the same numbers).

An obstacle's point is x = p - d(p) grad d / |grad d|, the gradient of its distance function d
by central differences of step ``H`` (:mod:`swarm_sim.obstacles`: exact for spheres and
cylinders away from their edges). Obstacles are rows of a table: kind (:data:`SPHERE`,
:data:`CYLINDER`), then centre x, y, z (a cylinder's base centre), radius, height (m).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

H = 1e-4  # m, the central differences' step (the Python sensor's)
SPHERE, CYLINDER = 0.0, 1.0
KIND, X, Y, Z, RADIUS, HEIGHT, WIDTH = range(7)


def obstacle_table(obstacles) -> np.ndarray | None:
    """The table of ``obstacles`` (a scenario's spheres and cylinders), or None if one of them
    has another shape (its distance is Python's only)."""
    from swarm_sim.obstacles import Cylinder, Sphere

    rows = []
    for o in obstacles:
        c = o.cfg
        if type(o) is Sphere:
            rows.append([SPHERE, *c.pos, c.radius, 0.0])
        elif type(o) is Cylinder:
            rows.append([CYLINDER, *c.pos, c.radius, c.height])
        else:
            return None
    return np.array(rows, float).reshape(-1, WIDTH)


@njit(cache=True)
def distance(o, x, y, z):
    """Distance (m) from (x, y, z) to obstacle row o's surface (negative inside)."""
    if o[KIND] == SPHERE:
        dx, dy, dz = x - o[X], y - o[Y], z - o[Z]
        return math.sqrt(dx * dx + dy * dy + dz * dz) - o[RADIUS]
    dx, dy = x - o[X], y - o[Y]
    dr = math.sqrt(dx * dx + dy * dy) - o[RADIUS]
    dz = max(o[Z] - z, z - (o[Z] + o[HEIGHT]))
    outside = math.hypot(max(dr, 0.0), max(dz, 0.0))
    return outside + min(max(dr, dz), 0.0)


@njit(cache=True)
def nearest_points(table, p, range_m, out):
    """The closest surface points (m) of the obstacles within ``range_m`` of p (3,), in the
    table's order, into out (K, 3); returns how many."""
    count = 0
    d = np.empty(7)
    for k in range(table.shape[0]):
        o = table[k]
        d[0] = distance(o, p[0], p[1], p[2])
        d[1] = distance(o, p[0] + H, p[1], p[2])
        d[2] = distance(o, p[0], p[1] + H, p[2])
        d[3] = distance(o, p[0], p[1], p[2] + H)
        d[4] = distance(o, p[0] - H, p[1], p[2])
        d[5] = distance(o, p[0], p[1] - H, p[2])
        d[6] = distance(o, p[0], p[1], p[2] - H)
        g0, g1, g2 = (d[1] - d[4]) / (2 * H), (d[2] - d[5]) / (2 * H), (d[3] - d[6]) / (2 * H)
        norm = math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
        if not (d[0] <= range_m and norm >= 1e-9):
            continue
        out[count, 0] = p[0] - d[0] * g0 / norm
        out[count, 1] = p[1] - d[0] * g1 / norm
        out[count, 2] = p[2] - d[0] * g2 / norm
        count += 1
    return count


@njit(cache=True)
def nearest_vehicles(everyone, radii, own, p, range_m, out):
    """The near side (m) of every vehicle's sphere (``everyone`` (M, 3) positions, ``radii``
    (M,)) but vehicle ``own`` within ``range_m`` of p, in world order, into out; how many."""
    count = 0
    for j in range(everyone.shape[0]):
        r0, r1, r2 = everyone[j, 0] - p[0], everyone[j, 1] - p[1], everyone[j, 2] - p[2]
        dist = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
        gap = dist - radii[j]
        if j == own or not (dist > 1e-9 and gap <= range_m):
            continue
        f = gap / dist
        out[count, 0] = p[0] + r0 * f
        out[count, 1] = p[1] + r1 * f
        out[count, 2] = p[2] + r2 * f
        count += 1
    return count


@njit(cache=True)
def placed(points, count, true_p, estimate):
    """The first ``count`` points, sensed from the true position, placed at the vehicle's
    navigation estimate (in place): estimate + (point - true position)."""
    for k in range(count):
        for c in range(3):
            points[k, c] = estimate[c] + (points[k, c] - true_p[c])
