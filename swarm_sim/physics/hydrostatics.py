"""Hydrostatics from a closed hull mesh: submerged volume and centre of buoyancy.

The still-water surface is the world plane z = 0. For a body at height ``h`` (world z of the
body origin) whose world up-axis, seen in the body frame, is ``n = R^T e_z``, a body point ``x``
lies at world height ``s(x) = n.x + h`` and is submerged where ``s < 0``.

Volume and first moments come from the divergence theorem with fields that vanish on the
waterplane, so no cap polygon is needed (the waterplane contributes nothing):

* ``V       = oint_{wet hull} s (n . N) dA``              (F = s n, div F = 1)
* ``int s dV = oint_{wet hull} s^2/2 (n . N) dA``         (F = s^2/2 n, div F = s)
* ``int x dV = oint_{wet hull} x s (n . N) dA - n int s dV`` (F = x s n, div F = x + s n)

where N is the outward unit normal. Each triangle is clipped against the plane (a triangle or a
quadrilateral remains) and the quadratic integrands are integrated exactly with the edge-midpoint
rule. Everything is vectorised over planes and triangles.

Per physics step the values come from :class:`HydrostaticTable`, precomputed with the exact
integrator over (h, roll, pitch) and interpolated trilinearly (docs/physics-in-mujoco.md;
trimesh costs 1-2 ms a call, far too slow per step). Tables are cached on disk by mesh hash.
"""

from __future__ import annotations

import functools
import hashlib
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

# Roll and pitch grid (deg): dense near upright, where vessels live, coarse when capsized.
_POS_ROLL_DEG = [0, 1, 2, 3, 4, 5, 6, 8, 10, 12.5, 15, 20, 25, 30, 40, 50, 60, 70, 80, 90,
                 105, 120, 135, 150, 165, 180]
_POS_PITCH_DEG = [0, 1, 2, 3, 4, 5, 6, 8, 10, 12.5, 15, 20, 30, 45, 60, 75, 90]
ROLL_GRID = np.deg2rad(np.array(sorted(set([-a for a in _POS_ROLL_DEG] + _POS_ROLL_DEG))))
PITCH_GRID = np.deg2rad(np.array(sorted(set([-a for a in _POS_PITCH_DEG] + _POS_PITCH_DEG))))
HEAVE_SAMPLES = 81
_TABLE_VERSION = 2


def up_axis_in_body(roll, pitch):
    """n = R^T e_z for zyx Euler angles: the world up-axis in body coordinates (yaw drops out)."""
    roll, pitch = np.broadcast_arrays(np.asarray(roll, float), np.asarray(pitch, float))
    return np.stack([-np.sin(pitch), np.sin(roll) * np.cos(pitch), np.cos(roll) * np.cos(pitch)], -1)


def _triangle_integrals(p0, p1, p2, s0, s1, s2, n):
    """Integrals over triangles of s, x s and s^2/2 weighted by (n . N) dA (edge-midpoint rule).

    p*: (..., 3) vertices, s*: (...) their heights, n: (..., 3). Returns (a1, a2, a3) with shapes
    (...), (..., 3), (...).
    """
    area_vec = 0.5 * np.cross(p1 - p0, p2 - p0)
    a = np.einsum("...i,...i->...", area_vec, n)
    # heights and positions at the three edge midpoints
    sm = np.stack([(s0 + s1), (s1 + s2), (s2 + s0)], -1) * 0.5
    xm = np.stack([(p0 + p1), (p1 + p2), (p2 + p0)], -2) * 0.5
    mean_s = sm.mean(-1)
    mean_xs = np.einsum("...k,...ki->...i", sm, xm) / 3.0
    mean_ss = (sm * sm).mean(-1) * 0.5
    return a * mean_s, a[..., None] * mean_xs, a * mean_ss


def _triangle_features(tri):
    """Per-triangle constants that make whole-triangle integrals a matrix product over triangles.

    With A the area vector, c the centroid and B = (1/3) sum_m x_m x_m^T over the edge midpoints,
    a whole wet triangle contributes (n.A)(n.c + h) to V, (n.A)(B n + h c) to int x s dA and
    (n.A)(n^T B n + 2 h n.c + h^2)/2 to int s^2/2 dA.
    """
    p0, p1, p2 = tri[:, 0], tri[:, 1], tri[:, 2]
    A = 0.5 * np.cross(p1 - p0, p2 - p0)
    c = tri.mean(1)
    mids = np.stack([(p0 + p1), (p1 + p2), (p2 + p0)], 1) * 0.5
    B = np.einsum("tmi,tmk->tik", mids, mids) / 3.0
    AC = np.einsum("tj,ti->tji", A, c)  # [j, i] = A_j c_i
    AB = np.einsum("tj,tik->tjik", A, B)  # [j, i, k] = A_j B_ik
    return A, AC.reshape(-1, 9), AB.reshape(-1, 27)


def submerged_moments(triangles, n, h, _features=None):
    """Exact submerged volume (m^3) and first moment int x dV (m^4) of a closed mesh.

    triangles: (T, 3, 3) vertices in body coordinates, outward (counter-clockwise) winding.
    n: (G, 3) world up-axis in body coordinates; h: (G,) world height of the body origin (m).
    Returns V (G,) and S (G, 3); the centre of buoyancy is S / V.
    """
    tri = np.asarray(triangles, float)
    n = np.atleast_2d(np.asarray(n, float))
    h = np.atleast_1d(np.asarray(h, float))
    A, AC, AB = _features if _features is not None else _triangle_features(tri)
    s = np.einsum("gi,tvi->gtv", n, tri) + h[:, None, None]  # (G, T, 3) vertex heights
    below = s < 0
    nb = below.sum(-1)

    # whole triangles (three vertices wet), and those with two wet vertices: the full triangle
    # here, minus its dry corner below
    W = (nb >= 2).astype(float)
    sA = W @ A
    sAC = (W @ AC).reshape(-1, 3, 3)
    sAB = (W @ AB).reshape(-1, 3, 3, 3)
    nAn = np.einsum("gji,gj,gi->g", sAC, n, n)
    V = nAn + h * np.einsum("gi,gi->g", sA, n)
    Px = np.einsum("gjik,gj,gk->gi", sAB, n, n) + h[:, None] * np.einsum("gji,gj->gi", sAC, n)
    Q = (0.5 * np.einsum("gjik,gj,gi,gk->g", sAB, n, n, n) + h * nAn
         + 0.5 * h * h * np.einsum("gi,gi->g", sA, n))

    # corner triangles at the lone vertex: wet corner (nb == 1) added, dry corner (nb == 2)
    # subtracted
    g_idx, t_idx = np.nonzero((nb == 1) | (nb == 2))
    if g_idx.size:
        nbk = nb[g_idx, t_idx]
        bk = below[g_idx, t_idx]
        k = np.where(nbk == 1, np.argmax(bk, -1), np.argmax(~bk, -1))
        order = (k[:, None] + np.arange(3)[None, :]) % 3  # cyclic roll keeps the winding
        rows = np.arange(k.size)[:, None]
        pv = tri[t_idx][rows, order]  # (M, 3, 3)
        sv = s[g_idx, t_idx][rows, order]  # (M, 3)
        t1 = sv[:, 0] / (sv[:, 0] - sv[:, 1])
        t2 = sv[:, 0] / (sv[:, 0] - sv[:, 2])
        q1 = pv[:, 0] + t1[:, None] * (pv[:, 1] - pv[:, 0])
        q2 = pv[:, 0] + t2[:, None] * (pv[:, 2] - pv[:, 0])
        zero = np.zeros_like(t1)
        a1, a2, a3 = _triangle_integrals(pv[:, 0], q1, q2, sv[:, 0], zero, zero, n[g_idx])
        sign = np.where(nbk == 1, 1.0, -1.0)
        V += np.bincount(g_idx, sign * a1, minlength=V.size)
        for i in range(3):
            Px[:, i] += np.bincount(g_idx, sign * a2[:, i], minlength=V.size)
        Q += np.bincount(g_idx, sign * a3, minlength=V.size)
    S = Px - n * Q[:, None]
    return V, S


@dataclass(frozen=True)
class HydrostaticTable:
    """Submerged volume and first moment over (h, roll, pitch) for one hull mesh.

    ``values[i, j, k] = (V, S_x, S_y, S_z)`` at ``h = heave[i]``, ``roll = ROLL_GRID[j]``,
    ``pitch = PITCH_GRID[k]``; h beyond the table's range is clamped (the hull is then fully dry
    or fully wet, so the clamped value is exact).
    """

    heave: np.ndarray  # (nz,) uniform, m
    values: np.ndarray  # (nz, nroll, npitch, 4)
    volume: float  # mesh volume, m^3
    centroid: np.ndarray  # mesh centroid, m (body frame)

    @classmethod
    def from_triangles(cls, triangles, heave_samples: int = HEAVE_SAMPLES) -> HydrostaticTable:
        tri = np.asarray(triangles, float)
        radius = float(np.linalg.norm(tri.reshape(-1, 3), axis=1).max()) * 1.001
        heave = np.linspace(-radius, radius, heave_samples)
        rr, pp = np.meshgrid(ROLL_GRID, PITCH_GRID, indexing="ij")
        n_dirs = up_axis_in_body(rr.ravel(), pp.ravel())
        values = np.empty((heave.size, n_dirs.shape[0], 4))
        features = _triangle_features(tri)
        chunk = max(1, 400_000 // max(1, tri.shape[0] * heave.size))
        for j0 in range(0, n_dirs.shape[0], chunk):
            nd = n_dirs[j0:j0 + chunk]
            nrep = np.repeat(nd, heave.size, axis=0)
            hrep = np.tile(heave, nd.shape[0])
            V, S = submerged_moments(tri, nrep, hrep, features)
            block = np.concatenate([V[:, None], S], 1).reshape(nd.shape[0], heave.size, 4)
            values[:, j0:j0 + chunk] = block.transpose(1, 0, 2)
        values = values.reshape(heave.size, ROLL_GRID.size, PITCH_GRID.size, 4)
        full = values[0, 0, 0]  # deepest sample: fully submerged
        return cls(heave=heave, values=values, volume=float(full[0]),
                   centroid=full[1:] / full[0])

    @classmethod
    def for_mesh(cls, mesh) -> HydrostaticTable:
        """Table of a trimesh hull, built once and cached on disk by the mesh's hash."""
        if not mesh.is_watertight:
            raise ValueError("the hull mesh must be closed (watertight) for hydrostatics")
        tri = np.asarray(mesh.triangles, float)
        key = hashlib.sha256(tri.tobytes() + _grid_signature()).hexdigest()[:20]
        return cls._cached(key, lambda: cls.from_triangles(tri))

    @classmethod
    def for_mesh_file(cls, contents: bytes, extension: str, load_mesh) -> HydrostaticTable:
        """Table of the hull mesh file ``contents`` (``load_mesh()`` gives its trimesh), cached on
        disk by the file's hash and the trimesh version that processes it: a cached table is
        found without loading the mesh (nor importing trimesh)."""
        key = hashlib.sha256(b"file\0" + extension.encode() + b"\0" + contents
                             + _trimesh_version().encode() + _grid_signature()).hexdigest()[:20]
        return cls._cached(key, lambda: cls.for_mesh(load_mesh()))

    @classmethod
    def _cached(cls, key: str, build) -> HydrostaticTable:
        """The table stored under ``key`` (in this process, else on disk), or ``build()``'s,
        then stored."""
        if key in _MEMO:
            return _MEMO[key]
        cache = _cache_dir() / f"hydrostatics-{key}.npz"
        table = None
        if cache.exists():
            try:
                z = np.load(cache)
                table = cls(heave=z["heave"], values=z["values"], volume=float(z["volume"]),
                            centroid=z["centroid"])
            except (OSError, KeyError, ValueError):
                table = None  # a damaged cache file is rebuilt
        if table is None:
            table = build()
            try:
                cache.parent.mkdir(parents=True, exist_ok=True)
                tmp = cache.with_name(f"{cache.stem}.{os.getpid()}.tmp.npz")
                np.savez(tmp, heave=table.heave, values=table.values, volume=table.volume,
                         centroid=table.centroid)
                os.replace(tmp, cache)
            except OSError:
                pass  # a read-only cache only costs time
        _MEMO[key] = table
        return table


def _grid_signature() -> bytes:
    """What besides the hull a table depends on: its version and sampling grids."""
    return f"{_TABLE_VERSION}-{HEAVE_SAMPLES}".encode() + ROLL_GRID.tobytes() + PITCH_GRID.tobytes()


@functools.cache
def _trimesh_version() -> str:
    from importlib.metadata import version  # ~4 ms a call (it reads the package's metadata)

    return version("trimesh")


_MEMO: dict[str, HydrostaticTable] = {}


def _cache_dir() -> Path:
    root = os.environ.get("SWARM_SIM_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "swarm-sim")
    return Path(root)


# the 8 corners of a trilinear cell: offsets along (heave, roll, pitch)
_CORNERS = np.array([(a, b, c) for a in (0, 1) for b in (0, 1) for c in (0, 1)])


class StackedTables:
    """Several hulls' tables stacked so that one vectorised lookup serves every marine vehicle."""

    _made: dict = {}  # the tables' identities -> (the tables, their stack): a world's are shared
    KEEP = 8  # stacks kept (each a few MB)

    @classmethod
    def of(cls, tables: list[HydrostaticTable]) -> StackedTables:
        """The stack of these tables, made once per process (read only: worlds share it)."""
        key = tuple(id(t) for t in tables)
        made = cls._made.get(key)
        if made is None or any(a is not b for a, b in zip(made[0], tables)):
            while len(cls._made) >= cls.KEEP:
                cls._made.pop(next(iter(cls._made)))
            made = cls._made[key] = (tuple(tables), cls(tables))
        return made[1]

    def __init__(self, tables: list[HydrostaticTable]):
        nz = {t.heave.size for t in tables}
        if len(nz) != 1:
            raise ValueError("hydrostatic tables must share the heave sample count")
        values = np.stack([t.values for t in tables])  # (H, nz, nr, np, 4)
        self.shape = values.shape[:4]
        self.flat = values.reshape(-1, 4)
        self.h0 = np.array([t.heave[0] for t in tables])
        self.dh = np.array([t.heave[1] - t.heave[0] for t in tables])
        self.nz = nz.pop()
        H, nz_, nr, npch = self.shape
        self._strides = np.array([nz_ * nr * npch, nr * npch, npch, 1])
        self._corner_offset = _CORNERS @ self._strides[1:]
        self._roll_index = np.arange(nr, dtype=float)
        self._pitch_index = np.arange(npch, dtype=float)
        self._max_index = np.array([nz_ - 1, nr - 1, npch - 1], float)
        self._max_cell = np.array([nz_ - 2, nr - 2, npch - 2], np.intp)

    def lookup(self, table_index, h, roll, pitch):
        """Trilinear interpolation of (V, S) for vehicles using tables ``table_index``.

        h (m), roll in [-pi, pi], pitch in [-pi/2, pi/2] (rad). Returns V (N,) in m^3 and
        S (N, 3) in m^4, body frame.
        """
        return self.lookup_prepared(self.prepare(table_index), h, roll, pitch)

    def prepare(self, table_index):
        """Per-vehicle constants of :meth:`lookup_prepared` (compute once per world)."""
        table_index = np.asarray(table_index, np.intp)
        return (table_index * self._strides[0], self.h0[table_index], 1.0 / self.dh[table_index])

    def lookup_prepared(self, prepared, h, roll, pitch):
        """:meth:`lookup` with the per-vehicle constants of :meth:`prepare` (the per-step path)."""
        base0, h0, inv_dh = prepared
        F = np.empty((h.shape[0], 3))  # fractional grid indices along (heave, roll, pitch)
        F[:, 0] = (h - h0) * inv_dh
        F[:, 1] = np.interp(roll, ROLL_GRID, self._roll_index)
        F[:, 2] = np.interp(pitch, PITCH_GRID, self._pitch_index)
        np.minimum(np.maximum(F, 0.0, out=F), self._max_index, out=F)
        idx3 = np.minimum(F.astype(np.intp), self._max_cell)
        W = F - idx3
        idx = (base0 + idx3 @ self._strides[1:])[:, None] + self._corner_offset  # (N, 8)
        A = np.empty((h.shape[0], 3, 2))
        A[:, :, 1] = W
        A[:, :, 0] = 1.0 - W
        weights = np.einsum("ni,nj,nk->nijk", A[:, 0], A[:, 1], A[:, 2]).reshape(-1, 8)
        out = np.einsum("nk,nkc->nc", weights, self.flat[idx])
        return out[:, 0], out[:, 1:]
