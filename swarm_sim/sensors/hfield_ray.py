"""Rays against MuJoCo height fields, visiting only the cells a ray crosses (compiled, numba).

MuJoCo's ``mj_rayHfield`` tests both triangles of every cell in the rectangle that bounds the
ray's horizontal footprint over the field, so a long slanted beam costs O(n^2) in the samples
(seed 002's 155-beam ping against an 81 x 81 field took ~3.5 ms). Here the ray walks the cells
it crosses in order (Amanatides & Woo 1987, "A fast voxel traversal algorithm") and tests the
same two triangles per cell as MuJoCo (vertices (c, r), (c+1, r), (c+1, r+1) and (c, r),
(c+1, r+1), (c, r+1); Moller & Trumbore 1997 for the intersection), stopping at the first cell
that holds a hit. The rest of the solid is MuJoCo's too: the base box below the field and the
side walls of the top box, below the terrain's edge profile.

Geometry in the geom's frame: x in [-sx, sx] over ``ncol`` samples, y in [-sy, sy] over ``nrow``,
z = data * sz above the frame origin, the base box from -base to 0 (``hfield_size`` = (sx, sy,
sz, base)).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_EPS = 1e-12


@njit(cache=True)
def _slab(p, v, lo, hi):
    """Entry and exit distances of the ray p + t v through the box [lo, hi] (t0 > t1: missed)
    and the axis (0 x, 1 y, 2 z) of the entry face."""
    t0, t1, axis = -np.inf, np.inf, -1
    for k in range(3):
        if abs(v[k]) < _EPS:
            if p[k] < lo[k] or p[k] > hi[k]:
                return 1.0, 0.0, -1
            continue
        a, b = (lo[k] - p[k]) / v[k], (hi[k] - p[k]) / v[k]
        if a > b:
            a, b = b, a
        if a > t0:
            t0, axis = a, k
        t1 = min(t1, b)
    return t0, t1, axis


@njit(cache=True)
def _triangle(p, v, ax, ay, az, bx, by, bz, cx, cy, cz):
    """Distance along the ray to the triangle (a, b, c), or -1 (Moller & Trumbore 1997)."""
    e1x, e1y, e1z = bx - ax, by - ay, bz - az
    e2x, e2y, e2z = cx - ax, cy - ay, cz - az
    px, py, pz = v[1] * e2z - v[2] * e2y, v[2] * e2x - v[0] * e2z, v[0] * e2y - v[1] * e2x
    det = e1x * px + e1y * py + e1z * pz
    if abs(det) < _EPS:
        return -1.0
    inv = 1.0 / det
    sx, sy, sz = p[0] - ax, p[1] - ay, p[2] - az
    u = (sx * px + sy * py + sz * pz) * inv
    if u < 0.0 or u > 1.0:
        return -1.0
    qx, qy, qz = sy * e1z - sz * e1y, sz * e1x - sx * e1z, sx * e1y - sy * e1x
    w = (v[0] * qx + v[1] * qy + v[2] * qz) * inv
    if w < 0.0 or u + w > 1.0:
        return -1.0
    t = (e2x * qx + e2y * qy + e2z * qz) * inv
    return t if t >= 0.0 else -1.0


@njit(cache=True)
def _cell_hit(p, v, data, nrow, ncol, sx, sy, sz, dx, dy, r, c):
    """Nearest hit of the ray on the two triangles of cell (row r, column c), or -1."""
    x0, x1 = dx * c - sx, dx * (c + 1) - sx
    y0, y1 = dy * r - sy, dy * (r + 1) - sy
    z00 = data[r * ncol + c] * sz
    z10 = data[r * ncol + c + 1] * sz
    z11 = data[(r + 1) * ncol + c + 1] * sz
    z01 = data[(r + 1) * ncol + c] * sz
    best = _triangle(p, v, x0, y0, z00, x1, y0, z10, x1, y1, z11)
    t = _triangle(p, v, x0, y0, z00, x1, y1, z11, x0, y1, z01)
    if t >= 0.0 and (best < 0.0 or t < best):
        best = t
    return best


@njit(cache=True)
def _above_cell(p, v, data, ncol, sz, r, c, t_in, t_out):
    """Whether the ray stays above all four corners of cell (r, c) from t_in to t_out, where it
    crosses the cell's footprint: then neither triangle can hold a hit (each lies between its
    corners' heights), and the two triangle tests are skipped. The margin (1 um) is far above
    the rounding of the walk's accumulated crossing distances."""
    top = max(max(data[r * ncol + c], data[r * ncol + c + 1]),
              max(data[(r + 1) * ncol + c], data[(r + 1) * ncol + c + 1])) * sz
    return min(p[2] + t_in * v[2], p[2] + t_out * v[2]) > top + 1e-6


@njit(cache=True)
def ray_hfield_local(p, v, data, nrow, ncol, size, cutoff):
    """Distance (m) along the ray p + t v (geom frame, |v| = 1) to the height field, or -1."""
    sx, sy, sz, base = size[0], size[1], size[2], size[3]
    best = -1.0
    lo, hi = np.empty(3), np.empty(3)
    lo[0], lo[1], lo[2], hi[0], hi[1], hi[2] = -sx, -sy, -base, sx, sy, 0.0
    t0, t1, axis = _slab(p, v, lo, hi)  # the base box
    if t0 <= t1 and t1 >= 0.0:
        best = max(t0, 0.0) if t0 >= 0.0 else t1
    lo[2], hi[2] = 0.0, sz
    t0, t1, axis = _slab(p, v, lo, hi)  # the top box, where the terrain is
    if t0 > t1 or t1 < 0.0:
        return best
    t0 = max(t0, 0.0)
    t1 = min(t1, cutoff)
    if best >= 0.0:
        t1 = min(t1, best)
    dx, dy = 2.0 * sx / (ncol - 1), 2.0 * sy / (nrow - 1)
    if axis in (0, 1) and t0 > 0.0:  # entering through a side wall: below the edge profile?
        x, y, z = p[0] + t0 * v[0], p[1] + t0 * v[1], p[2] + t0 * v[2]
        if axis == 0:
            s = min(max((y + sy) / dy, 0.0), nrow - 1.0)
            k = min(int(s), nrow - 2)
            col = 0 if x < 0.0 else ncol - 1
            edge = data[k * ncol + col] * (k + 1 - s) + data[(k + 1) * ncol + col] * (s - k)
        else:
            s = min(max((x + sx) / dx, 0.0), ncol - 1.0)
            k = min(int(s), ncol - 2)
            row = 0 if y < 0.0 else nrow - 1
            edge = data[row * ncol + k] * (k + 1 - s) + data[row * ncol + k + 1] * (s - k)
        if z < edge * sz:
            return t0
    # walk the cells from t0 to t1 (Amanatides & Woo)
    fx = (p[0] + t0 * v[0] + sx) / dx
    fy = (p[1] + t0 * v[1] + sy) / dy
    c = min(max(int(math.floor(fx)), 0), ncol - 2)
    r = min(max(int(math.floor(fy)), 0), nrow - 2)
    step_c = 1 if v[0] > 0 else -1
    step_r = 1 if v[1] > 0 else -1
    if abs(v[0]) > _EPS:
        nx = dx * (c + (1 if v[0] > 0 else 0)) - sx
        tmax_x, tdelta_x = (nx - p[0]) / v[0], dx / abs(v[0])
    else:
        tmax_x, tdelta_x = np.inf, np.inf
    if abs(v[1]) > _EPS:
        ny = dy * (r + (1 if v[1] > 0 else 0)) - sy
        tmax_y, tdelta_y = (ny - p[1]) / v[1], dy / abs(v[1])
    else:
        tmax_y, tdelta_y = np.inf, np.inf
    t_in, first = t0, True
    while True:
        t_out = min(tmax_x, tmax_y)
        if first or not _above_cell(p, v, data, ncol, sz, r, c, t_in, t_out):
            t = _cell_hit(p, v, data, nrow, ncol, sx, sy, sz, dx, dy, r, c)
            if t >= 0.0 and t <= cutoff and (best < 0.0 or t < best):
                return t
        first = False
        if t_out > t1:
            return best
        t_in = t_out
        if tmax_x < tmax_y:
            c += step_c
            tmax_x += tdelta_x
            if c < 0 or c > ncol - 2:
                return best
        else:
            r += step_r
            tmax_y += tdelta_y
            if r < 0 or r > nrow - 2:
                return best


@njit(cache=True)
def cast(origin, directions, xpos, xmat, data, nrow, ncol, size, cutoff, out):
    """Distances (m, -1 = none within cutoff) of world rays from origin (3,) along unit
    directions (n, 3) to one height-field geom at xpos (3,) with orientation xmat (9,)."""
    p, v = np.empty(3), np.empty(3)
    for k in range(3):
        p[k] = (xmat[k] * (origin[0] - xpos[0]) + xmat[3 + k] * (origin[1] - xpos[1])
                + xmat[6 + k] * (origin[2] - xpos[2]))
    for i in range(directions.shape[0]):
        for k in range(3):
            v[k] = (xmat[k] * directions[i, 0] + xmat[3 + k] * directions[i, 1]
                    + xmat[6 + k] * directions[i, 2])
        t = ray_hfield_local(p, v, data, nrow, ncol, size, cutoff)
        out[i] = t if 0.0 <= t <= cutoff else -1.0
