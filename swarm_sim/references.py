"""Reference trajectories: position, velocity and heading of a path at time t (world ENU, SI)."""

from __future__ import annotations

import numpy as np

from swarm_sim.api import Target
from swarm_sim.expressions import Expression


class LinePath:
    def __init__(self, cfg):
        h = np.deg2rad(cfg.heading_deg)
        self.p0 = np.asarray(cfg.start, float)
        self.v = np.array([cfg.speed * np.cos(h), cfg.speed * np.sin(h), cfg.climb_rate])
        self.heading = float(h)

    def __call__(self, t: float) -> Target:
        return Target(self.p0 + self.v * t, self.v.copy(), self.heading)


class CirclePath:
    def __init__(self, cfg):
        self.c = np.asarray(cfg.center, float)
        self.r = cfg.radius
        self.w = (-1 if cfg.clockwise else 1) * cfg.speed / cfg.radius
        self.a0 = np.deg2rad(cfg.phase_deg)

    def __call__(self, t: float) -> Target:
        a = self.a0 + self.w * t
        p = self.c + self.r * np.array([np.cos(a), np.sin(a), 0.0])
        v = self.r * self.w * np.array([-np.sin(a), np.cos(a), 0.0])
        acc = -self.r * self.w**2 * np.array([np.cos(a), np.sin(a), 0.0])
        return Target(p, v, float(np.arctan2(v[1], v[0])), acc)


class WaypointPath:
    """Constant speed along straight legs; holds at the last point unless ``loop``."""

    def __init__(self, cfg):
        pts = np.asarray(cfg.points, float)
        if cfg.loop:
            pts = np.vstack([pts, pts[:1]])
        self.pts = pts
        seg = np.diff(pts, axis=0)
        self.len = np.linalg.norm(seg, axis=1)
        self.cum = np.concatenate([[0.0], np.cumsum(self.len)])
        self.speed, self.loop = cfg.speed, cfg.loop

    def __call__(self, t: float) -> Target:
        s = self.speed * t
        if self.loop:
            s = s % self.cum[-1]
        if s >= self.cum[-1]:
            d = self.pts[-1] - self.pts[-2]
            return Target(self.pts[-1].copy(), np.zeros(3), float(np.arctan2(d[1], d[0])))
        k = int(np.searchsorted(self.cum, s, side="right") - 1)
        k = min(max(k, 0), len(self.len) - 1)
        u = (self.pts[k + 1] - self.pts[k]) / max(self.len[k], 1e-12)
        p = self.pts[k] + u * (s - self.cum[k])
        return Target(p, u * self.speed, float(np.arctan2(u[1], u[0])))


class PointPath:
    """A fixed target (station keeping)."""

    def __init__(self, cfg):
        self.p = np.asarray(cfg.position, float)
        self.heading = None if cfg.heading_deg is None else float(np.deg2rad(cfg.heading_deg))

    def __call__(self, t: float) -> Target:
        return Target(self.p.copy(), np.zeros(3), self.heading)


class ExpressionPath:
    """x(t), y(t), z(t) as safe expressions; velocity by a central difference (1 ms)."""

    def __init__(self, cfg):
        self.f = [Expression(cfg.x), Expression(cfg.y), Expression(cfg.z)]

    def pos(self, t):
        return np.array([f(t) for f in self.f])

    def __call__(self, t: float) -> Target:
        h = 1e-3
        p = self.pos(t)
        v = (self.pos(t + h) - self.pos(max(t - h, 0.0))) / (h + min(t, h))
        heading = float(np.arctan2(v[1], v[0])) if np.linalg.norm(v[:2]) > 1e-6 else None
        return Target(p, v, heading)


class SegmentsPath:
    """Legs of constant speed V, flight-path angle gamma and turn rate omega (ENU), integrated in
    closed form: the heading psi(t) = psi_k + omega (t - t_k) and, for omega != 0,
    x = x_k + V cos(gamma) (sin psi - sin psi_k) / omega, y = y_k - V cos(gamma) (cos psi - cos psi_k)
    / omega, z = z_k + V sin(gamma) (t - t_k) (a helix; a straight line when omega = 0)."""

    def __init__(self, cfg):
        self.offset = cfg.time_offset
        self.legs = []  # (t_start, t_end, p_start, psi_start, segment)
        t0, p, psi = 0.0, np.asarray(cfg.start, float), float(np.deg2rad(cfg.heading_deg))
        for seg in cfg.segments:
            t1 = np.inf if seg.until is None else float(seg.until)
            self.legs.append((t0, t1, p, psi, seg))
            if np.isfinite(t1):
                p, psi = self._at(p, psi, seg, t1 - t0)[:2]
                t0 = t1

    @staticmethod
    def _at(p0, psi0, seg, tau):
        vh, vz, w = seg.speed * np.cos(seg.pitch), seg.speed * np.sin(seg.pitch), seg.yaw_rate
        psi = psi0 + w * tau
        if abs(w) > 1e-12:
            dx = vh * (np.sin(psi) - np.sin(psi0)) / w
            dy = -vh * (np.cos(psi) - np.cos(psi0)) / w
        else:
            dx, dy = vh * np.cos(psi0) * tau, vh * np.sin(psi0) * tau
        p = p0 + np.array([dx, dy, vz * tau])
        v = np.array([vh * np.cos(psi), vh * np.sin(psi), vz])
        a = np.array([-vh * w * np.sin(psi), vh * w * np.cos(psi), 0.0])
        return p, psi, v, a

    def __call__(self, t: float) -> Target:
        t = max(0.0, t + self.offset)
        leg = next((leg for leg in self.legs if t < leg[1]), self.legs[-1])
        t0, _, p0, psi0, seg = leg
        p, psi, v, a = self._at(p0, psi0, seg, t - t0)
        return Target(p, v, float(np.arctan2(np.sin(psi), np.cos(psi))), a)


class LinearSystemPath:
    """kappa(t) = expm(A t) kappa(0), kappa = [x, y, psi]: position [x, y, z], velocity and
    acceleration from A kappa and A^2 kappa, heading psi (wrapped to (-pi, pi])."""

    def __init__(self, cfg):
        from scipy.linalg import expm

        self.A = np.asarray(cfg.A, float)
        self.k0 = np.asarray(cfg.initial, float)
        self.z = float(cfg.z)
        self._expm = expm

    def state(self, t: float) -> np.ndarray:
        """kappa(t) (m, m, rad; the heading unwrapped)."""
        return self._expm(self.A * t) @ self.k0

    def __call__(self, t: float) -> Target:
        k = self.state(t)
        dk = self.A @ k
        ddk = self.A @ dk
        psi = float(np.arctan2(np.sin(k[2]), np.cos(k[2])))
        return Target(np.array([k[0], k[1], self.z]), np.array([dk[0], dk[1], 0.0]), psi,
                      np.array([ddk[0], ddk[1], 0.0]))


PATHS = {"line": LinePath, "circle": CirclePath, "waypoints": WaypointPath, "point": PointPath,
         "expression": ExpressionPath, "segments": SegmentsPath, "linear_system": LinearSystemPath}


def make_path(cfg):
    return PATHS[cfg.type](cfg)


class Formation:
    """Slots relative to the leader: slot_i = p_l + R(psi_l) d_i(t) ('leader_heading') or
    p_l + d_i(t) ('world'), velocity by differentiating the offset in time; or along the
    leader's path ('path'): the path point d_x metres of arc away (at the path's speed), shifted
    d_y to its left and d_z up."""

    def __init__(self, cfg):
        self.cfg = cfg
        self.leader = cfg.leader
        self.offsets = {vid: [Expression(c) for c in off] for vid, off in cfg.offsets.items()}

    def offset(self, vid: str, t: float) -> np.ndarray:
        return np.array([f(t) for f in self.offsets[vid]])

    def slot_on_path(self, vid: str, t: float, path) -> Target:
        d = self.offset(vid, t)
        speed = float(np.linalg.norm(path(t).velocity)) or 1e-9
        ts = t + d[0] / speed
        if ts >= 0:
            p = path(ts)
        else:  # behind the path's start: extend it straight back along its first direction
            p0 = path(0.0)
            p = Target(p0.position + p0.velocity * ts, p0.velocity, p0.heading)
        heading = p.heading if p.heading is not None else 0.0
        c, s = np.cos(heading), np.sin(heading)
        return Target(p.position + np.array([-s * d[1], c * d[1], d[2]]), p.velocity, None)

    def slot(self, vid: str, t: float, leader_pos, leader_vel, leader_heading) -> Target:
        """The slot's position and velocity; in the 'world' frame it keeps the leader's heading
        (every follower heads as the leader does), in the leader's heading frame none."""
        d = self.offset(vid, t)
        h = 1e-3
        dd = (self.offset(vid, t + h) - d) / h
        heading = leader_heading
        if self.cfg.frame == "leader_heading":
            c, s = np.cos(leader_heading or 0.0), np.sin(leader_heading or 0.0)
            R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            d, dd = R @ d, R @ dd
            heading = None
        return Target(np.asarray(leader_pos, float) + d, np.asarray(leader_vel, float) + dd,
                      heading)
