"""rerun recordings, written headless in columns (rerun-sdk 0.41).

Entity layout (docs/physics-in-mujoco.md): ``world`` (Z-up view), ``world/<id>`` (pose), ``world/<id>/mesh``
(static), ``world/trails/<id>``, ``world/obstacles/<name>``, ``world/slots/<id>`` (formation
slots), ``world/sonar/<id>`` (each ping's returns and beam origin), ``world/occupancy/<id>`` (the
occupied grid cells near the vehicle, at each ping), ``events/encounters`` (text) and
``events/markers`` (points), ``telemetry/<id>/<signal>`` (scalars). Samples are buffered and
sent with ``send_columns`` every ``chunk_seconds`` of sim time, and the file is flushed each
time, so an interrupted run keeps what it had.
"""

from __future__ import annotations

import math
from collections import defaultdict
from pathlib import Path

import numpy as np

_COLORS = {"quadrotor": [230, 80, 60], "surface_vessel": [240, 240, 235],
           "fully_actuated_vessel": [200, 60, 50], "torpedo_auv": [250, 190, 30]}


class Recorder:
    def __init__(self, path: Path, recording_id: str, chunk_seconds: float = 10.0):
        import rerun as rr
        import rerun.blueprint as rrb

        self.rr = rr
        self.path = Path(path)
        self.chunk_seconds = chunk_seconds
        self.rec = rr.RecordingStream("swarm-sim", recording_id=recording_id)
        self.rec.save(str(self.path))
        self.rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self.rec.send_blueprint(rrb.Blueprint(
            rrb.Horizontal(rrb.Spatial3DView(origin="world", name="3-D"),
                           rrb.Vertical(rrb.TimeSeriesView(origin="telemetry", name="signals"),
                                        rrb.TextLogView(origin="events", name="events")),
                           column_shares=[3, 2])))
        self._t: list[float] = []
        self._pose: dict[str, list] = defaultdict(list)
        self._slots: dict[str, list] = defaultdict(list)
        self._scalars: dict[str, list] = defaultdict(list)
        self._scalar_t: dict[str, list] = defaultdict(list)
        self._trail: dict[str, list] = defaultdict(list)
        self._last_flush = 0.0

    # -- static -------------------------------------------------------------------------------
    def vehicle_mesh(self, vid: str, mesh, adapter: str) -> None:
        color = _COLORS.get(adapter, [180, 180, 180])
        self.rec.log(f"world/{vid}/mesh", self.rr.Mesh3D(
            vertex_positions=np.asarray(mesh.vertices, np.float32),
            triangle_indices=np.asarray(mesh.faces, np.uint32), albedo_factor=color), static=True)

    def obstacle(self, name: str, mesh) -> None:
        self.rec.log(f"world/obstacles/{name}", self.rr.Mesh3D(
            vertex_positions=np.asarray(mesh.vertices, np.float32),
            triangle_indices=np.asarray(mesh.faces, np.uint32), albedo_factor=[140, 115, 90]),
            static=True)

    # -- timed ----------------------------------------------------------------------------------
    def sample(self, t: float, poses: dict[str, tuple], slots: dict[str, np.ndarray],
               scalars: dict[str, float]) -> None:
        """poses: id -> (position (3,), quat [w x y z]); slots: id -> position; scalars: path -> value."""
        self._t.append(t)
        for vid, (p, q) in poses.items():
            self._pose[vid].append((p, q))
            self._trail[vid].append(p)
        for vid, p in slots.items():
            self._slots[vid].append((t, p))
        values, times = self._scalars, self._scalar_t
        for key, v in scalars.items():
            if v is not None and math.isfinite(v):
                values[key].append(float(v))
                times[key].append(t)
        if t - self._last_flush >= self.chunk_seconds:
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

    def flush(self) -> None:
        rr, rec = self.rr, self.rec
        if self._t:
            times = rr.TimeColumn("sim_time", duration=np.asarray(self._t))
            for vid, rows in self._pose.items():
                pos = np.array([r[0] for r in rows])
                quat = np.array([r[1] for r in rows])[:, [1, 2, 3, 0]]  # rerun: x y z w
                rec.send_columns(f"world/{vid}", indexes=[times],
                                 columns=rr.Transform3D.columns(translation=pos, quaternion=quat))
            for vid, rows in self._slots.items():
                if rows:
                    ts = rr.TimeColumn("sim_time", duration=np.array([r[0] for r in rows]))
                    rec.send_columns(f"world/slots/{vid}", indexes=[ts],
                                     columns=rr.Points3D.columns(positions=np.array([r[1] for r in rows])))
            for key, vals in self._scalars.items():
                ts = rr.TimeColumn("sim_time", duration=np.asarray(self._scalar_t[key]))
                rec.send_columns(key, indexes=[ts], columns=rr.Scalars.columns(scalars=np.asarray(vals)))
            rec.set_time("sim_time", duration=float(self._t[-1]))
            for vid, pts in self._trail.items():
                trail = np.asarray(pts)[:: max(1, len(pts) // 2000)]
                rec.log(f"world/trails/{vid}", rr.LineStrips3D([trail], radii=[0.05]))
            self._last_flush = self._t[-1]
        self._t.clear()
        for buf in (self._pose, self._slots, self._scalars, self._scalar_t):
            buf.clear()
        rec.flush(timeout_sec=10.0)

    def close(self) -> None:
        self.flush()
        self.rec.disconnect()
