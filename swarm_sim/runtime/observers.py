"""Observers of a run: hooks the runner calls, each with one concern.

- :class:`TimeSeries`: the sampled arrays (the keys of ``timeseries.npz``).
- :class:`Encounters`: vehicles entering an obstacle's detection or safety radius, or coming
  within :data:`NEAR_VEHICLE_GAP` of each other, as events.
- :class:`CommandStatistics`: per controlled vehicle, online statistics of its commands.
- :class:`Recording`: the rerun recording (``swarm_sim.recording``).
"""

from __future__ import annotations

import io

import numpy as np

from swarm_sim.evaluation.metrics import CommandStats, GroupCommandStats
from swarm_sim.runtime.build import course_extent
from swarm_sim.runtime.series_store import CHUNK_ROWS, SeriesStore

NEAR_VEHICLE_GAP = 1.0  # m: surface gap under which a vehicle-vehicle encounter is logged
MAP_INTERVAL = 30.0  # s of sim time between a mission's coverage maps in the recording


class Observer:
    """No-op hooks; subclasses override what they need."""

    def start(self, runner) -> None: ...

    def ping(self, runner, agent, t: float, ping) -> None: ...

    def look(self, runner, agent, t: float, look) -> None: ...

    def command(self, runner, vehicle_id: str, t: float, command: dict) -> None: ...

    def group_command(self, runner, ids: tuple, t: float, command: dict) -> None:
        """A control group's command at tick t: keyword -> (N,) or (N, k) array, row i for
        vehicle ids[i]. By default :meth:`command` for each vehicle in turn."""
        from swarm_sim.api import command_rows

        for vid, row in zip(ids, command_rows(command, len(ids))):
            self.command(runner, vid, t, row)

    def group_commands(self, runner, ids: tuple, times, command: dict) -> None:
        """A native control group's commands at several ticks (times (T,), s): keyword ->
        (T, N) or (T, N, k). By default :meth:`group_command` for each tick in turn."""
        for j, t in enumerate(times):
            self.group_command(runner, ids, float(t), {k: v[j] for k, v in command.items()})

    def sample(self, runner, snap) -> None: ...

    def event(self, runner, t: float, text: str, position, level: str) -> None: ...

    def finish(self, runner, status: str, message: str) -> None: ...


def hears_commands(observer) -> bool:
    """Whether an observer overrides a command hook (the runner calls only those per tick)."""
    cls = type(observer)
    return any(getattr(cls, name) is not getattr(Observer, name)
               for name in ("command", "group_command", "group_commands"))


class TimeSeries(Observer):
    """Samples at the recording rate, into a :class:`swarm_sim.runtime.series_store.SeriesStore`
    (chunks spilled to ``folder`` as the run goes, if given); :meth:`arrays` is the whole run by
    key (see the README's Outputs)."""

    # each vehicle's sampled keys, in the order sample() fills them, with their sample shapes
    # ("ctrl": one per actuator)
    PER_VEHICLE = (("position", (3,)), ("quat", (4,)), ("vel_world", (3,)), ("vel_body", (3,)),
                   ("omega_body", (3,)), ("rpy", (3,)), ("ctrl", None), ("slot", (3,)),
                   ("formation_error", ()), ("heading_error", ()), ("tracking_error", ()),
                   ("crashed", ()), ("contacts", ()), ("disturbance", (6,)))

    def __init__(self, folder=None):
        self.folder = folder

    def start(self, runner) -> None:
        self.ids = runner.plan.ids
        # every key with its sample shape, so a run stopped before its first sample still has them
        n = len(self.ids)
        shapes = {"t": (), "separation": (n, n),
                  **{f"clearance/{o.name}": (n,) for o in runner.plan.obstacles}}
        for vid, agent in runner.agents.items():
            for key, shape in self.PER_VEHICLE:
                shapes[f"{vid}/{key}"] = (len(agent.vehicle.actuator_ids),) if shape is None else shape
        if runner.mission is not None:  # the mission's series, and its coverage maps at the end
            shapes.update({f"mission/{k}": () for k in runner.mission.series()})
        self._networks, self._series_keys = list(runner.comms.series()), runner.comms.SERIES
        self._obstacles = [o.name for o in runner.plan.obstacles]
        shapes.update({f"comms/{net}/{k}": () for net in self._networks for k in self._series_keys})
        self.mission = runner.mission
        self._signal_keys: dict[tuple[str, str], str] = {}  # (vehicle, signal) -> its key
        plan = runner.plan  # a chunk no longer than the run's samples (the buffers are NaN-filled)
        samples = plan.total_steps // plan.sample_every + 2
        self.store = SeriesStore(shapes, self.folder, rows=min(CHUNK_ROWS, samples))
        self._buffers()

    def _buffers(self) -> None:
        """Each key's buffer, looked up once (samples write into them directly)."""
        buf = self.store.buffer
        self._bufs = {vid: tuple(buf(f"{vid}/{k}") for k, _ in self.PER_VEHICLE) for vid in self.ids}
        self._comms = [(buf(f"comms/{net}/{k}"), net, k) for net in self._networks
                       for k in self._series_keys]
        self._t, self._separation = buf("t"), buf("separation")
        self._clearance = {name: buf(f"clearance/{name}") for name in self._obstacles}
        self._signal_bufs = {vk: buf(key) for vk, key in self._signal_keys.items()}

    def __setstate__(self, state) -> None:
        self.__dict__.update(state)
        self._buffers()  # a checkpoint's store has copies of the arrays: its own again

    def sample(self, runner, snap) -> None:
        """One row: written into the store's buffers (looked up at the start), then done."""
        i = self.store.n
        self._t[i] = snap.t
        ctrl = runner.world.data.ctrl
        crashed = runner.world.crashed()
        disturbance = runner.world.disturbance_wrenches(
            snap.t, [snap.states[vid].rotation for vid in self.ids])
        signal_bufs, buffer = self._signal_bufs, self.store.buffer
        ferr, herr, terr = snap.formation_error, snap.heading_error, snap.tracking_error
        for j, vid in enumerate(self.ids):
            s = snap.states[vid]
            (b_pos, b_quat, b_vw, b_vb, b_w, b_rpy, b_ctrl, b_slot, b_ferr, b_herr, b_terr,
             b_crashed, b_contacts, b_dist) = self._bufs[vid]
            b_pos[i] = s.position
            b_quat[i] = s.quat
            b_vw[i] = s.vel_world
            b_vb[i] = s.vel_body
            b_w[i] = s.omega_body
            b_rpy[i] = s.rpy
            agent = runner.agents[vid]
            b_ctrl[i] = ctrl[agent.vehicle.actuator_ids_arr]
            if vid in snap.slots:
                b_slot[i] = snap.slots[vid]
            b_ferr[i] = ferr.get(vid, np.nan)
            b_herr[i] = herr.get(vid, np.nan)
            b_terr[i] = terr.get(vid, np.nan)
            b_crashed[i] = float(crashed[j])
            b_contacts[i] = float(snap.contacts[j])
            b_dist[i] = disturbance[j]
            for k, v in agent.signals.items():
                b = signal_bufs.get((vid, k))
                if b is None:  # a signal first set now: its key (NaN before)
                    key = self._signal_keys[vid, k] = f"{vid}/signal/{k}"
                    self.store.add_key(key)
                    b = signal_bufs[vid, k] = buffer(key)
                b[i] = v
        if self.mission is not None:
            for k, v in self.mission.series().items():
                buffer(f"mission/{k}")[i] = v
        series = runner.comms.series()
        for b, net, k in self._comms:
            b[i] = series[net][k]
        self._separation[i] = snap.gaps
        for name, d in snap.clearance.items():
            self._clearance[name][i] = d
        self.store.done_row()

    def _maps(self) -> dict:
        """Not time series: (ny, nx) first-seen times (s) per domain of a mission."""
        if self.mission is None:
            return {}
        return {f"mission/map/{dom}": first for dom, first in self.mission.maps().items()}

    def arrays(self):
        """The whole run: a mapping key -> array, each read from the store when asked for."""
        return self.store.series(self._maps())

    def write(self, path, keep_parts: bool = False) -> None:
        """``timeseries.npz``, one key at a time (the chunk files are then removed, unless
        ``keep_parts``: a run that may be resumed)."""
        self.store.write_npz(path, self._maps(), keep_parts)


class Encounters(Observer):
    """Zone crossings become events (``runner.emit_event``), once per entry into a zone."""

    def start(self, runner) -> None:
        self.zones: dict = {}
        n = len(runner.plan.ids)
        self.near = np.zeros((n, n), bool)  # vehicle pairs within NEAR_VEHICLE_GAP
        self.upper = np.triu(np.ones((n, n), bool), 1)  # the pairs i < j

    def sample(self, runner, snap) -> None:
        ids, pos, t = runner.plan.ids, snap.positions, snap.t
        found = []
        for o in runner.plan.obstacles:
            d = snap.clearance[o.name]
            for i, vid in enumerate(ids):
                zone = 2 if d[i] < o.safety_radius else 1 if d[i] < o.detection_radius else 0
                key = (vid, o.name)
                if zone > self.zones.get(key, 0):
                    what = "safety" if zone == 2 else "detection"
                    found.append((f"{vid} inside the {what} radius of {o.name} "
                                  f"(clearance {d[i]:.2f} m) at t = {t:.2f} s", pos[i],
                                  "WARN" if zone == 2 else "INFO"))
                self.zones[key] = zone
        near = (snap.gaps < NEAR_VEHICLE_GAP) & self.upper  # pairs i < j, as a matrix
        for i, j in zip(*np.nonzero(near & ~self.near)):  # pairs that just came near
            found.append((f"{ids[i]} and {ids[j]} within {snap.gaps[i, j]:.2f} m at t = {t:.2f} s",
                          0.5 * (pos[i] + pos[j]), "WARN"))
        self.near = near
        for text, p, level in found:
            runner.emit_event(t, text, p, level)


class CommandStatistics(Observer):
    """Effort and chattering of each controlled vehicle's commands (whole run and steady window)."""

    def start(self, runner) -> None:
        sc = runner.plan.scenario
        after = sc.formation.evaluate_after if sc.formation else 0.0
        self.stats = {vid: CommandStats(after) for vid, a in runner.agents.items() if a.controller}
        self._order = list(runner.agents)
        self.rows = {}  # vehicle id -> (its group's statistics, its row)
        for g in runner.groups:
            stats = GroupCommandStats(after)
            self.rows.update({vid: (stats, i) for i, vid in enumerate(g.ids)})
            self.stats[g.ids] = stats

    def command(self, runner, vehicle_id, t, command) -> None:
        self.stats[vehicle_id].add(t, command)

    def group_command(self, runner, ids, t, command) -> None:
        self.stats[ids].add(t, command)

    def group_commands(self, runner, ids, times, command) -> None:
        self.stats[ids].add_many(times, command)

    def summary(self) -> dict:
        out = {vid: s.summary() for vid, s in self.stats.items() if isinstance(vid, str)}
        out.update({vid: stats.summary(i) for vid, (stats, i) in self.rows.items()})
        return {vid: out[vid] for vid in self._order if vid in out}


SEA_INTERVAL = 0.5  # s between frames of the recorded wave surface


def sea_patch(field) -> float:
    """Half size (m) of the recorded wave patch: two peak wavelengths, 20-100 m."""
    peak = field.k[np.argmax(field.amplitude)]
    return float(np.clip(2 * 2 * np.pi / peak, 20.0, 100.0))


class Recording(Observer):
    """The rerun recording: static meshes, poses, slots, telemetry, sonar, occupancy, events."""

    def __init__(self, path, recording_id: str, chunk_seconds: float, history=None):
        """history: the series so far of a resumed run (a mapping like ``TimeSeries.arrays()``),
        whose positions the trails start from."""
        self.path, self.recording_id, self.chunk_seconds = path, recording_id, chunk_seconds
        self.history = history
        self.recorder = None
        self._laid_out = False

    def start(self, runner) -> None:
        from swarm_sim.recording import Recorder, vehicle_color

        self.recorder = rec = Recorder(self.path, self.recording_id, self.chunk_seconds)
        self._laid_out = False
        self._bits_at = (None, {})  # (s, network -> bits transmitted) at the last sample
        for i, vid in enumerate(runner.world.vehicles):
            rec.vehicle(vid, _vehicle_mesh(runner.world, vid), vehicle_color(i))
            if self.history is not None:
                rec.extend_trail(vid, self.history[f"{vid}/position"])
        for o in runner.plan.obstacles:
            rec.obstacle(o.name, o.mesh())
        center, span = course_extent(runner.plan, runner.world)
        env = runner.plan.scenario.environment
        self._waves = runner.world.environment.waves
        self._next_sea = 0.0
        if runner.world.marine is not None or env.seabed_depth is not None:
            # in a sea state the flat surface gives way to the moving one (world/sea)
            rec.surface(center, max(3.0 * span, 200.0), env.seabed_depth, flat=self._waves is None)
        self.center, self.span = center, span
        sc = runner.plan.scenario
        self._found: set = set()
        self._next_map = 0.0
        if runner.mission is not None:
            rec.targets(0.0, runner.mission.targets, self._found)
        rec.event(0.0, f"{sc.name}: {len(runner.world.vehicles)} vehicles "
                  f"({', '.join(runner.world.vehicles)}), {runner.plan.duration:g} s, seed {runner.seed}",
                  center)

    def _layout(self, runner) -> None:
        """The blueprint, once the controllers' signals are known (after the first tick)."""
        groups = {vid: {"actuators": list(agent.vehicle.actuator_names), "signals": sorted(agent.signals)}
                  for vid, agent in runner.agents.items()}
        domains = list(runner.mission.maps()) if runner.mission is not None else []
        self.recorder.layout(groups, self.center, self.span, domains, list(runner.comms.series()))
        self._laid_out = True

    def ping(self, runner, agent, t, ping) -> None:
        self.recorder.sonar(t, agent.id, ping.origin, ping.hits)
        if agent.grid is not None:
            near = agent.cells_near(runner.world.state(agent.id).position)
            self.recorder.occupancy(t, agent.id, near, agent.grid.res)

    def look(self, runner, agent, t, look) -> None:
        if look.footprint is not None:
            self.recorder.footprint(t, agent.id, look.footprint)
        if look.contacts:  # (the mission has just accounted for them)
            confirmed = runner.mission.confirmed
            self.recorder.contacts(t, [c.position for c, _ in confirmed],
                                   [name is None for _, name in confirmed])

    def _mission(self, runner, t: float, scalars: dict, final: bool = False) -> None:
        """The mission's series, its targets when one is newly found, its maps every 30 s."""
        m = runner.mission
        for k, v in m.series().items():  # the fractions (0-1) on one axis; the counts are in the summary
            if k.startswith("coverage") or k.endswith("fraction"):
                scalars[f"telemetry/mission/{k}"] = v
        found = {name for name, f in m.found.items() if f is not None}
        if found != self._found:
            self._found = found
            self.recorder.targets(t, m.targets, found)
        if t >= self._next_map or final:
            grid = next(iter(m.grids.values()))
            for dom, first in m.maps().items():
                self.recorder.coverage(t, dom, first, grid.extent, m.targets, found)
            self._next_map = t + MAP_INTERVAL

    def sample(self, runner, snap) -> None:
        if not self._laid_out:
            self._layout(runner)
        ctrl = runner.world.data.ctrl
        scalars = {}
        for vid, agent in runner.agents.items():
            for k, val in agent.signals.items():
                scalars[f"telemetry/{vid}/signals/{k}"] = val
            if vid in snap.formation_error:
                scalars[f"telemetry/errors/{vid}/formation"] = snap.formation_error[vid]
            if vid in snap.tracking_error:
                scalars[f"telemetry/errors/{vid}/tracking"] = snap.tracking_error[vid]
            if vid in snap.heading_error:
                scalars[f"telemetry/heading_errors/{vid}"] = snap.heading_error[vid]
            state = snap.states[vid]
            scalars[f"telemetry/{vid}/speed"] = float(np.linalg.norm(state.vel_world))
            v = agent.vehicle
            for name, j, lagged in zip(v.actuator_names, v.actuator_ids, state.actuator_states):
                scalars[f"telemetry/{vid}/actuators/{name}/setpoint"] = float(ctrl[j])
                scalars[f"telemetry/{vid}/actuators/{name}/state"] = float(lagged)
        if runner.mission is not None:
            self._mission(runner, snap.t, scalars)
        self._comms(runner, snap.t, scalars)
        poses = {vid: (s.position, s.quat) for vid, s in snap.states.items()}
        if self._waves is not None and snap.t >= self._next_sea:
            self.recorder.sea(snap.t, self._waves, np.mean([p for p, _ in poses.values()], 0),
                              sea_patch(self._waves))
            self._next_sea = snap.t + SEA_INTERVAL
        self.recorder.sample(snap.t, poses, snap.slots, scalars)

    def _comms(self, runner, t: float, scalars: dict) -> None:
        """Per network: link messages sent, delivered, dropped and late so far, and the bits
        per second transmitted since the last sample."""
        last_t, last_bits = self._bits_at
        bits = {}
        for net, counts in runner.comms.series().items():
            for k in ("sent", "delivered", "dropped", "late"):
                scalars[f"telemetry/comms/{net}/messages/{k}"] = counts[k]
            bits[net] = counts["bits_transmitted"]
            if last_t is not None and t > last_t:
                rate = (bits[net] - last_bits[net]) / (t - last_t)
                scalars[f"telemetry/comms/{net}/bits_per_second"] = rate
        self._bits_at = (t, bits)

    def event(self, runner, t, text, position, level) -> None:
        self.recorder.event(t, text, position, level)

    def finish(self, runner, status, message) -> None:
        if self.recorder is not None:
            if runner.mission is not None and runner.world is not None:
                self._mission(runner, runner.time, {}, final=True)
            self.recorder.close()


def _vehicle_mesh(world, vid):
    """The vehicle's visual mesh (its hull, or the quadrotor's body) in its body frame."""
    import trimesh

    root = world.vehicle_roots[vid]
    for geom_name in ("hull", "body"):
        g = root.find("geom", geom_name)
        if g is not None and g.mesh is not None:
            f = g.mesh.file
            return trimesh.load(io.BytesIO(f.contents), file_type=f.extension.lstrip("."))
    return None
