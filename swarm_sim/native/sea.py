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
def _dynamic_heads(x, y, t, amp, omega, k, cdir, sdir, phase, zp_top, zp_low):
    """p_d / (rho g) (m) at (x, y) at the surface and at the depth whose pressure decay of each
    component is zp_low (zp_top: at the surface), one cosine per component."""
    top, low = 0.0, 0.0
    for i in range(amp.shape[0]):
        c = amp[i] * math.cos(k[i] * (x * cdir[i] + y * sdir[i]) - omega[i] * t + phase[i])
        top += c * zp_top[i]
        low += c * zp_low[i]
    return top, low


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
    for a in range(nx):
        for b in range(ny):
            bx, by = x0 + a * dx, y0 + b * dy
            x = pos[0] + R[0, 0] * bx + R[0, 1] * by
            y = pos[1] + R[1, 0] * bx + R[1, 1] * by
            top, low = _dynamic_heads(x, y, t, amp, omega, k, cdir, sdir, phase, zp_top, zp_low)
            nodes[2 * (a * ny + b)], nodes[2 * (a * ny + b) + 1] = top, low
    for v in range(nv):
        x = pos[0] + R[0, 0] * verts[v, 0] + R[0, 1] * verts[v, 1] + R[0, 2] * verts[v, 2]
        y = pos[1] + R[1, 0] * verts[v, 0] + R[1, 1] * verts[v, 1] + R[1, 2] * verts[v, 2]
        z = pos[2] + R[2, 0] * verts[v, 0] + R[2, 1] * verts[v, 1] + R[2, 2] * verts[v, 2]
        reach = min(crest, slope * math.hypot(x - pos[0], y - pos[1]))
        if z >= eta0 + reach + 1e-9 or z >= crest:
            head[v] = -z  # above every crest near the hull: dry
        elif nx == 0:
            head[v] = -z + _dynamic_head(x, y, z, t, amp, omega, k, cdir, sdir, phase, depth)
        else:
            fa = min(max((verts[v, 0] - x0) / dx, 0.0), nx - 1.0)
            fb = min(max((verts[v, 1] - y0) / dy, 0.0), ny - 1.0)
            ia, ib = min(int(fa), nx - 2), min(int(fb), ny - 2)
            wa, wb = fa - ia, fb - ib
            fz = min(max(z / z_low, 0.0), 1.0)  # 0 at the surface (and above), 1 at the keel
            hd = 0.0
            for da in range(2):
                for db in range(2):
                    w = (wa if da else 1.0 - wa) * (wb if db else 1.0 - wb)
                    j = 2 * ((ia + da) * ny + ib + db)
                    hd += w * ((1.0 - fz) * nodes[j] + fz * nodes[j + 1])
            head[v] = -z + hd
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
