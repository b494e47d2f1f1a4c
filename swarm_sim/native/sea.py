"""The sea in compiled code: wave kinematics at a point and the pressure of the incident wave
integrated over a hull mesh, for the passive step (:mod:`swarm_sim.native.kernels`).

The formulas are those of :mod:`swarm_sim.physics.waves` (its numpy methods are the test
oracle); ``depth <= 0`` means deep water. Units SI, world ENU unless stated.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# layout of the wave state at a point (wave_at's out)
ETA, VEL, ACC, HEAD = 0, 1, 4, 7


@njit(cache=True, error_model="numpy")
def _decay(k, z, depth):
    """(Z_c, Z_s, Z_p) of one component at height z (m), clamped to [-h, 0]."""
    z = min(z, 0.0)
    if depth <= 0.0:
        e = math.exp(k * z)
        return e, e, e
    z = max(z, -depth)
    e, f, q = math.exp(k * z), math.exp(-k * (z + 2 * depth)), math.exp(-2 * k * depth)
    return (e + f) / (1 - q), (e - f) / (1 - q), (e + f) / (1 + q)


@njit(cache=True, error_model="numpy")
def wave_at(x, y, z, t, amp, omega, k, cdir, sdir, phase, depth, out):
    """out (8,) = [eta (m), water velocity (3, m/s), acceleration (3, m/s^2), dynamic pressure
    head p_d / (rho g) (m)] at (x, y, z) and time t (s)."""
    for c in range(8):
        out[c] = 0.0
    for i in range(amp.shape[0]):
        psi = k[i] * (x * cdir[i] + y * sdir[i]) - omega[i] * t + phase[i]
        c, s = math.cos(psi), math.sin(psi)
        zc, zs, zp = _decay(k[i], z, depth)
        aw = amp[i] * omega[i]
        aww = aw * omega[i]
        out[ETA] += amp[i] * c
        out[VEL] += aw * zc * c * cdir[i]
        out[VEL + 1] += aw * zc * c * sdir[i]
        out[VEL + 2] += aw * zs * s
        out[ACC] += aww * zc * s * cdir[i]
        out[ACC + 1] += aww * zc * s * sdir[i]
        out[ACC + 2] -= aww * zs * c
        out[HEAD] += amp[i] * zp * c


@njit(cache=True, error_model="numpy")
def elevation(x, y, t, amp, omega, k, cdir, sdir, phase):
    """eta (m) at (x, y) and time t (s)."""
    eta = 0.0
    for i in range(amp.shape[0]):
        eta += amp[i] * math.cos(k[i] * (x * cdir[i] + y * sdir[i]) - omega[i] * t + phase[i])
    return eta


@njit(cache=True, error_model="numpy")
def _add_triangle(a, b, c, pa, pb, pc, out):
    """out (6,) -= the force and moment about the body origin of a linear pressure (pa, pb, pc
    at the corners, Pa) on the triangle a b c (body frame, counter-clockwise seen from outside):
    F = -int p N dA = -(pa + pb + pc) / 3 A,  M = -int p x dA x N = -(sum p_i x_i + P X) / 12 x A
    (A = ((b - a) x (c - a)) / 2, P = sum p_i, X = sum x_i; exact for linear p)."""
    e1x, e1y, e1z = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    e2x, e2y, e2z = c[0] - a[0], c[1] - a[1], c[2] - a[2]
    Ax = 0.5 * (e1y * e2z - e1z * e2y)
    Ay = 0.5 * (e1z * e2x - e1x * e2z)
    Az = 0.5 * (e1x * e2y - e1y * e2x)
    P = pa + pb + pc
    out[0] -= P / 3.0 * Ax
    out[1] -= P / 3.0 * Ay
    out[2] -= P / 3.0 * Az
    qx = (pa * a[0] + pb * b[0] + pc * c[0] + P * (a[0] + b[0] + c[0])) / 12.0
    qy = (pa * a[1] + pb * b[1] + pc * c[1] + P * (a[1] + b[1] + c[1])) / 12.0
    qz = (pa * a[2] + pb * b[2] + pc * c[2] + P * (a[2] + b[2] + c[2])) / 12.0
    out[3] -= qy * Az - qz * Ay
    out[4] -= qz * Ax - qx * Az
    out[5] -= qx * Ay - qy * Ax


@njit(cache=True, error_model="numpy")
def _dynamic_head(x, y, z, t, amp, omega, k, cdir, sdir, phase, depth):
    """p_d / (rho g) (m) of the waves at (x, y, z)."""
    head = 0.0
    for i in range(amp.shape[0]):
        zp = _decay(k[i], z, depth)[2]
        head += amp[i] * zp * math.cos(k[i] * (x * cdir[i] + y * sdir[i]) - omega[i] * t + phase[i])
    return head


@njit(cache=True, error_model="numpy")
def _grid_heads(x0, dx, nx, y0, dy, ny, pos, R, t, amp, omega, k, cdir, sdir, phase, zp_top,
                zp_low, nodes):
    """nodes[2 (a ny + b) + (0, 1)] = p_d / (rho g) (m) at the surface and at the lowest level
    (each component's decay zp_top, zp_low) at the grid node (x0 + a dx, y0 + b dy) of a body at
    pos, R. The nodes lie on a lattice, so each component's phase grows by a fixed angle from
    node to node: its cosine follows by rotating (cos, sin) by that angle, three cosines and
    sines a component instead of one a node (exact to rounding, ~1e-15 after a row)."""
    for j in range(2 * nx * ny):
        nodes[j] = 0.0
    ox = pos[0] + R[0, 0] * x0 + R[0, 1] * y0
    oy = pos[1] + R[1, 0] * x0 + R[1, 1] * y0
    for i in range(amp.shape[0]):
        psi = k[i] * (ox * cdir[i] + oy * sdir[i]) - omega[i] * t + phase[i]
        da = k[i] * dx * (R[0, 0] * cdir[i] + R[1, 0] * sdir[i])  # phase step along a
        db = k[i] * dy * (R[0, 1] * cdir[i] + R[1, 1] * sdir[i])  # and along b
        ca, sa = math.cos(psi), math.sin(psi)
        cda, sda, cdb, sdb = math.cos(da), math.sin(da), math.cos(db), math.sin(db)
        top, low = amp[i] * zp_top[i], amp[i] * zp_low[i]
        for a in range(nx):
            c, s = ca, sa
            for b in range(ny):
                j = 2 * (a * ny + b)
                nodes[j] += top * c
                nodes[j + 1] += low * c
                c, s = c * cdb - s * sdb, s * cdb + c * sdb
            ca, sa = ca * cda - sa * sda, sa * cda + ca * sda


@njit(cache=True, error_model="numpy")
def hull_pressure(verts, faces, grid, pos, R, t, amp, omega, k, cdir, sdir, phase, depth, crest,
                  slope, rho, g, head, nodes, poly, out):
    """out (6,) += body wrench (N, N m, about the origin) of the water pressure
    p = rho g (p_d / (rho g) - z) (hydrostatic + Froude-Krylov of the incident wave) on the
    wetted part of a closed hull mesh (verts (V, 3) body frame, faces (F, 3) outward).

    Where p < 0 the hull is dry: each face is clipped along the line p = 0 (p is linear on a
    face) and the wet polygon is fanned into triangles. In calm water this is rho g V up and
    rho g S x up exactly (the waterplane carries no pressure).

    The dynamic head is summed over the components at the nodes of a grid over the hull
    (grid = (x0, dx, nx, y0, dy, ny) in the body frame, at two depths: the surface and the
    lowest vertex) and interpolated (bilinear, then linear in depth) to the vertices; with
    nx = 0 it is summed at every vertex. A vertex above the highest crest the surface can reach
    near the hull is dry without either: eta at the origin plus min(crest, slope r), r its
    horizontal distance from the origin (crest = sum |a|, slope = sum |a| k >= |grad eta|).
    head (V,), nodes (2 nx ny,) and poly (4, 4) are scratch."""
    nv = verts.shape[0]
    eta0 = elevation(pos[0], pos[1], t, amp, omega, k, cdir, sdir, phase)
    x0, dx, nx, y0, dy, ny = grid[0], grid[1], int(grid[2]), grid[3], grid[4], int(grid[5])
    z_low = 0.0
    for v in range(nv):
        z_low = min(z_low, pos[2] + R[2, 0] * verts[v, 0] + R[2, 1] * verts[v, 1] + R[2, 2] * verts[v, 2])
    z_low = min(z_low, -1e-3)
    zp_top, zp_low = np.empty(amp.shape[0]), np.empty(amp.shape[0])  # each component's decay
    for i in range(amp.shape[0] if nx > 0 else 0):
        zp_top[i] = _decay(k[i], 0.0, depth)[2]
        zp_low[i] = _decay(k[i], z_low, depth)[2]
    _grid_heads(x0, dx, nx, y0, dy, ny, pos, R, t, amp, omega, k, cdir, sdir, phase, zp_top,
                zp_low, nodes)
    slope2 = slope * slope
    inv_dx, inv_dy, inv_low = (1.0 / dx, 1.0 / dy, 1.0 / z_low) if nx > 0 else (0.0, 0.0, 0.0)
    for v in range(nv):
        x = pos[0] + R[0, 0] * verts[v, 0] + R[0, 1] * verts[v, 1] + R[0, 2] * verts[v, 2]
        y = pos[1] + R[1, 0] * verts[v, 0] + R[1, 1] * verts[v, 1] + R[1, 2] * verts[v, 2]
        z = pos[2] + R[2, 0] * verts[v, 0] + R[2, 1] * verts[v, 1] + R[2, 2] * verts[v, 2]
        above = z - eta0 - 1e-9  # dry if >= min(crest, slope r): compared squared, no root
        if z >= crest or above >= crest or (
                above >= 0.0 and above * above >= slope2 * ((x - pos[0]) ** 2 + (y - pos[1]) ** 2)):
            head[v] = -z  # above every crest near the hull: dry
        elif nx == 0:
            head[v] = -z + _dynamic_head(x, y, z, t, amp, omega, k, cdir, sdir, phase, depth)
        else:
            fa = min(max((verts[v, 0] - x0) * inv_dx, 0.0), nx - 1.0)
            fb = min(max((verts[v, 1] - y0) * inv_dy, 0.0), ny - 1.0)
            ia, ib = min(int(fa), nx - 2), min(int(fb), ny - 2)
            wa, wb = fa - ia, fb - ib
            fz = min(max(z * inv_low, 0.0), 1.0)  # 0 at the surface (and above), 1 at the keel
            j = 2 * (ia * ny + ib)  # corners (ia, ib), (ia, ib + 1), (ia + 1, ib), (ia + 1, ib + 1)
            j2 = j + 2 * ny
            n00 = nodes[j] + fz * (nodes[j + 1] - nodes[j])
            n01 = nodes[j + 2] + fz * (nodes[j + 3] - nodes[j + 2])
            n10 = nodes[j2] + fz * (nodes[j2 + 1] - nodes[j2])
            n11 = nodes[j2 + 2] + fz * (nodes[j2 + 3] - nodes[j2 + 2])
            head[v] = -z + ((1.0 - wa) * ((1.0 - wb) * n00 + wb * n01)
                            + wa * ((1.0 - wb) * n10 + wb * n11))
    rg = rho * g
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        h0, h1, h2 = head[i0], head[i1], head[i2]
        if h0 <= 0.0 and h1 <= 0.0 and h2 <= 0.0:
            continue
        if h0 > 0.0 and h1 > 0.0 and h2 > 0.0:
            _add_triangle(verts[i0], verts[i1], verts[i2], rg * h0, rg * h1, rg * h2, out)
            continue
        # clip: walk the edges, keep wet corners and the p = 0 crossings (poly rows x, y, z, p)
        n = 0
        idx = (i0, i1, i2)
        hs = (h0, h1, h2)
        for e in range(3):
            ia, ib = idx[e], idx[(e + 1) % 3]
            ha, hb = hs[e], hs[(e + 1) % 3]
            if ha > 0.0:
                for c in range(3):
                    poly[n, c] = verts[ia, c]
                poly[n, 3] = rg * ha
                n += 1
            if (ha > 0.0) != (hb > 0.0):
                s = ha / (ha - hb)
                for c in range(3):
                    poly[n, c] = verts[ia, c] + s * (verts[ib, c] - verts[ia, c])
                poly[n, 3] = 0.0
                n += 1
        for j in range(1, n - 1):
            _add_triangle(poly[0], poly[j], poly[j + 1], poly[0, 3], poly[j, 3], poly[j + 1, 3], out)


# -- the waves on a hull at a lower rate than the step ------------------------------------------
# A surface hull's wave terms (the pressure correction to its hydrostatic table, and the waves'
# mean kinematics over its wetted surface) are evaluated at update instants t0 < t1 and
# interpolated linearly between them; each update evaluates the next instant at the pose
# predicted from the current state. Layout of a hull's row: valid flag, t0, t1, the wrench
# correction at t0 and t1 (6 each, body frame), the kinematics at t0 and t1 (wave_at's layout).
SEA_VALID, SEA_T0, SEA_T1, SEA_D0, SEA_D1, SEA_K0, SEA_K1, N_SEA = 0, 1, 2, 3, 9, 15, 23, 31
SEA_LONGEST = 0.1  # s: the longest interval between two updates


@njit(cache=True, error_model="numpy")
def update_interval(speed, dt, error, amp, omega, k):
    """Interval (s, a whole number of steps dt, at most SEA_LONGEST) between two updates of the
    waves on a hull moving at ``speed`` (m/s) over the water. Linear interpolation of a
    sinusoid of frequency w over an interval tau errs by at most w^2 tau^2 / 8 of its amplitude;
    weighting each component by its acceleration amplitude a w^2 at its highest encounter
    frequency w_e = w + k U, the interval is tau = sqrt(8 error) / w_rms with
    w_rms^4 = sum (a w^2)^2 w_e^4 / sum (a w^2)^2, so the interpolated accelerations err by at
    most ``error`` of their root mean square (the heads and velocities by less)."""
    num, den = 0.0, 0.0
    for i in range(amp.shape[0]):
        weight = (amp[i] * omega[i] * omega[i]) ** 2
        we = omega[i] + k[i] * speed
        num += weight * we ** 4
        den += weight
    if den <= 0.0:
        return dt
    tau = math.sqrt(8.0 * error / math.sqrt(num / den))
    steps = max(1.0, min(math.floor(tau / dt), math.floor(SEA_LONGEST / dt)))
    return steps * dt


@njit(cache=True, error_model="numpy")
def rotate_ahead(R, w, tau, out):
    """out (3, 3) = R exp([w]x tau): the attitude R (body to world) turned at the constant body
    rate w (3,, rad/s) for tau (s) (Rodrigues' formula)."""
    th = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * tau
    if th < 1e-12:
        for r in range(3):
            for c in range(3):
                out[r, c] = R[r, c]
        return
    s = math.sin(th)
    v = 1.0 - math.cos(th)
    ux, uy, uz = w[0] * tau / th, w[1] * tau / th, w[2] * tau / th
    E = ((1.0 - v * (uy * uy + uz * uz), -s * uz + v * ux * uy, s * uy + v * ux * uz),
         (s * uz + v * ux * uy, 1.0 - v * (ux * ux + uz * uz), -s * ux + v * uy * uz),
         (-s * uy + v * ux * uz, s * ux + v * uy * uz, 1.0 - v * (ux * ux + uy * uy)))
    for r in range(3):
        for c in range(3):
            out[r, c] = R[r, 0] * E[0][c] + R[r, 1] * E[1][c] + R[r, 2] * E[2][c]


@njit(cache=True, error_model="numpy")
def update_fraction(row, t):
    """Where t (s) lies between the row's two update instants (0 at t0, 1 at t1)."""
    return min(max((t - row[SEA_T0]) / (row[SEA_T1] - row[SEA_T0]), 0.0), 1.0)
