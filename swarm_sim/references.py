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

    def rows(self, times: np.ndarray) -> tuple[np.ndarray, ...]:
        """The targets at several times (s) at once, as :meth:`__call__` gives them one by one
        (the same operations): position, velocity, acceleration (T, 3), heading (T,)."""
        t = np.asarray(times, float)[:, None]
        n = len(t)
        return (self.p0 + self.v * t, np.tile(self.v, (n, 1)), np.zeros((n, 3)),
                np.full(n, self.heading))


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

    def rows(self, times: np.ndarray) -> tuple[np.ndarray, ...]:
        """:meth:`LinePath.rows` of the circle: the same operations as :meth:`__call__`, element
        by element (numpy's cos, sin and arctan2 give an array's elements as they give each)."""
        a = self.a0 + self.w * np.asarray(times, float)
        cos, sin, zero = np.cos(a), np.sin(a), np.zeros(len(a))
        p = self.c + self.r * np.stack([cos, sin, zero], axis=1)
        rw, rww = self.r * self.w, -self.r * self.w**2
        v = rw * np.stack([-sin, cos, zero], axis=1)
        acc = rww * np.stack([cos, sin, zero], axis=1)
        return p, v, acc, np.arctan2(v[:, 1], v[:, 0])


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

    def rows(self, times: np.ndarray) -> tuple[np.ndarray, ...]:
        """:meth:`LinePath.rows` of the legs: :meth:`__call__`'s operations element by element,
        each time on the leg it finds for it (held at the last point past the end)."""
        s = self.speed * np.asarray(times, float)
        if self.loop:
            s = s % self.cum[-1]
        k = np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, len(self.len) - 1)
        u = (self.pts[k + 1] - self.pts[k]) / np.maximum(self.len[k], 1e-12)[:, None]
        p = self.pts[k] + u * (s - self.cum[k])[:, None]
        v, heading = u * self.speed, np.arctan2(u[:, 1], u[:, 0])
        end = s >= self.cum[-1]
        if end.any():
            d = self.pts[-1] - self.pts[-2]
            p[end], v[end], heading[end] = self.pts[-1], 0.0, np.arctan2(d[1], d[0])
        return p, v, np.zeros((len(s), 3)), heading


class PointPath:
    """A fixed target (station keeping)."""

    def __init__(self, cfg):
        self.p = np.asarray(cfg.position, float)
        self.heading = None if cfg.heading_deg is None else float(np.deg2rad(cfg.heading_deg))

    def __call__(self, t: float) -> Target:
        return Target(self.p.copy(), np.zeros(3), self.heading)

    def rows(self, times: np.ndarray) -> tuple[np.ndarray, ...]:
        """:meth:`LinePath.rows` of a fixed target."""
        n = len(times)
        heading = np.nan if self.heading is None else self.heading
        return np.tile(self.p, (n, 1)), np.zeros((n, 3)), np.zeros((n, 3)), np.full(n, heading)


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

    def rows(self, times: np.ndarray) -> tuple[np.ndarray, ...]:
        """:meth:`LinePath.rows` of the legs: :meth:`_at`'s operations element by element, each
        time on the leg :meth:`__call__` finds for it."""
        t = np.maximum(0.0, np.asarray(times, float) + self.offset)
        n = len(t)
        p, v, a, heading = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3)), np.empty(n)
        leg = np.full(n, len(self.legs) - 1)
        for k in range(len(self.legs) - 1, -1, -1):  # the first leg whose end is after t
            leg[t < self.legs[k][1]] = k
        for k in np.unique(leg).tolist():
            at = leg == k
            t0, _, p0, psi0, seg = self.legs[k]
            tau = t[at] - t0
            vh, vz, w = seg.speed * np.cos(seg.pitch), seg.speed * np.sin(seg.pitch), seg.yaw_rate
            psi = psi0 + w * tau
            sin, cos = np.sin(psi), np.cos(psi)
            if abs(w) > 1e-12:
                dx = vh * (sin - np.sin(psi0)) / w
                dy = -vh * (cos - np.cos(psi0)) / w
            else:
                dx, dy = vh * np.cos(psi0) * tau, vh * np.sin(psi0) * tau
            p[at] = p0 + np.stack([dx, dy, vz * tau], axis=1)
            v[at] = np.stack([vh * cos, vh * sin, np.full(len(tau), vz)], axis=1)
            a[at] = np.stack([-vh * w * sin, vh * w * cos, np.zeros(len(tau))], axis=1)
            heading[at] = np.arctan2(sin, cos)
        return p, v, a, heading


class LinearSystemPath:
    """kappa(t) = expm(A t) kappa(0), kappa = [x, y, psi]: position [x, y, z], velocity and
    acceleration from A kappa and A^2 kappa, heading psi (wrapped to (-pi, pi]). The matrix
    exponential is :func:`swarm_sim.compiled_math.expm3` (Higham 2005)."""

    def __init__(self, cfg):
        self.A = np.asarray(cfg.A, float)
        self.k0 = np.asarray(cfg.initial, float)
        self.z = float(cfg.z)

    def state(self, t: float) -> np.ndarray:
        """kappa(t) (m, m, rad; the heading unwrapped)."""
        return self._rows(np.array([float(t)]))[0][0]

    def _rows(self, times: np.ndarray):
        from swarm_sim.compiled_math import linear_system_rows

        n = len(times)
        k, dk, ddk = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
        linear_system_rows(self.A, self.k0, np.ascontiguousarray(times, float), k, dk, ddk)
        return k, dk, ddk

    def rows(self, times: np.ndarray) -> tuple[np.ndarray, ...]:
        """:meth:`LinePath.rows` of the linear system (what :meth:`__call__` gives, at once)."""
        k, dk, ddk = self._rows(np.asarray(times, float))
        zero = np.zeros(len(k))
        pos = np.column_stack([k[:, 0], k[:, 1], np.full(len(k), self.z)])
        return (pos, np.column_stack([dk[:, 0], dk[:, 1], zero]),
                np.column_stack([ddk[:, 0], ddk[:, 1], zero]),
                np.arctan2(np.sin(k[:, 2]), np.cos(k[:, 2])))

    def __call__(self, t: float) -> Target:
        pos, vel, acc, heading = self.rows(np.array([float(t)]))
        return Target(pos[0], vel[0], float(heading[0]), acc[0])


def lawnmower_corners(area, spacing: float, legs_heading_deg: float = 0.0) -> np.ndarray:
    """Corner points (n, 2) of a lawnmower (boustrophedon) over area [[x0, y0], [x1, y1]] (m):
    ceil(width / spacing) legs across the whole length, ``spacing`` m apart and centred on the
    area, the first along its lower edge going +x (legs along y for 90 deg: going +y)."""
    (x0, y0), (x1, y1) = area
    if legs_heading_deg == 90:  # legs along y: lay it out with the axes swapped
        return lawnmower_corners([[y0, x0], [y1, x1]], spacing)[:, ::-1].copy()
    n = max(1, int(np.ceil((y1 - y0) / spacing - 1e-9)))
    ys = 0.5 * (y0 + y1) + (np.arange(n) - (n - 1) / 2) * spacing
    pts = []
    for k, y in enumerate(ys):
        ends = (x0, x1) if k % 2 == 0 else (x1, x0)
        pts += [(ends[0], y), (ends[1], y)]
    return np.array(pts, float)


def expanding_square_corners(area, spacing: float) -> np.ndarray:
    """Corner points (n, 2) of an expanding square from the centre of area (m): legs east,
    north, west, south, ... of lengths s, s, 2s, 2s, 3s, ... (s = spacing; IAMSAR's pattern),
    until a ring's half-width reaches the area's, then one leg as long again to close it."""
    (x0, y0), (x1, y1) = area
    p = np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1)])
    dirs = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    half = 0.5 * max(x1 - x0, y1 - y0)
    pts, k = [p.copy()], 0
    while True:
        k += 1
        length = np.ceil(k / 2) * spacing
        p = p + length * dirs[(k - 1) % 4]
        pts.append(p.copy())
        if k % 2 == 0 and 0.5 * length >= half:  # this ring's half-width reaches the area's edge
            break
    pts.append(p + length * dirs[k % 4])  # the last leg closes the outer ring
    return np.array(pts)


class RoundedPolyline:
    """A polyline (m, 2-D) flown with each corner rounded by an arc of radius ``radius`` (less
    where a leg is too short for it: each leg lends at most half its length to either corner),
    as pieces of constant curvature kappa (0 on the legs, +-1/r on the arcs, positive turning
    left); :meth:`at` gives position, unit tangent, heading and curvature at arc length s."""

    def __init__(self, points, radius: float):
        pts = np.asarray(points, float)
        keep = np.r_[True, np.linalg.norm(np.diff(pts, axis=0), axis=1) > 1e-9]
        pts = pts[keep]
        seg = np.diff(pts, axis=0)
        lengths = np.linalg.norm(seg, axis=1)
        u = seg / lengths[:, None]
        cut_in, cut_out = np.zeros(len(seg)), np.zeros(len(seg))  # what the arcs take of each leg
        arcs = []
        for i in range(1, len(pts) - 1):
            turn = float(np.arctan2(u[i - 1, 0] * u[i, 1] - u[i - 1, 1] * u[i, 0], u[i - 1] @ u[i]))
            if abs(turn) < 1e-9:
                arcs.append(None)
                continue
            d = min(radius * np.tan(abs(turn) / 2), 0.5 * lengths[i - 1], 0.5 * lengths[i])
            cut_out[i - 1], cut_in[i] = d, d
            arcs.append((d / np.tan(abs(turn) / 2), turn))
        self.pieces = []  # (start point, heading at start, curvature, length)
        for i in range(len(seg)):
            start = pts[i] + u[i] * cut_in[i]
            psi = float(np.arctan2(u[i, 1], u[i, 0]))
            self.pieces.append((start, psi, 0.0, lengths[i] - cut_in[i] - cut_out[i]))
            if i < len(arcs) and arcs[i] is not None:
                r, turn = arcs[i]
                self.pieces.append((pts[i + 1] - u[i] * cut_out[i], psi, np.sign(turn) / r, abs(turn) * r))
        self.starts = np.concatenate([[0.0], np.cumsum([p[3] for p in self.pieces])])
        self.length = float(self.starts[-1])
        self.min_radius = min((1.0 / abs(p[2]) for p in self.pieces if p[2]), default=np.inf)

    def at(self, s: float):
        """(position (2,), tangent (2,), heading (rad), curvature (1/m)) at arc length s (m),
        clamped to the ends."""
        s = min(max(s, 0.0), self.length)
        k = min(int(np.searchsorted(self.starts, s, side="right")) - 1, len(self.pieces) - 1)
        p0, psi0, kappa, _ = self.pieces[k]
        sigma = s - self.starts[k]
        psi = psi0 + kappa * sigma
        if kappa:
            p = p0 + np.array([np.sin(psi) - np.sin(psi0), np.cos(psi0) - np.cos(psi)]) / kappa
        else:
            p = p0 + sigma * np.array([np.cos(psi0), np.sin(psi0)])
        return p, np.array([np.cos(psi), np.sin(psi)]), float(np.arctan2(np.sin(psi), np.cos(psi))), kappa


class SurveyPath:
    """A survey pattern (:func:`lawnmower_corners`, :func:`expanding_square_corners`) from its
    launch point, corners rounded (:class:`RoundedPolyline`), at constant speed v after ``hold``
    s and constant height z; it stops at its end. :meth:`shifted` gives a parallel path ``lateral``
    m to the left: position p + lateral n, velocity v (1 - kappa lateral) T, acceleration
    v^2 kappa (1 - kappa lateral) n (n the left normal, T the tangent)."""

    def __init__(self, cfg, lateral: float = 0.0, z: float | None = None):
        self.cfg = cfg
        corners = (lawnmower_corners(cfg.area, cfg.spacing, cfg.legs_heading_deg)
                   if cfg.pattern == "lawnmower" else expanding_square_corners(cfg.area, cfg.spacing))
        if cfg.launch is not None:
            corners = np.vstack([cfg.launch, corners])
        self.corners = corners
        self.line = RoundedPolyline(corners, cfg.turn_radius or 0.5 * cfg.spacing)
        self.lateral = float(lateral)
        self.z = float(cfg.z if z is None else z)
        self.duration = cfg.hold + self.line.length / cfg.speed  # s to the end of the pattern

    def shifted(self, lateral: float, z: float) -> SurveyPath:
        return SurveyPath(self.cfg, lateral, z)

    def __call__(self, t: float) -> Target:
        v = self.cfg.speed
        s = v * (t - self.cfg.hold)
        p, T, psi, kappa = self.line.at(s)
        n = np.array([-T[1], T[0]])
        moving = 0.0 < s < self.line.length
        stretch = 1.0 - kappa * self.lateral
        vel = v * stretch * T if moving else np.zeros(2)
        acc = v * v * kappa * stretch * n if moving else np.zeros(2)
        xy = p + self.lateral * n
        return Target(np.array([xy[0], xy[1], self.z]), np.array([vel[0], vel[1], 0.0]), psi,
                      np.array([acc[0], acc[1], 0.0]))

    def rows(self, times: np.ndarray) -> tuple[np.ndarray, ...]:
        """:meth:`LinePath.rows` of the pattern: :meth:`__call__`'s operations (and
        :meth:`RoundedPolyline.at`'s) element by element, each time on the piece it finds."""
        v, line = self.cfg.speed, self.line
        s_raw = v * (np.asarray(times, float) - self.cfg.hold)
        s = np.minimum(np.maximum(s_raw, 0.0), line.length)
        k = np.minimum(np.searchsorted(line.starts, s, side="right") - 1, len(line.pieces) - 1)
        p0 = np.array([piece[0] for piece in line.pieces])[k]
        psi0 = np.array([piece[1] for piece in line.pieces], float)[k]
        kappa = np.array([piece[2] for piece in line.pieces], float)[k]
        sigma = s - line.starts[k]
        psi = psi0 + kappa * sigma
        sin, cos = np.sin(psi), np.cos(psi)
        p = np.empty((len(s), 2))
        bent = kappa != 0
        p[bent] = p0[bent] + np.stack([sin[bent] - np.sin(psi0[bent]),
                                       np.cos(psi0[bent]) - cos[bent]], axis=1) / kappa[bent, None]
        flat = ~bent
        p[flat] = p0[flat] + sigma[flat, None] * np.stack([np.cos(psi0[flat]), np.sin(psi0[flat])], axis=1)
        normal = np.stack([-sin, cos], axis=1)
        moving = ((0.0 < s_raw) & (s_raw < line.length))[:, None]
        stretch = 1.0 - kappa * self.lateral
        vel = np.where(moving, (v * stretch)[:, None] * np.stack([cos, sin], axis=1), 0.0)
        acc = np.where(moving, (v * v * kappa * stretch)[:, None] * normal, 0.0)
        xy = p + self.lateral * normal
        n, zero = len(s), np.zeros((len(s), 1))
        return (np.hstack([xy, np.full((n, 1), self.z)]), np.hstack([vel, zero]),
                np.hstack([acc, zero]), np.arctan2(sin, cos))


PATHS = {"line": LinePath, "circle": CirclePath, "waypoints": WaypointPath, "point": PointPath,
         "expression": ExpressionPath, "segments": SegmentsPath, "linear_system": LinearSystemPath,
         "survey": SurveyPath}


def path_rows(path, times: np.ndarray) -> tuple[np.ndarray, ...]:
    """A path's position, velocity, acceleration (T, 3) and heading (T,, rad, NaN for none)
    at T times (s): its ``rows`` where it has them, else one call per time."""
    rows_of = getattr(path, "rows", None)
    if rows_of is not None:
        return rows_of(times)
    targets = [path(t) for t in np.asarray(times, float).tolist()]
    return (np.array([g.position for g in targets], float).reshape(-1, 3),
            np.array([g.velocity for g in targets], float).reshape(-1, 3),
            np.array([g.acceleration for g in targets], float).reshape(-1, 3),
            np.array([np.nan if g.heading is None else g.heading for g in targets], float))


def make_path(cfg, leader_path=None):
    """The path of a reference; a 'parallel' one is the leader's (a survey path) shifted."""
    if cfg.type == "parallel":
        if not isinstance(leader_path, SurveyPath):
            raise ValueError("a 'parallel' reference needs a top-level 'survey' reference to shift")
        return leader_path.shifted(cfg.lateral, cfg.z)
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
        """:meth:`slots_on_path` at one time."""
        position, velocity = self.slots_on_path(vid, np.array([float(t)]), path)
        return Target(position[0], velocity[0], None)

    def slots_on_path(self, vid: str, times: np.ndarray, path) -> tuple[np.ndarray, np.ndarray]:
        """The slots along the leader's path at T times (s): the path's point d_x m of arc
        away, reached at t + d_x / |v(t)| at the path's speed |v(t)| (m/s), shifted d_y to the
        left of its heading and d_z up; behind the path's start the path goes on straight back
        along its first direction. Position and velocity (T, 3) each (m, m/s)."""
        t = np.asarray(times, float)
        exprs = self.offsets[vid]
        d = np.column_stack([f.at_times(t) for f in exprs]).reshape(len(t), 3)
        v = path_rows(path, t)[1]
        speed = np.sqrt(v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1] + v[:, 2] * v[:, 2])
        speed[speed == 0.0] = 1e-9
        ts = t + d[:, 0] / speed
        behind = ts < 0
        p, pv, _, heading = path_rows(path, np.where(behind, 0.0, ts))
        p[behind] += pv[behind] * ts[behind, None]
        heading = np.where(np.isnan(heading), 0.0, heading)
        c, s = np.cos(heading), np.sin(heading)
        return p + np.column_stack([-s * d[:, 1], c * d[:, 1], d[:, 2]]), pv

    def offset_and_rate(self, vid: str, t: float) -> tuple[np.ndarray, np.ndarray]:
        """d_i(t) (m) and its rate (m/s, a forward difference over 1 ms)."""
        d = self.offset(vid, t)
        h = 1e-3
        return d, (self.offset(vid, t + h) - d) / h

    def offsets_and_rates(self, vid: str, times: list[float]) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`offset_and_rate` at each of T times (s), (T, 3) each: the same numbers (each
        expression called at each time, the difference taken element by element)."""
        exprs, h = self.offsets[vid], 1e-3
        t = np.asarray(times, float)
        d = np.column_stack([f.at_times(t) for f in exprs]).reshape(len(t), 3)
        ahead = np.column_stack([f.at_times(t + h) for f in exprs]).reshape(len(t), 3)
        return d, (ahead - d) / h

    def slot(self, vid: str, t: float, leader_pos, leader_vel, leader_heading) -> Target:
        """The slot's position and velocity; in the 'world' frame it keeps the leader's heading
        (every follower heads as the leader does), in the leader's heading frame none."""
        d, dd = self.offset_and_rate(vid, t)
        heading = leader_heading
        if self.cfg.frame == "leader_heading":
            c, s = np.cos(leader_heading or 0.0), np.sin(leader_heading or 0.0)
            R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            d, dd = R @ d, R @ dd
            heading = None
        return Target(np.asarray(leader_pos, float) + d, np.asarray(leader_vel, float) + dd,
                      heading)
