"""Observers of a run: hooks the runner calls, each with one concern.

- :class:`TimeSeries`: the sampled arrays (the keys of ``timeseries.npz``).
- :class:`Encounters`: vehicles entering an obstacle's detection or safety radius, or coming
  within :data:`NEAR_VEHICLE_GAP` of each other, as events.
- :class:`CommandStatistics`: per controlled vehicle, online statistics of its commands.
- :class:`Recording`: the rerun recording (``swarm_sim.recording``).
"""

from __future__ import annotations

import functools
import io

import numpy as np

from swarm_sim.evaluation.metrics import GroupCommandStats, flatten_command
from swarm_sim.native import kinematics as K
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

    def commands(self, runner, t: float, decided: list) -> None:
        """The per-vehicle laws' commands at tick t, (vehicle id, command) pairs in vehicle
        order (after the instant's groups). By default :meth:`command` for each in turn."""
        for vid, command in decided:
            self.command(runner, vid, t, command)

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

    def sample(self, runner, snap) -> None:
        """One sample (a :class:`swarm_sim.runtime.samples.Snapshot`). An observer with only
        this hook keeps the runner waking at every sample, so ``runner`` is then at snap.t."""

    def sample_many(self, runner, samples) -> None:
        """A block of samples (:class:`swarm_sim.runtime.samples.Samples`, taken since the last
        block; ``runner`` is at or after their times). By default :meth:`sample` for each."""
        if type(self).sample is not Observer.sample:
            for j in range(len(samples)):
                self.sample(runner, samples.snapshot(j))

    def event(self, runner, t: float, text: str, position, level: str) -> None: ...

    def finish(self, runner, status: str, message: str) -> None: ...


def takes_samples(observer) -> bool:
    """Whether an observer has a sample hook at all (the runner makes no block for the others)."""
    cls = type(observer)
    return cls.sample is not Observer.sample or cls.sample_many is not Observer.sample_many


def takes_sample_blocks(observer) -> bool:
    """Whether an observer takes its samples in blocks (it has :meth:`Observer.sample_many` of
    its own, or no per-sample hook), so the runner need not wake at each sample for it."""
    cls = type(observer)
    return cls.sample is Observer.sample or cls.sample_many is not Observer.sample_many


def hears_commands(observer) -> bool:
    """Whether an observer overrides a command hook (the runner calls only those per tick)."""
    cls = type(observer)
    return any(getattr(cls, name) is not getattr(Observer, name)
               for name in ("command", "commands", "group_command", "group_commands"))


class TimeSeries(Observer):
    """Samples at the recording rate, into a :class:`swarm_sim.runtime.series_store.SeriesStore`
    (chunks spilled to ``folder`` as the run goes, if given); :meth:`arrays` is the whole run by
    key (see the README's Outputs)."""

    # each vehicle's sampled keys with their sample shapes ("ctrl": one per actuator)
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
        self._share()
        self._buffers()

    # the per-vehicle keys that are columns of the samples' kinematic rows, and those that are
    # columns of their (T, N) arrays: each vehicle's buffers are views of one shared buffer
    KINEMATIC = {"position": (K.POS, 3), "quat": (K.QUAT, 4), "vel_world": (K.V_WORLD, 3),
                 "vel_body": (K.V_BODY, 3), "omega_body": (K.W_BODY, 3), "rpy": (K.RPY, 3)}
    PER_SAMPLE = ("formation_error", "heading_error", "tracking_error", "crashed", "contacts")

    def _share(self) -> None:
        """The shared buffers: the kinematic rows (N, 31), the (N, 5) scalars, the slots and
        the disturbances (the store's buffers of those keys are views of them)."""
        store, ids = self.store, self.ids
        store.share("kinematics", (len(ids), K.WIDTH), {
            f"{vid}/{k}": (w, slice(c, c + n)) for w, vid in enumerate(ids)
            for k, (c, n) in self.KINEMATIC.items()})
        store.share("per_sample", (len(ids), len(self.PER_SAMPLE)), {
            f"{vid}/{k}": (w, c) for w, vid in enumerate(ids) for c, k in enumerate(self.PER_SAMPLE)})
        store.share("slots", (len(ids), 3), {f"{vid}/slot": (w,) for w, vid in enumerate(ids)})
        store.share("disturbance", (len(ids), 6),
                    {f"{vid}/disturbance": (w,) for w, vid in enumerate(ids)})

    def _buffers(self) -> None:
        """Each key's buffer, looked up once (samples write into them directly)."""
        store = self.store
        buf = store.buffer
        self._kin, self._per = store.block("kinematics"), store.block("per_sample")
        self._slots, self._dist = store.block("slots"), store.block("disturbance")
        self._ctrl = {vid: buf(f"{vid}/ctrl") for vid in self.ids}
        self._comms = [(buf(f"comms/{net}/{k}"), net, c) for net in self._networks
                       for c, k in enumerate(self._series_keys)]
        self._t, self._separation = buf("t"), buf("separation")
        self._clearance = {name: buf(f"clearance/{name}") for name in self._obstacles}
        self._signal_bufs = {vk: buf(key) for vk, key in self._signal_keys.items()}

    def __setstate__(self, state) -> None:
        self.__dict__.update(state)
        self._buffers()  # a checkpoint's store has copies of the arrays: its own again

    def sample_many(self, runner, samples) -> None:
        """A block of rows, written into the store's buffers (looked up at the start) a chunk's
        room at a time."""
        done = 0
        while done < len(samples):
            m = min(len(samples) - done, self.store.rows - self.store.n)
            self._write(runner, samples, done, done + m, self.store.n)
            self.store.done_rows(m)
            done += m

    def _write(self, runner, S, a: int, b: int, i: int) -> None:
        """Rows a..b-1 of the block S into the buffers' rows i.. ."""
        j = i + b - a
        self._t[i:j] = S.t[a:b]
        self._kin[i:j] = S.table[a:b]
        per = self._per[i:j]
        per[:, :, 0] = S.formation_error[a:b]
        per[:, :, 1] = S.heading_error[a:b]
        per[:, :, 2] = S.tracking_error[a:b]
        per[:, :, 3] = S.crashed[a:b]
        per[:, :, 4] = S.contacts[a:b]
        self._slots[i:j] = S.slots[a:b]
        self._dist[i:j] = S.disturbance[a:b]
        ctrl = S.ctrl[a:b]
        signal_bufs, buffer = self._signal_bufs, self.store.buffer
        one = j - i == 1
        for vid in self.ids:
            self._ctrl[vid][i:j] = ctrl[:, runner.agents[vid].vehicle.actuator_ids_arr]
            for k, v in S.signals[vid].items():
                if isinstance(v, np.ndarray):
                    v = v[a] if one else v[a:b]
                bf = signal_bufs.get((vid, k))
                if bf is None:  # a signal first reported now: its key (NaN before)
                    if not np.any(v == v):
                        continue
                    key = self._signal_keys[vid, k] = f"{vid}/signal/{k}"
                    self.store.add_key(key)
                    bf = signal_bufs[vid, k] = buffer(key)
                if one:
                    bf[i] = v
                else:
                    bf[i:j] = v
        for k, v in S.mission.items():
            buffer(f"mission/{k}")[i:j] = v
        for bf, net, c in self._comms:
            bf[i:j] = S.comms[net][a:b, c]
        self._separation[i:j] = S.gaps[a:b]
        for name, d in S.clearance.items():
            self._clearance[name][i:j] = d[a:b]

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
    """Zone crossings become events (``runner.emit_event``), once per entry into a zone: a
    vehicle entering an obstacle's detection radius (INFO) or its safety radius (WARN), and two
    vehicles coming within ``NEAR_VEHICLE_GAP`` of each other (WARN)."""

    def start(self, runner) -> None:
        n = len(runner.plan.ids)
        self.zones = np.zeros((len(runner.plan.obstacles), n), np.int8)  # 0 out, 1, 2 inside
        self.near = np.zeros((n, n), bool)  # vehicle pairs within NEAR_VEHICLE_GAP
        self.upper = np.triu(np.ones((n, n), bool), 1)  # the pairs i < j

    def sample_many(self, runner, samples) -> None:
        """A block's events, all the samples at once, in the order of their samples (in one
        sample: by obstacle, then vehicle, then the pairs that came near)."""
        ids, t, pos = runner.plan.ids, samples.t.tolist(), samples.positions
        found = []  # (sample, kind, a, b), text, position, level
        for k, o in enumerate(runner.plan.obstacles):
            d = samples.clearance[o.name]  # (T, N) m
            zone = np.where(d < o.safety_radius, 2, np.where(d < o.detection_radius, 1, 0))
            before = np.concatenate([self.zones[k][None], zone[:-1]])
            for j, i in zip(*np.nonzero(zone > before)):
                what = "safety" if zone[j, i] == 2 else "detection"
                found.append(((j, 0, k, i), f"{ids[i]} inside the {what} radius of {o.name} "
                              f"(clearance {d[j, i]:.2f} m) at t = {t[j]:.2f} s",
                              pos[j, i], "WARN" if zone[j, i] == 2 else "INFO"))
            self.zones[k] = zone[-1]
        near = (samples.gaps < NEAR_VEHICLE_GAP) & self.upper  # (T, N, N): pairs i < j
        if near.any() or self.near.any():
            came = near & ~np.concatenate([self.near[None], near[:-1]])
            for j, a, b in zip(*np.nonzero(came)):
                found.append(((j, 1, a, b), f"{ids[a]} and {ids[b]} within "
                              f"{samples.gaps[j, a, b]:.2f} m at t = {t[j]:.2f} s",
                              0.5 * (pos[j, a] + pos[j, b]), "WARN"))
        self.near = near[-1]
        for (j, *_), text, p, level in sorted(found, key=lambda e: e[0]):
            runner.emit_event(t[j], text, p, level)


PENDING_TICKS = 64  # a Python group's ticks whose commands are added to the statistics at once


class CommandStatistics(Observer):
    """Effort and chattering of each controlled vehicle's commands (whole run and steady window)."""

    def start(self, runner) -> None:
        sc = runner.plan.scenario
        after = sc.formation.evaluate_after if sc.formation else 0.0
        self._order = list(runner.agents)
        self.stats = {}  # group ids -> their statistics (a per-vehicle law's: a group of one)
        self.rows = {}  # vehicle id -> (its group's statistics, its row)
        ones = [(vid,) for vid, a in runner.agents.items() if a.controller]
        for ids in ones + [g.ids for g in runner.groups]:
            stats = self.stats[ids] = GroupCommandStats(after)
            self.rows.update({vid: (stats, i) for i, vid in enumerate(ids)})
        self._pending: dict = {}  # group ids -> (times, commands) not yet added
        self._solo_block: list = []  # (t, [(vehicle id, keywords, values)]) not yet added

    def command(self, runner, vehicle_id, t, command) -> None:
        self.commands(runner, t, ((vehicle_id, command),))

    def commands(self, runner, t, decided) -> None:
        """Per-vehicle laws' commands at tick t: their keywords and values kept as they are now
        (a law may reuse its dict), added PENDING_TICKS instants at once, each vehicle's as rows
        of its channels (:meth:`_add_solo_block`: the same sums in the same order as one tick at
        a time)."""
        self._solo_block.append((t, [(vid, tuple(c), list(c.values())) for vid, c in decided]))
        if len(self._solo_block) >= PENDING_TICKS:
            self._add_solo_block()

    def _add_solo_block(self) -> None:
        """The kept per-vehicle commands to their statistics: per vehicle, each run of ticks
        with the same keywords as one block."""
        block, self._solo_block = self._solo_block, []
        runs: dict = {}  # vehicle id -> [(keywords, times, values)] in time order
        for t, rows in block:
            for vid, keys, values in rows:
                mine = runs.setdefault(vid, [])
                if not mine or mine[-1][0] != keys:
                    mine.append((keys, [], []))
                mine[-1][1].append(t)
                mine[-1][2].append(values)
        for vid, mine in runs.items():
            for keys, times, values in mine:
                self._add_solo(vid, keys, times, values)

    def _add_solo(self, vehicle_id: str, keys: tuple, times: list, values: list) -> None:
        """Ticks of one vehicle with the same keywords: numbers at once, vectors flattened into
        their channels (``thrust``, ``torque_0``, ...), each run of equal channels at once."""
        try:
            columns = np.array(values, float)
        except (TypeError, ValueError):  # vectors of different lengths, or not numbers
            columns = None
        if columns is not None and columns.ndim == 2:  # (T, k): numbers only
            self._add_columns(vehicle_id, keys, times, columns)
            return
        flat = [flatten_command(dict(zip(keys, v))) for v in values]
        start = 0
        for j in range(1, len(flat) + 1):
            if j == len(flat) or tuple(flat[j]) != tuple(flat[start]):  # (in their order)
                self._add_columns(vehicle_id, tuple(flat[start]), times[start:j],
                                  np.array([list(f.values()) for f in flat[start:j]], float))
                start = j

    def _add_columns(self, vehicle_id: str, keys: tuple, times: list, columns: np.ndarray) -> None:
        self.stats[(vehicle_id,)].add_many(np.array(times), {
            k: np.ascontiguousarray(c[:, None]) for k, c in zip(keys, columns.T)})

    def group_command(self, runner, ids, t, command) -> None:
        """A Python group's command at tick t, kept (a copy) and added with the next ones at
        once (the same sums in the same order)."""
        times, commands = self._pending.setdefault(ids, ([], []))
        times.append(t)
        commands.append({k: np.array(v, float) for k, v in command.items()})
        if len(times) >= PENDING_TICKS:
            self._add_pending(ids)

    def group_commands(self, runner, ids, times, command) -> None:
        self._add_pending(ids)
        self.stats[ids].add_many(times, command)

    def _add_pending(self, ids) -> None:
        times, commands = self._pending.pop(ids, ((), ()))
        if times:
            self.stats[ids].add_many(np.array(times), {k: np.stack([c[k] for c in commands])
                                                       for k in commands[0]})

    def summary(self) -> dict:
        for ids in list(self._pending):
            self._add_pending(ids)
        self._add_solo_block()
        out = {vid: stats.summary(i) for vid, (stats, i) in self.rows.items()}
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

        left = runner.plan.duration - runner.time  # s to record (a resumed run's rest)
        self.recorder = rec = Recorder(self.path, self.recording_id, self.chunk_seconds,
                                       left / self.chunk_seconds)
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

    def sample_many(self, runner, samples) -> None:
        """A block of samples as columns (a value array per scalar, per vehicle its poses)."""
        if not self._laid_out:
            self._layout(runner)
        S, ids = samples, samples.maker.ids
        t, table = S.t, S.table
        n_t = len(t)
        scalars = {}
        for w, vid in enumerate(ids):
            agent = runner.agents[vid]
            for k, val in S.signals[vid].items():
                held = not isinstance(val, np.ndarray)
                scalars[f"telemetry/{vid}/signals/{k}"] = np.full(n_t, float(val)) if held else val
            scalars[f"telemetry/errors/{vid}/formation"] = S.formation_error[:, w]
            scalars[f"telemetry/errors/{vid}/tracking"] = S.tracking_error[:, w]
            scalars[f"telemetry/heading_errors/{vid}"] = S.heading_error[:, w]
            v_world = table[:, w, K.V_WORLD:K.V_WORLD + 3]
            scalars[f"telemetry/{vid}/speed"] = np.sqrt(np.einsum("ti,ti->t", v_world, v_world))
            v = agent.vehicle
            lagged = S.act[:, v.act_adr]
            for a, (name, c) in enumerate(zip(v.actuator_names, v.actuator_ids)):
                scalars[f"telemetry/{vid}/actuators/{name}/setpoint"] = S.ctrl[:, c]
                scalars[f"telemetry/{vid}/actuators/{name}/state"] = lagged[:, a]
        if runner.mission is not None:  # (held over the block: it changes at the runner's instants)
            held = {}
            self._mission(runner, float(t[-1]), held)
            scalars.update({k: np.full(n_t, v) for k, v in held.items()})
        self._comms(S, scalars)
        if self._waves is not None:
            for j in range(n_t):
                if t[j] >= self._next_sea:
                    pos = table[j, :, K.POS:K.POS + 3]
                    self.recorder.sea(float(t[j]), self._waves, pos.mean(0), sea_patch(self._waves))
                    self._next_sea = float(t[j]) + SEA_INTERVAL
        poses = {vid: (table[:, w, K.POS:K.POS + 3], table[:, w, K.QUAT:K.QUAT + 4])
                 for w, vid in enumerate(ids)}
        slots = {ids[w]: S.slots[:, w] for w in S.maker.slot_rows}
        self.recorder.samples(t, poses, slots, scalars)

    def _comms(self, S, scalars: dict) -> None:
        """Per network: link messages sent, delivered, dropped and late so far, and the bits
        per second transmitted since the sample before (the block S's columns)."""
        last_t, last_bits = self._bits_at
        t = S.t
        bits = {}
        for net, rows in S.comms.items():
            for c, k in enumerate(("sent", "delivered", "dropped", "late")):
                scalars[f"telemetry/comms/{net}/messages/{k}"] = rows[:, c]
            b = rows[:, 4]
            bits[net] = float(b[-1])
            prev_t = np.concatenate([[np.nan if last_t is None else last_t], t[:-1]])
            prev_b = np.concatenate([[last_bits.get(net, np.nan)], b[:-1]])
            with np.errstate(invalid="ignore", divide="ignore"):
                rate = np.where(t > prev_t, (b - prev_b) / (t - prev_t), np.nan)
            scalars[f"telemetry/comms/{net}/bits_per_second"] = rate
        self._bits_at = (float(t[-1]), bits)

    def event(self, runner, t, text, position, level) -> None:
        self.recorder.event(t, text, position, level)

    def finish(self, runner, status, message) -> None:
        if self.recorder is not None:
            if runner.mission is not None and runner.world is not None:
                self._mission(runner, runner.time, {}, final=True)
            self.recorder.close()


def _vehicle_mesh(world, vid):
    """The vehicle's visual mesh (its hull, or the quadrotor's body) in its body frame, to be
    read only (one per mesh file and process: a sweep's runs load each once)."""
    root = world.vehicle_roots[vid]
    for geom_name in ("hull", "body"):
        g = root.find("geom", geom_name)
        if g is not None and g.mesh is not None:
            f = g.mesh.file
            return _mesh_of(f.contents, f.extension.lstrip("."))
    return None


@functools.lru_cache(maxsize=32)
def _mesh_of(contents: bytes, file_type: str):
    import trimesh

    return trimesh.load(io.BytesIO(contents), file_type=file_type)
