"""Obstacles: MuJoCo geoms for collisions and rays, distance functions for clearance metrics,
and meshes for the recording. Distances are to the obstacle's surface (m, negative inside)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from dm_control import mjcf

from swarm_sim.native import cached_njit

if TYPE_CHECKING:
    import trimesh

# Height-field terrain sits in geom group 4: sonar rays against it are cast by
# swarm_sim.sensors.hfield_ray (MuJoCo's own ray test costs O(n^2) in the samples), those against
# group 0 (the seabed plane, the other obstacles) by mj_multiRay. Viewers show groups 0-2 by
# default: enable group 4 to see the terrain.
HFIELD_GROUP = 4


class Obstacle:
    def __init__(self, cfg):
        self.cfg = cfg
        self.name = cfg.name
        self.detection_radius = cfg.detection_radius
        self.safety_radius = cfg.safety_radius

    def add_to(self, root) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def distance(self, points: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def mesh(self) -> trimesh.Trimesh:  # pragma: no cover - abstract
        raise NotImplementedError

    def _geom(self, root, **kw):
        root.worldbody.add("geom", name=f"obstacle_{self.name}", rgba=[0.55, 0.45, 0.35, 1.0],
                           contype=1, conaffinity=1, **kw)


class Sphere(Obstacle):
    def add_to(self, root):
        self._geom(root, type="sphere", pos=self.cfg.pos, size=[self.cfg.radius])

    def distance(self, p):
        return np.linalg.norm(p - np.asarray(self.cfg.pos), axis=1) - self.cfg.radius

    def mesh(self):
        import trimesh  # ~2 s to import: only where a mesh is made

        m = trimesh.creation.icosphere(3, radius=self.cfg.radius)
        m.apply_translation(self.cfg.pos)
        return m


class Cylinder(Obstacle):
    def add_to(self, root):
        c = self.cfg
        self._geom(root, type="cylinder", pos=[c.pos[0], c.pos[1], c.pos[2] + c.height / 2],
                   size=[c.radius, c.height / 2])

    def distance(self, p):
        c = self.cfg
        dr = np.linalg.norm(p[:, :2] - np.asarray(c.pos[:2]), axis=1) - c.radius
        dz = np.maximum(c.pos[2] - p[:, 2], p[:, 2] - (c.pos[2] + c.height))
        outside = np.hypot(np.maximum(dr, 0), np.maximum(dz, 0))
        return outside + np.minimum(np.maximum(dr, dz), 0)

    def mesh(self):
        import trimesh  # ~2 s to import: only where a mesh is made

        c = self.cfg
        m = trimesh.creation.cylinder(radius=c.radius, height=c.height, sections=32)
        m.apply_translation([c.pos[0], c.pos[1], c.pos[2] + c.height / 2])
        return m


class Box(Obstacle):
    def add_to(self, root):
        c = self.cfg
        self._geom(root, type="box", pos=c.pos, size=np.asarray(c.size) / 2,
                   euler=[0, 0, np.deg2rad(c.yaw_deg)])

    def distance(self, p):
        c = self.cfg
        yaw = np.deg2rad(c.yaw_deg)
        cos, sin = np.cos(yaw), np.sin(yaw)
        r = np.asarray(p, float).reshape(-1, 3) - np.asarray(c.pos)  # into the box's frame
        q = np.abs(np.column_stack([r[:, 0] * cos + r[:, 1] * sin, r[:, 1] * cos - r[:, 0] * sin,
                                    r[:, 2]])) - np.asarray(c.size) / 2
        return np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)

    def mesh(self):
        import trimesh  # ~2 s to import: only where a mesh is made

        c = self.cfg
        m = trimesh.creation.box(extents=c.size)
        m.apply_transform(trimesh.transformations.rotation_matrix(np.deg2rad(c.yaw_deg), [0, 0, 1]))
        m.apply_translation(c.pos)
        return m


class _MeshBased(Obstacle):
    """Distance to a mesh surface, from a k-d tree (scipy) over points sampled on the surface
    with spacing ``h`` (at most 200 000 samples): accurate to about h/2; the sign (negative
    inside) from the nearest sample's face normal."""

    MAX_SAMPLES = 200_000

    def _world_mesh(self) -> trimesh.Trimesh:  # pragma: no cover - abstract
        raise NotImplementedError

    def mesh(self):
        if not hasattr(self, "_mesh"):
            self._mesh = self._world_mesh()
        return self._mesh

    def _tree(self):
        if not hasattr(self, "_kd"):
            import trimesh  # ~2 s to import: only where a mesh is made
            from scipy.spatial import cKDTree

            m = self.mesh()
            count = int(min(self.MAX_SAMPLES, max(2000, m.area / 0.25)))  # ~0.5 m spacing
            pts, faces = trimesh.sample.sample_surface(m, count, seed=0)
            self._kd = cKDTree(np.vstack([pts, m.vertices]))
            self._normals = np.vstack([m.face_normals[faces], m.vertex_normals])
            self._pts = self._kd.data
            self.sample_spacing = float(np.sqrt(m.area / count))
        return self._kd

    def distance(self, p):
        tree = self._tree()
        dist, idx = tree.query(np.asarray(p, float))
        side = np.einsum("ni,ni->n", p - self._pts[idx], self._normals[idx])
        return np.where(side < 0, -dist, dist)

    def add_to(self, root):
        m = self.mesh()
        name = f"obstacle_{self.name}"
        root.asset.add("mesh", name=name, file=mjcf.Asset(contents=m.export(file_type="stl"),
                                                          extension=".stl"))
        self._geom(root, type="mesh", mesh=name)


class MeshFile(_MeshBased):
    def __init__(self, cfg, base_dir: Path):
        super().__init__(cfg)
        self.path = (base_dir / cfg.file).resolve()

    def _world_mesh(self):
        import trimesh  # ~2 s to import: only where a mesh is made

        m = trimesh.load_mesh(self.path)
        m.apply_scale(self.cfg.scale)
        m.apply_translation(self.cfg.pos)
        return m


class Seamount(_MeshBased):
    """A cosine bump on a flat seabed patch: z = -base_depth + h (1 + cos(pi r / R)) / 2.

    In MuJoCo it is a height field (``resolution`` x ``resolution`` samples over the patch), so
    contacts and sonar rays meet the real terrain; a mesh geom would collide as its convex hull.
    Distances are to the exact surface (the bump and the flat seabed around it); the recording
    shows the height field's surface as a closed triangle mesh."""

    @property
    def half_extent(self) -> float:
        """Half-width (m) of the modelled seabed patch."""
        return self.cfg.extent or 1.5 * self.cfg.radius

    def _axes(self, n: int):
        """n sample coordinates across the patch in x and in y (m)."""
        c, half = self.cfg, self.half_extent
        return (np.linspace(c.center[0] - half, c.center[0] + half, n),
                np.linspace(c.center[1] - half, c.center[1] + half, n))

    def add_to(self, root):
        c = self.cfg
        half = self.half_extent
        X, Y = np.meshgrid(*self._axes(c.resolution), indexing="xy")  # MuJoCo: rows along y
        elevation = (self.height_at(X, Y) + c.base_depth) / c.height
        name = f"obstacle_{self.name}"
        root.asset.add("hfield", name=name, nrow=c.resolution, ncol=c.resolution,
                       size=[half, half, c.height, 5.0], elevation=elevation.ravel())
        self._geom(root, type="hfield", hfield=name, pos=[c.center[0], c.center[1], -c.base_depth],
                   group=HFIELD_GROUP)

    def height_at(self, x, y):
        c = self.cfg
        r = np.hypot(np.asarray(x) - c.center[0], np.asarray(y) - c.center[1])
        bump = 0.5 * c.height * (1 + np.cos(np.pi * np.minimum(r / c.radius, 1.0)))
        return -c.base_depth + bump

    def _world_mesh(self):
        import trimesh  # ~2 s to import: only where a mesh is made

        c = self.cfg
        n = c.resolution
        X, Y = np.meshgrid(*self._axes(n), indexing="ij")
        top = np.column_stack([X.ravel(), Y.ravel(), self.height_at(X, Y).ravel()])
        bottom = top.copy()
        bottom[:, 2] = -c.base_depth - 5.0
        verts = np.vstack([top, bottom])
        idx = np.arange(n * n).reshape(n, n)
        a, b, cc, d = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
        faces = [np.column_stack([a, b, cc]), np.column_stack([a, cc, d])]
        off = n * n
        faces += [np.column_stack([a + off, cc + off, b + off]),
                  np.column_stack([a + off, d + off, cc + off])]
        # side walls: the boundary walked clockwise seen from above, faces wound outward
        for edge in (idx[0, :], idx[:, -1], idx[-1, ::-1], idx[::-1, 0]):
            e0, e1 = edge[:-1], edge[1:]
            faces += [np.column_stack([e0, e1, e0 + off]), np.column_stack([e1, e1 + off, e0 + off])]
        m = trimesh.Trimesh(verts, np.vstack(faces), process=True)
        if not (m.is_watertight and m.is_winding_consistent and m.volume > 0):
            raise RuntimeError(f"seamount {self.name!r}: the terrain mesh is not a closed solid")
        return m

    def distance(self, p):
        """Signed distance (m, negative below) to the terrain: the cosine bump and the flat
        seabed around it. The surface is one of revolution, so its nearest point to p lies in
        the meridian plane through p: the distance is min over r' of |(r - r', z - f(r'))|,
        over the flat part (r' >= radius, in closed form) and over the bump's profile as a polyline
        of radius / 4000 segments (the two at its nearest vertex; an error under the segments'
        sagitta, spacing^2 x curvature / 8, below 0.01 mm here)."""
        c = self.cfg
        p = np.atleast_2d(np.asarray(p, float))
        r = np.hypot(p[:, 0] - c.center[0], p[:, 1] - c.center[1])
        z = p[:, 2]
        z0 = -c.base_depth
        flat = np.hypot(np.maximum(c.radius - r, 0.0), z - z0)  # nearest point of the seabed
        rs, zs = self._meridian()
        k = _nearest_vertex(np.ascontiguousarray(r), np.ascontiguousarray(z), rs, zs)
        bump = np.full(len(p), np.inf)
        for a in (np.maximum(k - 1, 0), k):  # the two profile segments at the nearest sample
            b = np.minimum(a + 1, len(rs) - 1)
            dr, dz = rs[b] - rs[a], zs[b] - zs[a]
            s = np.clip(((r - rs[a]) * dr + (z - zs[a]) * dz) / np.maximum(dr * dr + dz * dz, 1e-300),
                        0.0, 1.0)
            bump = np.minimum(bump, np.hypot(r - rs[a] - s * dr, z - zs[a] - s * dz))
        sign = np.where(z >= self.height_at(p[:, 0], p[:, 1]), 1.0, -1.0)
        return sign * np.minimum(flat, bump)

    def _meridian(self):
        """The bump's profile (r', f(r')) sampled every radius / 4000 (m)."""
        if not hasattr(self, "_profile"):
            c = self.cfg
            rs = np.linspace(0.0, c.radius, 4001)
            self._profile = (rs, -c.base_depth + 0.5 * c.height * (1 + np.cos(np.pi * rs / c.radius)))
        return self._profile


@cached_njit
def _nearest_vertex(r, z, rs, zs):  # pragma: no cover - compiled
    """For each point (r, z) (m) the index of the profile's vertex (rs, zs) nearest to it: the
    first smallest (r - r')^2 + (z - z')^2, or the first NaN, as numpy's ``argmin`` gives it."""
    out = np.empty(len(r), np.int64)
    for i in range(len(r)):
        best, k = np.inf, 0
        for j in range(len(rs)):
            dr, dz = r[i] - rs[j], z[i] - zs[j]
            e = dr * dr + dz * dz
            if e != e:
                k = j
                break
            if e < best or j == 0:
                best, k = e, j
        out[i] = k
    return out


def make_obstacle(cfg, base_dir: Path) -> Obstacle:
    kinds = {"sphere": Sphere, "cylinder": Cylinder, "box": Box, "seamount": Seamount}
    if cfg.type == "mesh":
        return MeshFile(cfg, base_dir)
    return kinds[cfg.type](cfg)
