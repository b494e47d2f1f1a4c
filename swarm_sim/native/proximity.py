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
from numba import carray, njit

from swarm_sim.native import tick_common as T
from swarm_sim.native.step import _f64, _i64, _u8

H = 1e-4  # m, the central differences' step (the Python sensor's)
SPHERE, CYLINDER = 0.0, 1.0
KIND, X, Y, Z, RADIUS, HEIGHT, WIDTH = range(7)
# a tick that senses its members' proximity sensors has these among its own arrays, in this
# order, so one function senses for all of them (sense); sense_counts: [obstacles, vehicles in the world];
# noise_cursor per member: [next draw, draws filled, the stream's width]
SENSING = ("sense_counts", "has_prox", "prox_range", "obstacles", "world_adr", "radii", "everyone",
           "points", "counts", "near", "near_counts", "prox_noise", "noise_stream", "noise_cursor")
# their offsets from the first of them (a tick passes that slot as ``base``)
(SENSE_COUNTS, HAS_PROX, PROX_RANGE, OBSTACLES, WORLD_ADR, RADII, EVERYONE, POINTS, COUNTS, NEAR,
 NEAR_COUNTS, PROX_NOISE, NOISE_STREAM, NOISE_CURSOR) = range(len(SENSING))
NC_AT, NC_FILLED, NC_WIDTH = range(3)
STATUS_DRY = 4  # the group cursor's status: a sensor's stream of noise draws ran dry (a bug)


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


@njit(cache=True)
def _noisy(h, base, i, points, count):
    """The sensor's Gaussian noise on the first ``count`` points of member i (m), as the Python
    sensor adds it (point + (0 + sd z), z the sensor's standard normal draws in order, from the
    stream the runner filled ahead from its generator); False if the stream ran dry."""
    sd = T.column(h, base + PROX_NOISE)[i]
    if sd == 0.0 or count == 0:
        return True
    cursor = carray(_f64(h[base + NOISE_CURSOR]), (h[T.C_N], 3))
    width = int(cursor[0, NC_WIDTH])
    stream = carray(_f64(h[base + NOISE_STREAM]), (h[T.C_N], width))[i]
    at = int(cursor[i, NC_AT])
    if at + 3 * count > int(cursor[i, NC_FILLED]):
        return False
    for j in range(count):
        for c in range(3):
            points[j, c] = points[j, c] + (0.0 + sd * stream[at])
            at += 1
    cursor[i, NC_AT] = at
    return True


@njit(cache=True)
def sensed(h, base):
    """The sensed points (n, K, 3), their counts, the near sides (n, M, 3) and theirs."""
    n = h[T.C_N]
    sc = carray(_i64(h[base + SENSE_COUNTS]), 2)
    return (carray(_f64(h[base + POINTS]), (n, max(sc[0], 1), 3)),
            carray(_i64(h[base + COUNTS]), n), carray(_f64(h[base + NEAR]), (n, sc[1], 3)),
            carray(_i64(h[base + NEAR_COUNTS]), n))


@njit(cache=True)
def sense(h, k, col, base):
    """The members' proximity sensors at tick k: points and near sides (placed at the
    estimates), their counts; how many of each into the tick's signal row at columns col and
    col + 1 (NaN for a member without a sensor: the Python sensor reports nothing); ``base``:
    the slot of the block's first SENSING array."""
    n = h[T.C_N]
    sc = carray(_i64(h[base + SENSE_COUNTS]), 2)
    nobs, nw = sc[0], sc[1]
    table = carray(_f64(h[T.TABLE]), (n, 31))
    estimate = T.ring(h, T.OUT_POS, 3)[k]
    sig = T.ring(h, T.OUT_SIGNALS, h[T.C_NSIG])[k]
    qpos, adr = carray(_f64(h[T.QPOS]), h[T.C_NQ]), carray(_i64(h[base + WORLD_ADR]), nw)
    everyone = carray(_f64(h[base + EVERYONE]), (nw, 3))
    for j in range(nw):
        for c in range(3):
            everyone[j, c] = qpos[adr[j] + c]
    has, ranges = carray(_u8(h[base + HAS_PROX]), n), T.column(h, base + PROX_RANGE)
    obstacles = carray(_f64(h[base + OBSTACLES]), (max(nobs, 1), WIDTH))[:nobs]
    points, counts, near, near_counts = sensed(h, base)
    radii, rows = carray(_f64(h[base + RADII]), nw), carray(_i64(h[T.WORLD_ROWS]), n)
    for i in range(n):
        if not has[i]:
            counts[i] = near_counts[i] = 0
            sig[i, col] = sig[i, col + 1] = np.nan
            continue
        p = table[i, 0:3]
        counts[i] = nearest_points(obstacles, p, ranges[i], points[i])
        near_counts[i] = nearest_vehicles(everyone, radii, rows[i], p, ranges[i], near[i])
        if not (_noisy(h, base, i, points[i], counts[i])
                and _noisy(h, base, i, near[i], near_counts[i])):
            carray(_i64(h[T.CURSOR]), T.CURSOR_SIZE)[T.CUR_STATUS] = STATUS_DRY
        placed(points[i], counts[i], p, estimate[i])
        placed(near[i], near_counts[i], p, estimate[i])
        sig[i, col], sig[i, col + 1] = float(counts[i]), float(near_counts[i])
