"""A drone's downward camera: its footprint on the water and what it detects in one frame.

The camera looks along the body's -z axis with fields of view ``fov_deg`` = (across, along the
body x axis). Its footprint is the quadrilateral where the four corner rays meet the water
(z = 0), with the drone's true attitude (a tilted drone looks aside); no footprint if a corner
ray does not point down. A surface target inside it is detected with probability

    p(s) = p_max / (1 + (s / range_50)^k),   s = |target - camera| (m, the slant range),

which falls with altitude and with the target's distance off the nadir (a ground-sample distance
growing with range, as in search theory's lateral range curves; Koopman, *Search and Screening*,
1980, ch. 3). False alarms arrive as a Poisson number per frame (mean ``false_alarms``), uniform
in the footprint. Each detection is placed where the drone believes it is (its navigation error)
plus Gaussian noise of ``position_noise`` m per axis.
"""

from __future__ import annotations

import numpy as np

from swarm_sim.mission.looks import Look


def detection_probability(slant_range, p_max: float, range_50: float, exponent: float):
    """p(s) = p_max / (1 + (s / range_50)^k) (s in m)."""
    return p_max / (1.0 + (np.asarray(slant_range, float) / range_50) ** exponent)


def footprint(position, rotation, fov_deg) -> np.ndarray | None:
    """The corners (4, 2) where the camera's corner rays meet z = 0 (m), counter-clockwise, or
    None if one points level or up. rotation: body to world (3, 3)."""
    ta, tb = np.tan(np.deg2rad(np.asarray(fov_deg, float) / 2))  # across (body y), along (body x)
    corners = np.array([[tb, -ta, -1.0], [tb, ta, -1.0], [-tb, ta, -1.0], [-tb, -ta, -1.0]])
    d = corners @ np.asarray(rotation).T
    if np.any(d[:, 2] > -1e-6) or position[2] <= 0:
        return None
    lam = -position[2] / d[:, 2]
    return position[None, :2] + lam[:, None] * d[:, :2]


def inside(poly: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Whether each point (k, 2) lies in the convex polygon poly (n, 2), either winding."""
    edge = np.roll(poly, -1, axis=0) - poly
    rel = points[:, None, :] - poly[None, :, :]
    cross = edge[None, :, 0] * rel[..., 1] - edge[None, :, 1] * rel[..., 0]
    return np.all(cross >= 0, axis=1) | np.all(cross <= 0, axis=1)


def polygon_area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * abs(float(x @ np.roll(y, -1) - y @ np.roll(x, -1)))


class Camera:
    domain = "surface"

    def __init__(self, cfg, vehicle_id: str, targets: list, rng: np.random.Generator):
        self.cfg, self.vehicle_id, self.rng = cfg, vehicle_id, rng
        self.targets = [t for t in targets if t.kind == "surface"]
        self.positions = np.array([t.position for t in self.targets]).reshape(-1, 3)
        self.frames = 0

    def look(self, t: float, position, rotation, nav_error) -> Look:
        """One frame at time t (s) from the true pose; nav_error (3,): the drone's estimate less
        its true position (m), which every reported position carries."""
        cfg, rng = self.cfg, self.rng
        self.frames += 1
        poly = footprint(np.asarray(position, float), rotation, cfg.fov_deg)
        look = Look(t, self.vehicle_id, "camera", self.domain, footprint=poly)
        if poly is None:
            return look
        seen = inside(poly, self.positions[:, :2]) if len(self.targets) else np.zeros(0, bool)
        slant = np.linalg.norm(self.positions - position, axis=1)
        p = detection_probability(slant, cfg.p_max, cfg.range_50, cfg.exponent)
        hit = seen & (rng.random(len(self.targets)) < p)
        found = [self.positions[i] for i in np.nonzero(hit)[0]]
        truth = [self.targets[i].name for i in np.nonzero(hit)[0]]
        want = len(found) + rng.poisson(cfg.false_alarms)
        lo, hi = poly.min(0), poly.max(0)
        while len(found) < want:  # false alarms uniform in the polygon, by rejection
            xy = rng.uniform(lo, hi, (4, 2))
            for q in xy[inside(poly, xy)][:want - len(found)]:
                found.append(np.array([q[0], q[1], 0.0]))
                truth.append(None)
        if found:
            pts = np.array(found) + np.asarray(nav_error, float)
            pts[:, :2] += rng.normal(0.0, cfg.position_noise, (len(pts), 2))
            pts[:, 2] = 0.0
            look.detections, look.truth = pts, truth
        return look
