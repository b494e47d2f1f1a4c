"""A forward-looking multibeam sonar: a fan of beams cast against the world's terrain geoms.

The fan is ``beams_horizontal`` x ``beams_vertical`` beams spread evenly over the horizontal and
vertical fields of view about the mount site's forward (x) axis, tilted by ``tilt_deg`` (positive
looks up). Each ping casts all beams from the site with one ``mujoco.mj_multiRay`` call against
geom group 0 only (the seabed and the obstacles; the water surface is group 1 and vehicle geoms
are groups 2-3), excluding the vehicle's own body, with the range limit as cutoff. A return
beyond ``range`` or none at all is NaN. Range noise is Gaussian (standard deviation
``range_noise`` m) and a beam drops out with probability ``dropout``, both from the run's
generator.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import mujoco
import numpy as np

from swarm_sim.obstacles import HFIELD_GROUP
from swarm_sim.sensors import hfield_ray

TERRAIN_GROUPS = np.array([1, 0, 0, 0, 0, 0], np.uint8)  # geom group 0: seabed and obstacles


@dataclass
class SonarPing:
    """One ping at time t (s): beam origin (3,), unit directions (n, 3) and ranges (n,) (m, NaN =
    no return), all in the world frame; ``hits`` are the return points (k, 3)."""

    t: float
    origin: np.ndarray
    directions: np.ndarray
    ranges: np.ndarray
    max_range: float

    @cached_property
    def hits(self) -> np.ndarray:
        ok = np.isfinite(self.ranges)
        return self.origin + self.directions[ok] * self.ranges[ok, None]


def beam_directions(horizontal_fov_deg: float, vertical_fov_deg: float, beams_horizontal: int,
                    beams_vertical: int, tilt_deg: float = 0.0) -> np.ndarray:
    """Unit beam directions (n, 3) in the mount frame (x forward, y left, z up), azimuth-major."""
    def spread(fov, n):
        return np.zeros(1) if n == 1 else np.deg2rad(np.linspace(-fov / 2, fov / 2, n))

    az = spread(horizontal_fov_deg, beams_horizontal)
    el = spread(vertical_fov_deg, beams_vertical) + np.deg2rad(tilt_deg)
    A, E = np.meshgrid(az, el, indexing="ij")
    return np.column_stack([(np.cos(E) * np.cos(A)).ravel(), (np.cos(E) * np.sin(A)).ravel(),
                            np.sin(E).ravel()])


class Sonar:
    def __init__(self, config, world, vehicle_id: str, rng: np.random.Generator,
                 local: np.ndarray | None = None):
        """local: beam directions (n, 3) in the mount frame, instead of the config's fan."""
        self.cfg = config
        self.rng = rng
        self.model, self.data = world.model, world.data
        vehicle = world.vehicles[vehicle_id]
        self.body_id = vehicle.body_id
        try:
            self.site_id = vehicle.site_id(config.site)
        except (KeyError, ValueError):
            raise ValueError(f"vehicle {vehicle_id!r} has no site {config.site!r} to mount its sonar on") \
                from None
        self.local = local if local is not None else beam_directions(
            config.horizontal_fov_deg, config.vertical_fov_deg, config.beams_horizontal,
            config.beams_vertical, config.tilt_deg)
        n = len(self.local)
        self._geomid = np.zeros(n, np.int32)
        self._dist = np.zeros(n)
        self._hdist = np.zeros(n)
        m = self.model
        self.hfields = []  # (geom id, heights as float64, nrow, ncol, size) of group-4 terrain
        for g in np.nonzero((m.geom_type == mujoco.mjtGeom.mjGEOM_HFIELD)
                            & (m.geom_group == HFIELD_GROUP))[0]:
            h = m.geom_dataid[g]
            nrow, ncol = int(m.hfield_nrow[h]), int(m.hfield_ncol[h])
            data = m.hfield_data[m.hfield_adr[h]:m.hfield_adr[h] + nrow * ncol].astype(np.float64)
            self.hfields.append((int(g), data, nrow, ncol, m.hfield_size[h].copy()))
        self.pings = 0

    @property
    def beams(self) -> int:
        return len(self.local)

    def ping(self, t: float) -> SonarPing:
        """Cast every beam now (uses the current kinematics in MjData)."""
        d, cfg = self.data, self.cfg
        origin = d.site_xpos[self.site_id].copy()
        R = d.site_xmat[self.site_id].reshape(3, 3)
        dirs = self.local @ R.T
        mujoco.mj_multiRay(self.model, d, origin, dirs.ravel(), TERRAIN_GROUPS, 1, self.body_id,
                           self._geomid, self._dist, None, len(dirs), cfg.range)
        r = self._dist.copy()
        r[(self._geomid < 0) | (r < 0) | (r > cfg.range)] = np.nan
        for g, data, nrow, ncol, size in self.hfields:
            hfield_ray.cast(origin, dirs, d.geom_xpos[g], d.geom_xmat[g], data, nrow, ncol, size,
                            cfg.range, self._hdist)
            hit = self._hdist >= 0
            r[hit] = np.fmin(r[hit], self._hdist[hit])
        if cfg.range_noise:
            r = r + self.rng.normal(0.0, cfg.range_noise, r.shape)
        if cfg.dropout:
            r[self.rng.random(r.shape) < cfg.dropout] = np.nan
        r = np.where(np.isfinite(r), np.clip(r, 0.0, cfg.range), np.nan)
        self.pings += 1
        return SonarPing(t, origin, dirs, r, cfg.range)
