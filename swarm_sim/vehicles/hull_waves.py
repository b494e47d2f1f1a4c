"""How a surface hull meets the waves in the native step: the grid over its plan on which the
waves' pressure is summed (:func:`swarm_sim.native.sea.hull_pressure`) and the points of its
wetted surface over which their velocity and acceleration are averaged (docs/sea-and-air.md).
"""

from __future__ import annotations

import numpy as np

PRESSURE_MESH_EDGE = 0.35  # m: longest edge of the mesh the pressure is integrated on, at most
PRESSURE_GRID_SPACING = 0.35  # m, at most; and at most a quarter of the shortest wave


def _quarter_wave(waves) -> float:
    """A quarter of the shortest wavelength of a sea state (m)."""
    return 0.25 * 2 * np.pi / float(np.max(waves.k))


def pressure_mesh(mesh, waves) -> tuple[np.ndarray, np.ndarray]:
    """(vertices, faces) of the hull mesh subdivided to edges <= PRESSURE_MESH_EDGE and <= a
    quarter of the shortest wave."""
    import trimesh

    v, f = trimesh.remesh.subdivide_to_size(mesh.vertices, mesh.faces,
                                            min(PRESSURE_MESH_EDGE, _quarter_wave(waves)))
    return v, f.astype(np.int64)


def pressure_grid(verts: np.ndarray, waves) -> np.ndarray:
    """(x0, dx, nx, y0, dy, ny): the body-frame grid over the hull's plan on which
    :func:`swarm_sim.native.sea.hull_pressure` sums the waves, or nx = 0 (sum at the vertices)
    where the grid would not be smaller than the mesh."""
    spacing = min(PRESSURE_GRID_SPACING, _quarter_wave(waves))
    lo, hi = verts[:, :2].min(0), verts[:, :2].max(0)
    n = np.maximum(np.ceil((hi - lo) / spacing).astype(int) + 1, 2)
    if 2 * n[0] * n[1] >= len(verts):
        return np.zeros(6)
    d = (hi - lo) / (n - 1)
    return np.array([lo[0], d[0], n[0], lo[1], d[1], n[1]], float)


def sample_bins(verts: np.ndarray, waves) -> int:
    """Slices along the hull for :func:`wetted_samples`: each at most a quarter of the
    shortest wave long (at least 2)."""
    length = float(np.ptp(verts[:, 0]))
    return max(2, int(np.ceil(length / _quarter_wave(waves))))


def wetted_samples(verts: np.ndarray, faces: np.ndarray, bins: int = 4) -> np.ndarray:
    """Points (P, 4: x, y, z in the body frame, weight) over which a surface hull averages the
    waves' kinematics: the faces below the body's z = 0 plane (the design waterline), grouped
    in ``bins`` slices along x on each side of the centreline, each at its area-weighted centre
    and weighted by its area (weights sum to 1)."""
    tri = verts[faces]
    c = tri.mean(1)
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    wet = c[:, 2] < 0.0
    c, area = c[wet], area[wet]
    edges = np.linspace(c[:, 0].min(), c[:, 0].max() + 1e-9, bins + 1)
    which = np.clip(np.searchsorted(edges, c[:, 0], side="right") - 1, 0, bins - 1) * 2 + (c[:, 1] >= 0)
    out = []
    for k in np.unique(which):
        m = which == k
        out.append(np.append(np.average(c[m], axis=0, weights=area[m]), area[m].sum()))
    out = np.array(out)
    out[:, 3] /= out[:, 3].sum()
    return out
