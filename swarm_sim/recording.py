"""rerun recordings, written headless in columns (rerun-sdk 0.41).

Entity layout (docs/looking-at-a-run.md): ``world`` (Z-up view), ``world/<id>`` (pose),
``world/<id>/mesh`` (static, true scale, a colour per vehicle), ``world/<id>/label`` (a marker
of fixed screen size with the id, so a 0.5 m drone is found in a 1 km scene),
``world/trails/<id>``, ``world/obstacles/<name>``, ``world/slots/<id>`` (formation slots),
``world/surface`` and ``world/seabed`` (``world/sea``, the moving wave surface around the swarm,
in a sea state), ``world/sonar/<id>`` (each ping's returns and beam
origin), ``world/occupancy/<id>`` (the occupied grid cells near the vehicle, at each ping),
``events/encounters`` (text) and ``events/markers`` (points); a search mission's
``world/mission/targets``, ``world/mission/contacts``, ``world/mission/footprints/<id>`` and its
coverage maps ``mission/coverage/<domain>`` (images); scalars: ``telemetry/errors/<id>/
formation`` and ``tracking`` (m), ``telemetry/heading_errors/<id>`` (rad),
``telemetry/<id>/actuators/<name>/setpoint`` and ``state``, ``telemetry/<id>/signals/<name>``
(the controller's and sensors' signals), ``telemetry/<id>/speed``, ``telemetry/mission/<name>``.
Samples are buffered and
sent with ``send_columns`` at the end of every ``chunk_seconds`` period of sim time (in a short
recording, once a second of wall time has passed since they last were; the trails are logged
at the end of every period), and the file is flushed each time, so a killed run keeps what it
had; trails are bounded (:class:`Trail`) and the file of a long run gets no footer while the
run goes, so memory stays flat; when the recording closes it is rewritten with its chunks
merged and rerun's footer (:mod:`swarm_sim.rrd`, docs/long-runs.md); a short one
(:data:`SHORT_FLUSHES`) gets its footer from rerun as it closes. :meth:`Recorder.layout` sends
the blueprint.
"""

from __future__ import annotations

import os
import time
import warnings
from collections import defaultdict
from pathlib import Path

import numpy as np

# Recordings are written without rerun's footer (see Recorder); rerun warns about that on every
# file unless told otherwise, which must be said before rerun is first imported.
os.environ.setdefault("RUST_LOG", "warn,re_log_encoding::rrd::file_sink=error")

# one colour per vehicle (matplotlib's tab10, the plots' too)
PALETTE = [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189],
           [140, 86, 75], [227, 119, 194], [127, 127, 127], [188, 189, 34], [23, 190, 207]]


def vehicle_color(index: int) -> list[int]:
    return PALETTE[index % len(PALETTE)]


class Trail:
    """A vehicle's path so far in at most ``limit`` points, in one preallocated array (bounded
    memory): every point until the limit, then every other one kept and the stride doubled, and
    so on; the newest point is always drawn."""

    def __init__(self, limit: int = 1000):
        self.stride, self.seen, self.n = 1, 0, 0
        self.kept = np.empty((limit, 3))
        self.last = np.zeros(3)

    def add(self, p) -> None:
        self.last[:] = p
        if self.seen % self.stride == 0:
            if self.n == len(self.kept):
                half = self.kept[::2].copy()
                self.n = len(half)
                self.kept[:self.n] = half
                self.stride *= 2
            if self.seen % self.stride == 0:
                self.kept[self.n] = self.last
                self.n += 1
        self.seen += 1

    def extend(self, points) -> None:
        """:meth:`add` of each of points (k, 3) in turn (the same points kept), a stride's run of
        them at a time."""
        pts = np.asarray(points, float)
        i, k = 0, len(pts)
        while i < k:
            j = i + (-self.seen) % self.stride  # the next point whose count the stride divides
            if j >= k:
                self.seen += k - i
                break
            if self.n == len(self.kept):  # full: every other one kept, the stride doubled
                half = self.kept[::2].copy()
                self.n = len(half)
                self.kept[:self.n] = half
                self.stride *= 2
                if (self.seen + j - i) % self.stride:
                    self.seen += j - i + 1
                    i = j + 1
                    continue
            take = min(len(self.kept) - self.n, (k - 1 - j) // self.stride + 1)
            self.kept[self.n:self.n + take] = pts[j:j + (take - 1) * self.stride + 1:self.stride]
            self.n += take
            end = j + (take - 1) * self.stride + 1
            self.seen += end - i
            i = end
        if k:
            self.last[:] = pts[-1]

    def points(self) -> np.ndarray:
        """(n, 3) m: the kept points, and the newest one if it was not kept."""
        pts = self.kept[:self.n]
        newest_kept = (self.seen - 1) % self.stride == 0
        return pts.copy() if newest_kept else np.vstack([pts, self.last[None]])


SHORT_FLUSHES = 20  # a recording of at most this many chunk periods is written with its footer at once
SEND_EVERY = 1.0  # s of wall time: a short recording's columns are sent at a period's end no more often


class Recorder:
    def __init__(self, path: Path, recording_id: str, chunk_seconds: float = 10.0,
                 flushes: float = float("inf")):
        """flushes: how many ``chunk_seconds`` periods the recording is expected to span (its
        duration over ``chunk_seconds``); at most SHORT_FLUSHES, it gets rerun's footer as it
        closes (no rewrite)."""
        import rerun as rr
        import rerun.blueprint as rrb

        self.rr = rr
        self.path = Path(path)
        self.chunk_seconds = chunk_seconds
        self.rec = rr.RecordingStream("swarm-sim", recording_id=recording_id)
        # No footer while a long run goes: rerun's file sink keeps an index entry per chunk in
        # memory until the file is closed (the footer's manifest), which grows without bound.
        # close() rewrites such a file with its chunks merged and the footer (swarm_sim.rrd). A
        # short one's index is small (at most SHORT_FLUSHES chunks an entity, ~1.7 kB each) and
        # its chunks few: rerun writes its footer as it closes, which costs no rewrite.
        self.short = flushes <= SHORT_FLUSHES
        self.rec.save(str(self.path), write_footer=self.short)
        self.blueprint = None
        self.rrb = rrb
        self.rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self.colors: dict[str, list[int]] = {}
        self._t: list[np.ndarray] = []  # blocks of sample times (s)
        self._pose: dict[str, list] = defaultdict(list)
        self._slots: dict[str, list] = defaultdict(list)
        self._scalars: dict[str, list] = defaultdict(list)
        self._scalar_t: dict[str, list] = defaultdict(list)
        self._trail: dict[str, Trail] = defaultdict(Trail)
        self._last_chunk = 0.0  # s: the sim time the trails were last logged at
        self._last_t = None  # s: the newest sample's time
        self._sent_at = time.perf_counter()  # wall s: when the buffered columns were last sent

    # -- static -------------------------------------------------------------------------------
    def vehicle(self, vid: str, mesh, color: list[int]) -> None:
        """The vehicle's mesh (body frame, true scale) and its labelled marker, in its colour."""
        rr = self.rr
        self.colors[vid] = color
        if mesh is not None:
            self.rec.log(f"world/{vid}/mesh", rr.Mesh3D(
                vertex_positions=np.asarray(mesh.vertices, np.float32),
                triangle_indices=np.asarray(mesh.faces, np.uint32), albedo_factor=color), static=True)
        self.rec.log(f"world/{vid}/label", rr.Points3D([[0.0, 0.0, 0.0]], radii=rr.Radius.ui_points(5.0),
                                                       colors=[color], labels=[vid]), static=True)
        self.rec.log(f"world/slots/{vid}", rr.Points3D.from_fields(radii=rr.Radius.ui_points(4.0),
                                                                   colors=[color]), static=True)

    def extend_trail(self, vid: str, points) -> None:
        """Points (n, 3) m a vehicle went through before this recording began (a resumed run)."""
        self._trail[vid].extend(points)

    def surface(self, center, half_size: float, seabed_depth: float | None, flat: bool = True) -> None:
        """The water surface (z = 0) as a grid of lines, so what is under it stays visible
        (unless not ``flat``: a sea state draws :meth:`sea`), and a flat seabed as a solid
        plane; ``half_size`` m around center."""
        rr = self.rr
        cx, cy, h = float(center[0]), float(center[1]), float(half_size)
        if flat:
            ticks = np.linspace(-h, h, 21)
            lines = [[[cx + x, cy - h, 0.0], [cx + x, cy + h, 0.0]] for x in ticks]
            lines += [[[cx - h, cy + y, 0.0], [cx + h, cy + y, 0.0]] for y in ticks]
            self.rec.log("world/surface", rr.LineStrips3D(lines, radii=rr.Radius.ui_points(0.6),
                                                          colors=[[70, 140, 220]]), static=True)
        if seabed_depth is not None:
            z = -float(seabed_depth)
            quad = np.array([[cx - h, cy - h, z], [cx + h, cy - h, z], [cx + h, cy + h, z],
                             [cx - h, cy + h, z]], np.float32)
            faces = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)
            self.rec.log("world/seabed", rr.Mesh3D(vertex_positions=quad, triangle_indices=faces,
                                                   albedo_factor=[120, 105, 80]), static=True)

    def sea(self, t: float, field, center, half_size: float, lines: int = 31, points: int = 61) -> None:
        """The wave surface eta(x, y, t) (:class:`swarm_sim.physics.waves.WaveField`) on a square
        patch ``half_size`` m around center, as a grid of lines that moves with the waves."""
        rr = self.rr
        self.rec.set_time("sim_time", duration=float(t))
        cx, cy, h = float(center[0]), float(center[1]), float(half_size)
        ticks = np.linspace(-h, h, lines)
        along = np.linspace(-h, h, points)
        fixed = np.broadcast_to(ticks[:, None], (lines, points))  # one line per row
        runs = np.broadcast_to(along[None, :], (lines, points))
        strips = []
        for x, y in ((cx + fixed, cy + runs), (cx + runs, cy + fixed)):  # constant x, constant y
            z = field.elevation(x, y, t)
            strips += [np.column_stack([x[i], y[i], z[i]]) for i in range(lines)]
        self.rec.log("world/sea", rr.LineStrips3D(np.asarray(strips, np.float32),
                                                  radii=rr.Radius.ui_points(0.6),
                                                  colors=[[70, 140, 220]]))

    def layout(self, vehicles: dict[str, dict], center, span: float, mission: list[str] = (),
               networks: list[str] = ()) -> None:
        """The blueprint: the 3-D view (eye on the swarm's start), the errors of all vehicles on
        one axis, per vehicle a tab of its actuators (setpoint and state, one axis each) and one
        of its signals (one axis each), the events; the time panel following the end. vehicles:
        id -> {"actuators": [...], "signals": [...]}; center, span: the course the eye frames (m);
        mission: the domains of a search's coverage maps (a row of them with its progress);
        networks: the comms networks (a tab each: its messages so far and its bits per second)."""
        rrb = self.rrb
        c = np.asarray(center, float)
        eye = rrb.EyeControls3D(position=(c + np.array([-0.45, -0.75, 0.45]) * span).tolist(),
                                look_target=c.tolist(), eye_up=[0.0, 0.0, 1.0])

        whole = rrb.VisibleTimeRange("sim_time", start=rrb.TimeRangeBoundary.infinite(),
                                     end=rrb.TimeRangeBoundary.infinite())

        def series(origin, name):  # the whole run, up to the time cursor
            return rrb.TimeSeriesView(origin=origin, name=name, time_ranges=whole)

        def grid(vid, group, names):
            views = [series(f"telemetry/{vid}/{group}/{n}", n) for n in names]
            return rrb.Grid(*views, name=f"{vid} {group}")

        actuators = [grid(v, "actuators", d["actuators"]) for v, d in vehicles.items() if d["actuators"]]
        signals = [grid(v, "signals", d["signals"]) for v, d in vehicles.items() if d["signals"]]
        errors = series("telemetry/errors", "formation and tracking errors (m)")
        headings = series("telemetry/heading_errors", "heading errors (rad)")
        right = [rrb.Horizontal(errors, headings, column_shares=[3, 2])]
        if mission:
            right.append(rrb.Horizontal(
                *[rrb.Spatial2DView(origin=f"mission/coverage/{d}", name=f"{d} coverage") for d in mission],
                series("telemetry/mission", "mission: found, coverage")))
        if actuators:
            right.append(rrb.Tabs(*actuators, name="actuators"))
        if signals:
            right.append(rrb.Tabs(*signals, name="signals"))
        if networks:
            right.append(rrb.Tabs(*[rrb.Horizontal(
                series(f"telemetry/comms/{n}/messages", f"{n}: link messages so far"),
                series(f"telemetry/comms/{n}/bits_per_second", f"{n}: bits/s transmitted"),
                name=f"comms {n}") for n in networks], name="communication"))
        right.append(rrb.TextLogView(origin="events", name="events"))
        self.blueprint = rrb.Blueprint(
            rrb.Horizontal(rrb.Spatial3DView(origin="world", name="3-D", eye_controls=eye),
                           rrb.Vertical(*right, row_shares=[2, 3, 3, 3, 2][:len(right) - 1] + [1]),
                           column_shares=[3, 2]),
            rrb.BlueprintPanel(state="collapsed"), rrb.SelectionPanel(state="collapsed"),
            rrb.TimePanel(state="collapsed", timeline="sim_time", play_state="following"))
        self.rec.send_blueprint(self.blueprint)

    def obstacle(self, name: str, mesh) -> None:
        self.rec.log(f"world/obstacles/{name}", self.rr.Mesh3D(
            vertex_positions=np.asarray(mesh.vertices, np.float32),
            triangle_indices=np.asarray(mesh.faces, np.uint32), albedo_factor=[140, 115, 90]),
            static=True)

    # -- timed ----------------------------------------------------------------------------------
    def sample(self, t: float, poses: dict[str, tuple], slots: dict[str, np.ndarray],
               scalars: dict[str, float]) -> None:
        """poses: id -> (position (3,), quat [w x y z]); slots: id -> position; scalars: path -> value."""
        self.samples(np.array([float(t)]),
                     {vid: (np.asarray(p, float)[None], np.asarray(q, float)[None])
                      for vid, (p, q) in poses.items()},
                     {vid: np.asarray(p, float)[None] for vid, p in slots.items()},
                     {k: np.array([np.nan if v is None else float(v)]) for k, v in scalars.items()})

    def samples(self, times: np.ndarray, poses: dict[str, tuple], slots: dict[str, np.ndarray],
                scalars: dict[str, np.ndarray]) -> None:
        """A block of samples at times (T,) s: poses id -> (positions (T, 3), quats (T, 4) [w x y
        z]); slots id -> positions (T, 3); scalars path -> values (T,) (the non-finite ones
        left out)."""
        self._t.append(np.asarray(times, float))
        for vid, (p, q) in poses.items():
            self._pose[vid].append((p, q))
            self._trail[vid].extend(p)
        for vid, p in slots.items():
            self._slots[vid].append((times, p))
        values, at = self._scalars, self._scalar_t
        keys = list(scalars)
        if keys:
            block = np.array([scalars[k] for k in keys], float).reshape(len(keys), len(times))
            finite = np.isfinite(block)
            whole, some = finite.all(axis=1).tolist(), finite.any(axis=1).tolist()
            for r, key in enumerate(keys):
                if whole[r]:
                    values[key].append(block[r])
                    at[key].append(times)
                elif some[r]:
                    values[key].append(block[r][finite[r]])
                    at[key].append(times[finite[r]])
        self._last_t = float(times[-1])
        if self._last_t - self._last_chunk >= self.chunk_seconds:
            self._chunk_ends(self._last_t)

    def _chunk_ends(self, t: float) -> None:
        """``chunk_seconds`` of sim time have passed: the trails as they stand logged at t (s),
        and what is buffered sent; in a short recording only if SEND_EVERY s of wall time have
        passed since it last was (a fast run sends its columns in fewer, longer chunks: the
        recording holds the same). A long one sends at every period: chunks of one size keep
        its memory flat (chunks sized by the wall clock grew it by 24 MB per simulated hour of
        the default scenario, measured)."""
        rr, rec = self.rr, self.rec
        rec.set_time("sim_time", duration=t)
        for vid, pts in self._trail.items():
            rec.log(f"world/trails/{vid}", rr.LineStrips3D(
                [pts.points()], radii=rr.Radius.ui_points(1.5), colors=[self.colors.get(vid, [200] * 3)]))
        self._last_chunk = t
        if not self.short or time.perf_counter() - self._sent_at >= SEND_EVERY:
            self.flush()

    def event(self, t: float, text: str, position, level: str = "INFO") -> None:
        rr = self.rr
        self.rec.set_time("sim_time", duration=float(t))
        self.rec.log("events/encounters", rr.TextLog(text, level=level))
        self.rec.log("events/markers", rr.Points3D([position], radii=[0.8],
                                                   colors=[[255, 60, 60] if level == "WARN"
                                                           else [255, 200, 0]]))

    def sonar(self, t: float, vid: str, origin, hits) -> None:
        """One ping's return points (k, 3) and the beam origin, logged at once."""
        rr = self.rr
        self.rec.set_time("sim_time", duration=float(t))
        self.rec.log(f"world/sonar/{vid}/hits", rr.Points3D(np.asarray(hits, np.float32).reshape(-1, 3),
                                                           radii=[0.6], colors=[[60, 230, 255]]))
        self.rec.log(f"world/sonar/{vid}/origin", rr.Points3D([origin], radii=[0.3]))

    def occupancy(self, t: float, vid: str, centres, size: float) -> None:
        """Occupied cells (k, 3) near a vehicle, as boxes of edge ``size`` m."""
        rr = self.rr
        self.rec.set_time("sim_time", duration=float(t))
        c = np.asarray(centres, np.float32).reshape(-1, 3)
        self.rec.log(f"world/occupancy/{vid}", rr.Boxes3D(centers=c, half_sizes=np.full_like(c, size / 2),
                                                          colors=[[255, 120, 40]]))

    # -- a search mission (swarm_sim.mission) -------------------------------------------------
    def targets(self, t: float, targets: list, found: set) -> None:
        """The mission's targets, labelled; found ones green, the others orange (surface) or
        yellow (seabed); logged again whenever one is found."""
        rr = self.rr
        self.rec.set_time("sim_time", duration=float(t))
        colors = [[40, 220, 90] if tg.name in found else [255, 130, 0] if tg.kind == "surface"
                  else [250, 220, 30] for tg in targets]
        self.rec.log("world/mission/targets", rr.Points3D(
            [tg.position for tg in targets], radii=rr.Radius.ui_points(6.0), colors=colors,
            labels=[tg.name for tg in targets]))

    def footprint(self, t: float, vid: str, polygon) -> None:
        """A camera's footprint on the water (a closed outline)."""
        rr = self.rr
        self.rec.set_time("sim_time", duration=float(t))
        ring = np.column_stack([polygon, np.full(len(polygon), 0.3)])
        self.rec.log(f"world/mission/footprints/{vid}", rr.LineStrips3D(
            [np.vstack([ring, ring[:1]])], radii=rr.Radius.ui_points(1.0),
            colors=[self.colors.get(vid, [255] * 3)]))

    def contacts(self, t: float, positions, false: list[bool]) -> None:
        """Every contact confirmed so far (red: no target there)."""
        rr = self.rr
        self.rec.set_time("sim_time", duration=float(t))
        self.rec.log("world/mission/contacts", rr.Points3D(
            np.asarray(positions, np.float32).reshape(-1, 3), radii=rr.Radius.ui_points(4.0),
            colors=[[230, 30, 30] if f else [255, 255, 255] for f in false]))

    def coverage(self, t: float, domain: str, first_seen: np.ndarray, extent, targets: list,
                 found: set = frozenset()) -> None:
        """The coverage map of a domain as an image (north up; grey: not seen yet, then the time
        it was first seen, dark to light), with the targets on it (green once found, else red)."""
        rr = self.rr
        import matplotlib

        self.rec.set_time("sim_time", duration=float(t))
        seen = np.isfinite(first_seen)
        scale = np.where(seen, first_seen, 0.0) / max(float(t), 1e-9)
        rgb = (matplotlib.colormaps["viridis"](scale)[..., :3] * 255).astype(np.uint8)
        rgb[~seen] = (60, 60, 60)
        self.rec.log(f"mission/coverage/{domain}", rr.Image(rgb[::-1]))
        x0, x1, y0, y1 = extent
        ny, nx = first_seen.shape
        mine = [tg for tg in targets if tg.kind == domain]
        if mine:
            uv = [[(tg.position[0] - x0) / (x1 - x0) * nx, (y1 - tg.position[1]) / (y1 - y0) * ny]
                  for tg in mine]
            self.rec.log(f"mission/coverage/{domain}/targets", rr.Points2D(
                uv, radii=rr.Radius.ui_points(5.0), labels=[tg.name for tg in mine],
                colors=[[40, 220, 90] if tg.name in found else [255, 80, 80] for tg in mine]))

    def flush(self, wait: bool = False) -> None:
        """What is buffered, sent; the file's writer started on it (``wait``: until it is
        written, else in the background: a run does not wait on its disk)."""
        rr, rec = self.rr, self.rec
        if self._t:
            t_all = np.concatenate(self._t)
            times = rr.TimeColumn("sim_time", duration=t_all)
            for vid, rows in self._pose.items():
                pos = np.concatenate([r[0] for r in rows])
                quat = np.concatenate([r[1] for r in rows])[:, [1, 2, 3, 0]]  # rerun: x y z w
                rec.send_columns(f"world/{vid}", indexes=[times],
                                 columns=rr.Transform3D.columns(translation=pos, quaternion=quat))
            for vid, rows in self._slots.items():
                if rows:
                    ts = rr.TimeColumn("sim_time", duration=np.concatenate([r[0] for r in rows]))
                    rec.send_columns(f"world/slots/{vid}", indexes=[ts], columns=rr.Points3D.columns(
                        positions=np.concatenate([r[1] for r in rows])))
            for key, vals in self._scalars.items():
                ts = rr.TimeColumn("sim_time", duration=np.concatenate(self._scalar_t[key]))
                rec.send_columns(key, indexes=[ts],
                                 columns=rr.Scalars.columns(scalars=np.concatenate(vals)))
        self._t.clear()
        for buf in (self._pose, self._slots, self._scalars, self._scalar_t):
            buf.clear()
        rec.flush(timeout_sec=10.0 if wait else 0.0)
        self._sent_at = time.perf_counter()

    def close(self) -> dict:
        """Send what is buffered (the trails at the last sample too) and close the file; a long
        recording is then given rerun's footer with its chunks merged (:func:`swarm_sim.rrd.finish`),
        a short one has it from rerun already. Returns the chunk counts before and after the
        merge (0 and 0 where there was none)."""
        from swarm_sim.rrd import finish

        if self._last_t is not None and self._last_t > self._last_chunk:  # the trails at the end
            self._chunk_ends(self._last_t)
        self.flush(wait=True)
        self.rec.disconnect()
        if self.short:  # its footer written as it closed
            return {"chunks_in": 0, "chunks_out": 0}
        try:
            return finish(self.path, self.blueprint)
        except Exception as exc:  # the recording is complete without its footer: keep the run's outputs
            warnings.warn(f"{self.path}: could not write rerun's footer ({type(exc).__name__}: {exc}); "
                          "the recording is complete but without it", RuntimeWarning, stacklevel=2)
            return {"chunks_in": 0, "chunks_out": 0}
